# teanoise - top-level Makefile. Non-recursive: each part adds its sources in its own .mk file
# (lib/lib.mk, cl/cl.mk, lib/fog/fog.mk, cli/cli.mk, tests/tests.mk, stats/stats.mk,
# bench/bench.mk); this file holds the flags and the rules they share.
#
#   make                    library (static + shared), teanoise.pc, cli/teagen; with Embree also
#                           the render library libteanoise_render and teanoise_render.pc
#   make check              build and run the test suite (SANITIZE=1: under ASan + UBSan)
#   make check-wide         the suites with the avx512 variant's 16-lane code built for AVX2
#   make check-arm64        the core suites cross-built for AArch64, under qemu
#   make bench [QUICK=1]    benchmarks (results/ is not committed)
#   make stats | figures    statistics and the paper's figures
#   make fuzz [FUZZ_TIME=s] libFuzzer runs of the parsers (clang; not part of check)
#   make deps               install the Debian packages the build needs (needs root)
#   make install/uninstall  honour DESTDIR, PREFIX (and LIBDIR, INCLUDEDIR, BINDIR, PKGCONFIGDIR,
#                           CMAKEDIR, MANDIR)
#   WITH_OPENCL=0 / WITH_EMBREE=0 build without those parts (default: on when found)

.DEFAULT_GOAL := all
SHELL := /bin/bash

# Version, read once from the public header.
VERSION_MAJOR := $(shell sed -n 's/^\#define TN_VERSION_MAJOR \([0-9]*\).*/\1/p' include/teanoise.h)
VERSION_MINOR := $(shell sed -n 's/^\#define TN_VERSION_MINOR \([0-9]*\).*/\1/p' include/teanoise.h)
VERSION_PATCH := $(shell sed -n 's/^\#define TN_VERSION_PATCH \([0-9]*\).*/\1/p' include/teanoise.h)
VERSION := $(VERSION_MAJOR).$(VERSION_MINOR).$(VERSION_PATCH)
# The soname's number: TN_ABI_VERSION, which grows with every incompatible change of the ABI.
ABI_VERSION := $(shell sed -n 's/^\#define TN_ABI_VERSION \([0-9]*\).*/\1/p' include/teanoise.h)

PREFIX ?= /usr/local
LIBDIR ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
BINDIR ?= $(PREFIX)/bin
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig
CMAKEDIR ?= $(LIBDIR)/cmake/teanoise
MANDIR ?= $(PREFIX)/share/man

CC ?= cc
PKG_CONFIG ?= pkg-config
WARNFLAGS := -std=c99 -Wall -Wextra -Wpedantic
OPTFLAGS ?= -O3
# Contraction stays off everywhere: outputs must equal the OpenCL kernels' bit for bit.
BASEFLAGS := -ffp-contract=off -fno-fast-math -fPIC -pthread -MMD -MP -Iinclude -Ilib
ifeq ($(SANITIZE),1)
SANFLAGS := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g
else
SANFLAGS :=
endif

# Optional parts: on when their headers are found, unless switched off.
have_header = $(shell printf '\#include <$(1)>\n' | $(CC) -E -x c - >/dev/null 2>&1 && echo 1 || echo 0)
WITH_OPENCL ?= $(call have_header,CL/cl.h)
WITH_EMBREE ?= $(call have_header,embree3/rtcore.h)

PNG_CFLAGS := $(shell $(PKG_CONFIG) --cflags libpng 2>/dev/null)
PNG_LIBS := $(shell $(PKG_CONFIG) --libs libpng 2>/dev/null || echo -lpng)
EXR_CFLAGS := $(shell $(PKG_CONFIG) --cflags OpenEXR 2>/dev/null || echo -I/usr/include/OpenEXR)
EXR_LIBS := -lOpenEXRCore
CHECK_CFLAGS := $(shell $(PKG_CONFIG) --cflags check 2>/dev/null)
CHECK_LIBS := $(shell $(PKG_CONFIG) --libs check 2>/dev/null || echo -lcheck)
FFTW_LIBS := $(shell $(PKG_CONFIG) --libs fftw3f fftw3 2>/dev/null || echo -lfftw3f -lfftw3)

# Vector variants of the kernels (lib/isa.h): per target architecture, each with its -march. The
# kernels use GCC's vector extensions; with another compiler, or VECTORS=0, only the scalar
# reference is built.
ARCH := $(shell $(CC) -dumpmachine 2>/dev/null | cut -d- -f1)
CC_IS_GCC := $(shell $(CC) --version 2>/dev/null | grep -qi clang && echo 0 || echo 1)
VECTORS ?= $(CC_IS_GCC)
VARIANTS :=
ifeq ($(VECTORS),1)
ifeq ($(ARCH),x86_64)
VARIANTS := baseline avx2 avx512
endif
ifeq ($(ARCH),aarch64)
VARIANTS := neon
endif
endif
VFLAGS_baseline := -march=x86-64 -mtune=generic -DTN_VARIANT_ISA=TN__ISA_BASELINE
VFLAGS_avx2 := -march=x86-64-v3 -mtune=generic -DTN_VARIANT_ISA=TN__ISA_AVX2
VFLAGS_avx512 := -march=x86-64-v4 -mtune=generic -mprefer-vector-width=512 \
                 -DTN_VARIANT_ISA=TN__ISA_AVX512
VFLAGS_neon := -DTN_VARIANT_ISA=TN__ISA_NEON
WITH_VECTORS := $(if $(VARIANTS),1,0)

FEATURE_DEFS := -DTN_WITH_OPENCL=$(WITH_OPENCL) -DTN_WITH_EMBREE=$(WITH_EMBREE) \
                -DTN_WITH_VECTORS=$(WITH_VECTORS)
LIB_DEPLIBS := $(PNG_LIBS) $(EXR_LIBS) -lm -pthread
ifeq ($(WITH_OPENCL),1)
LIB_DEPLIBS += -lOpenCL
endif

ALL_CFLAGS = $(WARNFLAGS) $(OPTFLAGS) $(BASEFLAGS) $(SANFLAGS) $(FEATURE_DEFS) $(PNG_CFLAGS) $(CFLAGS)
ALL_LDFLAGS = $(SANFLAGS) -pthread $(LDFLAGS)
# The library's objects are compiled hidden, so that a shared library exports only what its
# public headers mark TN_API (tests/exports_test.sh). Programs that link the static library, as
# the tests do, still reach the internals.
LIB_VISIBILITY := -fvisibility=hidden

BUILD := build
OBJDIR := $(BUILD)/obj

# Artifacts (defined before the parts, whose rules name them).
SONAME := libteanoise.so.$(ABI_VERSION)
STATIC_LIB := lib/libteanoise.a
SHARED_LIB := lib/libteanoise.so.$(VERSION)
TEAGEN := cli/teagen

# Parts append to these.
LIB_SRCS :=
CLI_SRCS :=
TEST_PROGS :=
GEN_SRCS :=
EXTRA_CLEAN :=
# Libraries teagen links before the core (the render library), and what they need.
TEAGEN_LIBS :=
TEAGEN_DEPLIBS :=

include lib/lib.mk
-include cl/cl.mk
-include lib/fog/fog.mk
include cli/cli.mk
-include cli/mpi.mk
# stats.mk adds to TEST_PROGS, so it comes before tests.mk, whose rules expand that list.
-include stats/stats.mk
-include tests/tests.mk
-include bench/bench.mk
-include examples/examples.mk

obj_of = $(patsubst %.c,$(OBJDIR)/%.o,$(1))
KERN_OBJS := $(foreach v,$(VARIANTS),$(patsubst %.c,$(OBJDIR)/%.$(v).o,$(KERN_SRCS)))
LIB_OBJS := $(call obj_of,$(LIB_SRCS) $(GEN_SRCS)) $(KERN_OBJS)
CLI_OBJS := $(call obj_of,$(CLI_SRCS))
$(LIB_OBJS): ALL_CFLAGS += $(LIB_VISIBILITY)


# A stamp that changes when the flags change, so switching SANITIZE or options rebuilds all.
FLAGS_STAMP := $(BUILD)/flags.stamp
$(shell mkdir -p $(BUILD) && \
  echo '$(CC) $(ALL_CFLAGS) $(LIB_VISIBILITY) $(ALL_LDFLAGS)' > $(BUILD)/flags.new && \
  (cmp -s $(BUILD)/flags.new $(FLAGS_STAMP) || mv $(BUILD)/flags.new $(FLAGS_STAMP)); rm -f $(BUILD)/flags.new)

.PHONY: all check bench stats figures deps install uninstall clean distclean demo

all: $(STATIC_LIB) lib/libteanoise.so lib/teanoise.pc $(TEAGEN)

$(OBJDIR)/%.o: %.c $(FLAGS_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) $(EXTRA_CFLAGS_$(subst /,_,$*)) -c $< -o $@

# One compilation of a kernel source per variant: name suffix and flags of that variant.
define kern_rule
$$(OBJDIR)/%.$(1).o: %.c $$(FLAGS_STAMP)
	@mkdir -p $$(dir $$@)
	$$(CC) $$(ALL_CFLAGS) $$(VFLAGS_$(1)) -DTN_VARIANT=$(1) -c $$< -o $$@
endef
$(foreach v,$(VARIANTS),$(eval $(call kern_rule,$(v))))

$(STATIC_LIB): $(LIB_OBJS)
	@rm -f $@
	$(AR) rcs $@ $^

# The version script hides the internals that visibility alone cannot (lib/teanoise.map).
LIB_EXPORTS := -Wl,--version-script=lib/teanoise.map
$(SHARED_LIB): $(LIB_OBJS) lib/teanoise.map
	$(CC) -shared -Wl,-soname,$(SONAME) $(LIB_EXPORTS) $(ALL_LDFLAGS) -o $@ $(LIB_OBJS) \
	    $(LIB_DEPLIBS)

lib/libteanoise.so: $(SHARED_LIB)
	ln -sf $(notdir $(SHARED_LIB)) lib/$(SONAME)
	ln -sf $(notdir $(SHARED_LIB)) $@

PC_SED = sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|' \
	    -e 's|@VERSION@|$(VERSION)|' -e 's|@LIBS_PRIVATE@|$(LIB_DEPLIBS)|' lib/teanoise.pc.in

lib/teanoise.pc: lib/teanoise.pc.in include/teanoise.h $(FLAGS_STAMP)
	$(PC_SED) > $@

# The CMake package finds everything relative to its own folder, so a DESTDIR staging or a moved
# prefix still works: the paths between CMAKEDIR, PREFIX, LIBDIR and INCLUDEDIR go in.
rel = $(shell realpath -m --relative-to=$(1) $(2))
CMAKE_SED = sed -e 's|@CMAKE_TO_PREFIX@|$(call rel,$(CMAKEDIR),$(PREFIX))|' \
	    -e 's|@PREFIX_TO_LIBDIR@|$(call rel,$(PREFIX),$(LIBDIR))|' \
	    -e 's|@PREFIX_TO_INCLUDEDIR@|$(call rel,$(PREFIX),$(INCLUDEDIR))|' \
	    -e 's|@VERSION@|$(VERSION)|g' -e 's|@VERSION_MAJOR@|$(VERSION_MAJOR)|g' \
	    -e 's|@VERSION_MINOR@|$(VERSION_MINOR)|g' -e 's|@SONAME@|$(SONAME)|g' \
	    -e 's|@RENDER_SONAME@|$(RENDER_SONAME)|g' \
	    -e 's|@LIBS_PRIVATE_CMAKE@|$(subst $(space),;,$(strip $(LIB_DEPLIBS)))|' \
	    -e 's|@RENDER_LIBS_CMAKE@|$(subst $(space),;,$(strip $(RENDER_DEPLIBS)))|'
space := $(subst ,, )

# The pages' footer names the version being installed (the sources say only "teanoise").
MAN_SED = sed -e '/^\.TH /s/"teanoise"/"teanoise $(VERSION)"/'

# Programs link the static library so they run from the build tree without installing.
$(TEAGEN): $(CLI_OBJS) $(TEAGEN_LIBS) $(STATIC_LIB)
	$(CC) $(ALL_LDFLAGS) -o $@ $(CLI_OBJS) $(TEAGEN_LIBS) $(STATIC_LIB) $(TEAGEN_DEPLIBS) $(LIB_DEPLIBS)

deps:
	bash .ci/deps.sh

install: all
	install -d $(DESTDIR)$(LIBDIR) $(DESTDIR)$(INCLUDEDIR) $(DESTDIR)$(BINDIR) $(DESTDIR)$(PKGCONFIGDIR)
	install -d $(DESTDIR)$(CMAKEDIR)
	install -m 644 include/teanoise.h include/teanoise_core.h $(DESTDIR)$(INCLUDEDIR)/
	install -m 644 include/teanoise_cl.h $(DESTDIR)$(INCLUDEDIR)/
	install -m 644 $(STATIC_LIB) $(DESTDIR)$(LIBDIR)/
	install -m 755 $(SHARED_LIB) $(DESTDIR)$(LIBDIR)/
	ln -sf $(notdir $(SHARED_LIB)) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(notdir $(SHARED_LIB)) $(DESTDIR)$(LIBDIR)/libteanoise.so
	$(PC_SED) > $(DESTDIR)$(PKGCONFIGDIR)/teanoise.pc
	install -m 755 $(TEAGEN) $(DESTDIR)$(BINDIR)/
	$(CMAKE_SED) lib/cmake/teanoiseConfig.cmake.in > $(DESTDIR)$(CMAKEDIR)/teanoiseConfig.cmake
	$(CMAKE_SED) lib/cmake/teanoiseConfigVersion.cmake.in \
	    > $(DESTDIR)$(CMAKEDIR)/teanoiseConfigVersion.cmake
	install -d $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man3
	$(MAN_SED) man/teagen.1 > $(DESTDIR)$(MANDIR)/man1/teagen.1
	$(MAN_SED) man/teanoise.3 > $(DESTDIR)$(MANDIR)/man3/teanoise.3

uninstall:
	rm -f $(DESTDIR)$(CMAKEDIR)/teanoiseConfig.cmake $(DESTDIR)$(CMAKEDIR)/teanoiseConfigVersion.cmake
	rmdir $(DESTDIR)$(CMAKEDIR) 2>/dev/null || true
	rm -f $(DESTDIR)$(INCLUDEDIR)/teanoise.h $(DESTDIR)$(INCLUDEDIR)/teanoise_core.h \
	      $(DESTDIR)$(INCLUDEDIR)/teanoise_cl.h \
	      $(DESTDIR)$(LIBDIR)/libteanoise.a \
	      $(DESTDIR)$(LIBDIR)/$(notdir $(SHARED_LIB)) $(DESTDIR)$(LIBDIR)/$(SONAME) \
	      $(DESTDIR)$(LIBDIR)/libteanoise.so $(DESTDIR)$(PKGCONFIGDIR)/teanoise.pc \
	      $(DESTDIR)$(BINDIR)/teagen \
	      $(DESTDIR)$(MANDIR)/man1/teagen.1 $(DESTDIR)$(MANDIR)/man3/teanoise.3

# The main job: demo noise images and a raw sample into out/.
demo: all
	bash cli/demo.sh out

clean:
	rm -rf $(BUILD) lib/libteanoise.a lib/libteanoise.so* lib/teanoise.pc $(TEAGEN) \
	       $(TEST_PROGS) $(EXTRA_CLEAN)

distclean: clean
	rm -rf out results

-include $(shell find $(OBJDIR) -name '*.d' 2>/dev/null)
