# lib/fog/fog.mk - the fog renderer (Embree 3): library sources, `teagen render`, its tests and
# the Table 1 benchmark (bench/render.mk). Without Embree the parameter functions and the fog
# marcher still build, and the render entry points return TN_ERR_UNSUPPORTED.
LIB_SRCS += lib/fog/params.c lib/fog/march.c
# The marcher's vector kernels, compiled once per variant (Makefile: VARIANTS, lib/isa.h).
KERN_SRCS += lib/fog/kern/march_k.c
ifeq ($(WITH_EMBREE),1)
LIB_SRCS += lib/fog/scene.c lib/fog/textures.c lib/fog/trace.c lib/fog/render.c
# The shading's packet kernels, per variant like the marcher's.
KERN_SRCS += lib/fog/kern/shade_k.c
else
LIB_SRCS += lib/fog/render_none.c
endif
# Without trap semantics GCC vectorises floorf and selects in the portable marcher; values are
# unchanged (no reassociation, no contraction), only floating-point exception flags may differ.
EXTRA_CFLAGS_lib_fog_march := -fno-trapping-math
CLI_SRCS += cli/cmd_render.c
TEST_PROGS += tests/test_render

-include bench/render.mk
# sqrtf as one instruction, without errno, in the ray-by-ray shading (values are unchanged).
EXTRA_CFLAGS_lib_fog_render := -fno-math-errno
EXTRA_CFLAGS_lib_fog_trace := -fno-math-errno
