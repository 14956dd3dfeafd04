# rotordrop: `make demo` and `make test` do all the set-up on a fresh machine.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
WARM   := $(VENV)/.warm-rigid_3dof
KERNEL_SOURCES := $(shell find src/rotordrop/bearing src/rotordrop/solver src/rotordrop/models -name '*.py')

.PHONY: demo test validate lint bench clean-cache docs-figures docs

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test,fe,docs]"
	touch $(STAMP)

# Model A's kernels compiled into numba's cache ahead of the first run (rotordrop warm-cache),
# again whenever a compiled source changes (the cache is stamped with all of them).
$(WARM): $(STAMP) $(KERNEL_SOURCES)
	$(PY) -m rotordrop warm-cache --model rigid_3dof
	touch $(WARM)

demo: $(WARM)
	$(PY) -m rotordrop.demo demo-output

test: $(WARM)
	$(PY) -m ruff check src tests benchmarks scripts docs examples
	$(PY) -m pytest

# The paper's claims on the calibrated preset: the full c_Tf sweep and the Monte Carlo in the
# critical band (minutes on 2 cores), the claim table, then the assertions on the same study.
validate: $(STAMP)
	$(PY) -m rotordrop.validation -o validation-output
	$(PY) -m pytest -m validation tests/validation -q

# The documentation site, offline, into out/docs/ (open out/docs/index.html): the pages of docs/,
# the command line's reference generated from it, the API from the docstrings, and the gallery
# (examples/gallery), whose examples run during the build and use every model: their kernels
# are compiled first (minutes from an empty cache, seconds after). Every warning is an error;
# -E reads every page again, so that a docstring's change shows; the site is made anew (no page
# of an older build is left in it), its doctrees beside it.
docs: $(STAMP)
	$(PY) -m rotordrop warm-cache
	rm -rf out/docs
	$(PY) -m sphinx -b html -E -W --keep-going -d out/.doctrees docs out/docs
	@echo "open out/docs/index.html"

lint: $(STAMP)
	$(PY) -m ruff check src tests benchmarks scripts docs examples

# The docs' report screenshot and temperature figure, from examples/thermal_drop.toml (needs
# Chromium).
docs-figures: $(STAMP)
	$(PY) scripts/docs_figures.py

bench: $(STAMP)
	$(PY) benchmarks/bearing.py
	$(PY) benchmarks/touchdown.py
	$(PY) benchmarks/sweep.py

# Numba's on-disk cache does not notice edits in a callee's module: clear it after editing
# kernels (a fresh clone has none).
clean-cache:
	find src -name '*.nbi' -delete -o -name '*.nbc' -delete
	rm -f $(WARM)
