# lib/lib.mk - the core library sources (always built).
LIB_SRCS += lib/status.c lib/isa.c lib/threads.c lib/progress.c lib/tea.c lib/key_text.c lib/stream.c lib/noise.c lib/noise_sc.c \
            lib/noise_fill.c lib/noise_fill_cols.c lib/noise_fill_gradient.c lib/noise_fill_value.c lib/io_file.c lib/io_png.c lib/io_exr.c lib/io_simple.c

EXTRA_CFLAGS_lib_io_exr := $(EXR_CFLAGS)

# Vector kernels: each source in lib/kern/ is compiled once per variant (Makefile: VARIANTS).
KERN_SRCS := lib/kern/stream_k.c lib/kern/noise_k.c lib/kern/table_k.c

# Distributions (lib/dist.c; kernel lib/kern/dist_k.c per variant).
LIB_SRCS += lib/dist.c
KERN_SRCS += lib/kern/dist_k.c

# Simplex and cellular noise: the octave kernels (lib/noise_fill_sc.c) and their row kernels.
LIB_SRCS += lib/noise_fill_sc.c
KERN_SRCS += lib/kern/noise_sc_k.c
