# cl/cl.mk - the OpenCL backend. With WITH_OPENCL=1 the host code and the kernels (embedded at
# build time: include/teanoise_core.h first, then the .cl files) go into the library; with WITH_OPENCL=0
# only cl_disabled.c does, so the API still links and says TN_ERR_UNSUPPORTED.
CL_KERNEL_SRCS := include/teanoise_core.h cl/tn_stream.cl cl/tn_noise.cl cl/tn_dist.cl

LIB_SRCS += cl/cl_error.c
# Distributions on the devices (cl_dist.c; a stub that says unsupported without OpenCL).
LIB_SRCS += cl/cl_dist.c
ifeq ($(WITH_OPENCL),1)
LIB_SRCS += cl/cl_platform.c cl/cl_build.c cl/cl_context.c cl/cl_program.c cl/cl_pipeline.c \
            cl/cl_fill.c cl/cl_noise.c \
            cl/cl_bench.c cl/cl_batch.c
GEN_SRCS += $(BUILD)/gen/cl_kernels.c
EXTRA_CFLAGS_build_gen_cl_kernels := -Icl

$(BUILD)/gen/cl_kernels.c: $(CL_KERNEL_SRCS) cl/embed.sh
	@mkdir -p $(dir $@)
	sh cl/embed.sh $@ $(CL_KERNEL_SRCS)
else
LIB_SRCS += cl/cl_disabled.c
endif

# teagen's OpenCL parts (cli/backend.c dispatches; these exist with OpenCL off too).
CLI_SRCS += cli/cmd_devices.c cli/cmd_raw_devices.c

TEST_PROGS += tests/test_cl
# test_cl also drives teagen's backend layer in-process (which devices a stream reaches).
EXTRA_CFLAGS_tests_test_cl := -Icl -Icli
TEST_LIBS_test_cl := $(OBJDIR)/cli/backend.o $(OBJDIR)/cli/cli_util.o
tests/test_cl: $(OBJDIR)/cli/backend.o $(OBJDIR)/cli/cli_util.o
# Distributions on the devices against the C core (skips itself without OpenCL).
TEST_PROGS += tests/test_dist_cl
EXTRA_CFLAGS_tests_test_dist_cl := -Icl
-include bench/cl.mk

# The caller's view: teanoise_cl.h on the test's own context and buffers, teanoise_core.h in its
# own kernel (TN_CORE_INCLUDE=DIR builds that kernel against an installed include folder).
TEST_PROGS += tests/test_cl_user
EXTRA_CFLAGS_tests_test_cl_user := -Icl
