# tests/python.mk - the Python package (python/, issue 16). `make check-python` makes a venv
# under build/ (kept between runs), installs ./python into it exactly as a user would
# (`pip install ./python`, which compiles the C core from this tree) and runs its pytest suite
# against the frozen vectors and this tree's teagen. `make check` runs it when python3 can make
# a venv, and says so when it cannot. PYTHON picks the interpreter.
PYTHON ?= python3
PY_VENV := $(BUILD)/python-venv
PY_PIP := $(PY_VENV)/bin/pip --disable-pip-version-check -q
# What the installed package is built from: a change in any of them reinstalls it.
PY_DEPS := python/setup.py python/pyproject.toml $(shell find python/src python/ext -type f \
           -not -name '*.pyc' 2>/dev/null) Makefile lib/lib.mk cl/cl.mk cl/embed.sh \
           $(wildcard include/*.h lib/*.c lib/*.h lib/kern/*.c lib/kern/*.h cl/*.c cl/*.h cl/*.cl)
EXTRA_CLEAN += python/build python/src/teanoise.egg-info

.PHONY: check-python check-python-if-available

$(PY_VENV)/.ready:
	rm -rf $(PY_VENV)
	$(PYTHON) -m venv $(PY_VENV)
	$(PY_PIP) install pytest numpy cffi
	touch $@

# The package follows this build's WITH_OPENCL, so its tests and teagen agree on OpenCL; its
# build folder goes first, since setuptools would keep an extension built with other options.
$(PY_VENV)/.installed: $(PY_VENV)/.ready $(PY_DEPS) $(BUILD)/flags.stamp
	rm -rf python/build
	TEANOISE_WITH_OPENCL=$(WITH_OPENCL) $(PY_PIP) install ./python
	touch $@

check-python: $(TEAGEN) $(PY_VENV)/.installed
	cd python && TN_TEAGEN=$(CURDIR)/$(TEAGEN) ../$(PY_VENV)/bin/python -m pytest -q -rs tests

# ensurepip is what Debian's python3-venv adds; without it `python3 -m venv` cannot work.
check-python-if-available:
	@if $(PYTHON) -c 'import venv, ensurepip' >/dev/null 2>&1; then \
	    $(MAKE) --no-print-directory check-python; \
	else \
	    echo "python: skipped, no python3-venv ($(PYTHON) cannot make a venv;" \
	         "bash .ci/deps.sh installs it)"; \
	fi

# A source distribution that carries the C sources it builds from (python/_csrc/ inside it), so
# `pip install build/python-dist/teanoise-VERSION.tar.gz` works away from this tree.
.PHONY: python-sdist
python-sdist: $(PY_VENV)/.ready
	$(PY_PIP) install setuptools
	cd python && ../$(PY_VENV)/bin/python setup.py -q sdist -d ../$(BUILD)/python-dist
