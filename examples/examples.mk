# examples/examples.mk - programs that use teanoise the way a user's code does, built against the
# source tree (tests/install_test.sh builds them against an install):
#   build/examples/core_cxx   teanoise_core.h as C++11, its words and noise = the library's
#   build/examples/cl_buffer  teanoise_cl.h: a stream and an image in the program's own buffers
#   build/examples/cuda_core  teanoise_core.h in CUDA kernels (needs nvcc; runs on a GPU only)
#   build/examples/render_frame  teanoise_render.h: a small frame of the fog scene (with Embree)
#   make examples             build those that can be built here
#   make check-examples       build and run core_cxx, cl_buffer and render_frame
CXX ?= c++
NVCC ?= nvcc
# GPU code for the H100/H200 (sm_90) and PTX for later GPUs.
NVCC_ARCH ?= -gencode arch=compute_90,code=[sm_90,compute_90]
EX_DIR := $(BUILD)/examples
HAVE_NVCC := $(shell command -v $(NVCC) >/dev/null 2>&1 && echo 1 || echo 0)

EXAMPLES := $(EX_DIR)/core_cxx
ifeq ($(WITH_OPENCL),1)
EXAMPLES += $(EX_DIR)/cl_buffer
endif
ifeq ($(HAVE_NVCC),1)
EXAMPLES += $(EX_DIR)/cuda_core
endif
ifeq ($(WITH_EMBREE),1)
EXAMPLES += $(EX_DIR)/render_frame
endif

# The flags a user's own code needs for teanoise's floats: no contraction (-ffp-contract=off;
# nvcc --fmad=false), no fast-math.
$(EX_DIR)/core_cxx: examples/core_cxx.cpp include/teanoise_core.h include/teanoise.h $(STATIC_LIB)
	@mkdir -p $(dir $@)
	$(CXX) -std=c++11 -Wall -Wextra -pedantic -Werror -ffp-contract=off -Iinclude $(SANFLAGS) \
	    $< $(STATIC_LIB) $(LIB_DEPLIBS) -o $@

$(EX_DIR)/cl_buffer: examples/cl_buffer.c include/teanoise_cl.h include/teanoise.h $(STATIC_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(WARNFLAGS) -Werror -ffp-contract=off -Iinclude $(SANFLAGS) $< $(STATIC_LIB) \
	    $(LIB_DEPLIBS) -o $@

$(EX_DIR)/render_frame: examples/render_frame.c include/teanoise_render.h include/teanoise.h \
                        $(RENDER_STATIC_LIB) $(STATIC_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(WARNFLAGS) -Werror -Iinclude $(SANFLAGS) $< $(RENDER_STATIC_LIB) $(STATIC_LIB) \
	    $(RENDER_DEPLIBS) $(LIB_DEPLIBS) -o $@

$(EX_DIR)/cuda_core: examples/cuda_core.cu include/teanoise_core.h include/teanoise.h $(STATIC_LIB)
	@mkdir -p $(dir $@)
	$(NVCC) -std=c++11 --fmad=false -Xcompiler -ffp-contract=off $(NVCC_ARCH) -Iinclude $< \
	    $(STATIC_LIB) -o $@

.PHONY: examples check-examples
examples: $(EXAMPLES)

check-examples: $(filter-out $(EX_DIR)/cuda_core,$(EXAMPLES))
	@for p in $^; do ./$$p || exit 1; done
