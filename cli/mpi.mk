# cli/mpi.mk - teagen-mpi (teagen's commands over Open MPI ranks), examples/mpi_pi and the MPI
# tests, built when mpicc is found (WITH_MPI=0 skips them). teagen itself never links MPI: the
# MPI sources are compiled with mpicc's flags here only.
#   make check-mpi      the MPI tests (part of make check when mpirun is found)
#   make bench-mpi      bench/mpi_bench.sh: ranks 1 and 2, compute and write apart, the write
#                       against teagen raw -o in DIR (default /dev/shm: DIR=/tmp for the disk)
MPICC ?= mpicc
MPIRUN ?= mpirun
WITH_MPI ?= $(shell command -v $(MPICC) >/dev/null 2>&1 && echo 1 || echo 0)
HAVE_MPIRUN := $(shell command -v $(MPIRUN) >/dev/null 2>&1 && echo 1 || echo 0)
TEAGEN_MPI := cli/teagen-mpi
MPI_SRCS := cli/mpi_main.c cli/mpi_util.c cli/mpi_out.c cli/mpi_raw.c cli/mpi_noise.c \
            cli/mpi_sample.c
# render needs the render library (lib/fog/fog.mk, with Embree only).
ifeq ($(WITH_EMBREE),1)
MPI_SRCS += cli/mpi_render.c
endif
MPI_OBJS := $(patsubst %.c,$(OBJDIR)/%.o,$(MPI_SRCS))
MPI_CLI_OBJS := $(patsubst %.c,$(OBJDIR)/%.o,$(CLI_SHARED_SRCS) $(CLI_RENDER_SRCS))
MPI_PI := $(BUILD)/examples/mpi_pi

ifeq ($(WITH_MPI),1)
# Open MPI's wrapper says what it adds; the compiler stays $(CC) with the project's flags.
MPI_CFLAGS := $(shell $(MPICC) --showme:compile 2>/dev/null)
MPI_LIBS := $(shell $(MPICC) --showme:link 2>/dev/null)
$(MPI_OBJS): ALL_CFLAGS += $(MPI_CFLAGS) -Icli

all: $(TEAGEN_MPI) $(MPI_PI)

$(TEAGEN_MPI): $(MPI_OBJS) $(MPI_CLI_OBJS) $(TEAGEN_LIBS) $(STATIC_LIB)
	$(CC) $(ALL_LDFLAGS) -o $@ $(MPI_OBJS) $(MPI_CLI_OBJS) $(TEAGEN_LIBS) $(STATIC_LIB) \
	    $(TEAGEN_DEPLIBS) $(LIB_DEPLIBS) $(MPI_LIBS)

# Built as a user's program would be: the public headers and the library only.
$(MPI_PI): examples/mpi_pi.c include/teanoise_mpi.h include/teanoise.h $(STATIC_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(WARNFLAGS) -Werror -O2 -ffp-contract=off -Iinclude $(MPI_CFLAGS) $(SANFLAGS) $< \
	    $(STATIC_LIB) $(LIB_DEPLIBS) $(MPI_LIBS) -o $@
endif
EXTRA_CLEAN += $(TEAGEN_MPI)

.PHONY: check-mpi check-mpi-if-available bench-mpi
check-mpi: $(TEAGEN_MPI) $(MPI_PI) $(TEAGEN)
	bash tests/mpi_test.sh $(CURDIR)/$(TEAGEN) $(CURDIR)/$(TEAGEN_MPI) $(CURDIR)/$(MPI_PI)
	bash tests/public_api_test.sh $(CURDIR) $(MPI_OBJS)
	bash tests/man_test.sh $(CURDIR) $(CURDIR)/$(TEAGEN) $(CURDIR)/$(TEAGEN_MPI)

# make check's hook: the MPI tests, or a line saying why they did not run.
check-mpi-if-available:
ifeq ($(WITH_MPI)$(HAVE_MPIRUN),11)
	@$(MAKE) --no-print-directory check-mpi
else
	@echo "MPI tests not run: no $(if $(filter 0,$(HAVE_MPIRUN)),mpirun,mpicc (or WITH_MPI=0))"
endif

bench-mpi: $(TEAGEN_MPI) $(TEAGEN)
	bash bench/mpi_bench.sh $(CURDIR)/$(TEAGEN) $(CURDIR)/$(TEAGEN_MPI)

# teanoise_mpi.h is installed either way (header-only: it needs MPI where it is used, not
# here); teagen-mpi and its page when built.
.PHONY: install-mpi uninstall-mpi
install: install-mpi
install-mpi: all
	install -d $(DESTDIR)$(INCLUDEDIR) $(DESTDIR)$(MANDIR)/man1
	install -m 644 include/teanoise_mpi.h $(DESTDIR)$(INCLUDEDIR)/
ifeq ($(WITH_MPI),1)
	install -d $(DESTDIR)$(BINDIR)
	install -m 755 $(TEAGEN_MPI) $(DESTDIR)$(BINDIR)/
	$(MAN_SED) man/teagen-mpi.1 > $(DESTDIR)$(MANDIR)/man1/teagen-mpi.1
endif

uninstall: uninstall-mpi
uninstall-mpi:
	rm -f $(DESTDIR)$(INCLUDEDIR)/teanoise_mpi.h $(DESTDIR)$(BINDIR)/teagen-mpi \
	      $(DESTDIR)$(MANDIR)/man1/teagen-mpi.1
