# lib/fog/fog.mk - the fog renderer as a library of its own: libteanoise_render.{a,so} (Embree 3)
# with include/teanoise_render.h, its pkg-config module and man page; `teagen render`, the tests
# test_march and test_render, and the Table 1 benchmark (bench/render.mk). It links libteanoise
# through its public API only (tests/deps_test.sh); libteanoise itself needs no Embree.
# Without Embree (WITH_EMBREE=0) the library, teagen render and test_render are not built; the
# marcher (no Embree) and its test test_march still are.
RENDER_SONAME := libteanoise_render.so.$(VERSION_MAJOR)
RENDER_STATIC_LIB := lib/libteanoise_render.a
RENDER_SHARED_LIB := lib/libteanoise_render.so.$(VERSION)
EMBREE_LIBS := -lembree3
# What the render library needs beyond libteanoise (a static link's libraries).
RENDER_DEPLIBS := $(EMBREE_LIBS) -lm -pthread

fog_objs = $(patsubst %.c,$(OBJDIR)/%.o,$(1))
fog_kern_objs = $(foreach v,$(VARIANTS),$(patsubst %.c,$(OBJDIR)/%.$(v).o,$(1)))
# The marcher, which needs no Embree: parameters, the portable marcher, its vector kernels (one
# source, compiled per variant by the Makefile's kern_rule; their table is tn__march_ops_VARIANT),
# and the core's private helpers it shares, compiled again under the render library's own names
# (lib/fog/private_names.h), objects under $(OBJDIR)/render/.
MARCH_OBJS := $(call fog_objs,lib/fog/params.c lib/fog/march.c lib/fog/variant.c) \
              $(OBJDIR)/render/lib/threads.o $(OBJDIR)/render/lib/progress.o \
              $(call fog_kern_objs,lib/fog/kern/march_k.c)
# The tracer and its packet shading kernels (tn__shade_ops_VARIANT).
RENDER_OBJS := $(MARCH_OBJS) \
               $(call fog_objs,lib/fog/scene.c lib/fog/textures.c lib/fog/trace.c lib/fog/render.c) \
               $(call fog_kern_objs,lib/fog/kern/shade_k.c)
$(RENDER_OBJS): ALL_CFLAGS += $(LIB_VISIBILITY) -include lib/fog/private_names.h

# (FLAGS_STAMP is defined after the parts are read: its path here.)
$(OBJDIR)/render/%.o: %.c $(BUILD)/flags.stamp
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -c $< -o $@

# Without trap semantics GCC vectorises floorf and selects in the portable marcher; values are
# unchanged (no reassociation, no contraction), only floating-point exception flags may differ.
EXTRA_CFLAGS_lib_fog_march := -fno-trapping-math
# sqrtf as one instruction, without errno, in the ray-by-ray shading (values are unchanged).
EXTRA_CFLAGS_lib_fog_render := -fno-math-errno
EXTRA_CFLAGS_lib_fog_trace := -fno-math-errno

# The marcher's kernels against its portable path, bit for bit, on every variant (also built by
# tests/check_arm64.sh for NEON).
TEST_PROGS += tests/test_march
TEST_LIBS_test_march = $(MARCH_OBJS) $(STATIC_LIB)
tests/test_march: $(MARCH_OBJS)

EXTRA_CLEAN += lib/libteanoise_render.a lib/libteanoise_render.so* lib/teanoise_render.pc

RENDER_PC_SED = sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' \
	    -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|' -e 's|@VERSION@|$(VERSION)|g' \
	    -e 's|@EMBREE_LIBS@|$(EMBREE_LIBS)|' -e 's|@LIBS_PRIVATE@|-lm -pthread|' \
	    lib/fog/teanoise_render.pc.in

ifeq ($(WITH_EMBREE),1)
all: $(RENDER_STATIC_LIB) lib/libteanoise_render.so lib/teanoise_render.pc

$(RENDER_STATIC_LIB): $(RENDER_OBJS)
	@rm -f $@
	$(AR) rcs $@ $^

# Linked against the shared core (its soname becomes a NEEDED entry); --no-undefined makes the
# link fail if the renderer reached for anything libteanoise.so does not export. RUNPATH
# $ORIGIN: the core is found beside the renderer wherever both are installed, because a
# program's own RUNPATH (-Wl,-rpath,PREFIX/lib) is not searched for its libraries' NEEDED
# entries, and a program that calls only the renderer has no NEEDED entry for the core.
$(RENDER_SHARED_LIB): $(RENDER_OBJS) lib/fog/teanoise_render.map lib/libteanoise.so
	$(CC) -shared -Wl,-soname,$(RENDER_SONAME) -Wl,--version-script=lib/fog/teanoise_render.map \
	    -Wl,--no-undefined -Wl,-rpath,'$$ORIGIN' $(ALL_LDFLAGS) -o $@ $(RENDER_OBJS) \
	    lib/libteanoise.so $(RENDER_DEPLIBS)

lib/libteanoise_render.so: $(RENDER_SHARED_LIB)
	ln -sf $(notdir $(RENDER_SHARED_LIB)) lib/$(RENDER_SONAME)
	ln -sf $(notdir $(RENDER_SHARED_LIB)) $@

lib/teanoise_render.pc: lib/fog/teanoise_render.pc.in include/teanoise.h $(BUILD)/flags.stamp
	$(RENDER_PC_SED) > $@

# teagen render's options, shared with teagen-mpi (cli/mpi.mk).
CLI_RENDER_SRCS := cli/opt_render.c
CLI_SRCS += cli/cmd_render.c $(CLI_RENDER_SRCS)
TEAGEN_LIBS += $(RENDER_STATIC_LIB)
TEAGEN_DEPLIBS += $(RENDER_DEPLIBS)

TEST_PROGS += tests/test_render
TEST_LIBS_test_render = $(RENDER_STATIC_LIB) $(STATIC_LIB) $(RENDER_DEPLIBS)
tests/test_render: $(RENDER_STATIC_LIB)

install: install-render
install-render: all
	install -d $(DESTDIR)$(LIBDIR) $(DESTDIR)$(INCLUDEDIR) $(DESTDIR)$(PKGCONFIGDIR) \
	    $(DESTDIR)$(MANDIR)/man3
	install -m 644 include/teanoise_render.h $(DESTDIR)$(INCLUDEDIR)/
	install -m 644 $(RENDER_STATIC_LIB) $(DESTDIR)$(LIBDIR)/
	install -m 755 $(RENDER_SHARED_LIB) $(DESTDIR)$(LIBDIR)/
	ln -sf $(notdir $(RENDER_SHARED_LIB)) $(DESTDIR)$(LIBDIR)/$(RENDER_SONAME)
	ln -sf $(notdir $(RENDER_SHARED_LIB)) $(DESTDIR)$(LIBDIR)/libteanoise_render.so
	$(RENDER_PC_SED) > $(DESTDIR)$(PKGCONFIGDIR)/teanoise_render.pc
	$(MAN_SED) man/teanoise_render.3 > $(DESTDIR)$(MANDIR)/man3/teanoise_render.3
else
install-render:
endif

# Whatever this build holds: an install made with Embree is removed by any build.
uninstall: uninstall-render
uninstall-render:
	rm -f $(DESTDIR)$(INCLUDEDIR)/teanoise_render.h $(DESTDIR)$(LIBDIR)/libteanoise_render.a \
	      $(DESTDIR)$(LIBDIR)/$(notdir $(RENDER_SHARED_LIB)) $(DESTDIR)$(LIBDIR)/$(RENDER_SONAME) \
	      $(DESTDIR)$(LIBDIR)/libteanoise_render.so $(DESTDIR)$(PKGCONFIGDIR)/teanoise_render.pc \
	      $(DESTDIR)$(MANDIR)/man3/teanoise_render.3
.PHONY: install-render uninstall-render

-include bench/render.mk
