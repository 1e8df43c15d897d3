# The README's commands. Every target sets up .venv on a fresh machine first: Python >= 3.11
# and make are all it needs.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
EXTRAS  := test,book,lab,dev,fast,mutation
# The locked versions (uv pip compile --generate-hashes), for CPython 3.11 on x86-64 Linux.
# Elsewhere the install falls back to the ranges in pyproject.toml.
LOCK    := requirements/lock.txt
LOCKED_HERE := import platform, sys; sys.exit(not (sys.platform == "linux" and \
	platform.machine() == "x86_64" and \
	sys.implementation.name == "cpython" and sys.version_info[:2] == (3, 11)))

.PHONY: test test-noavx512 book lab bench clean exercises check browser-test lock mutants

$(STAMP): pyproject.toml $(LOCK)
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	@if $(BIN)/python -c '$(LOCKED_HERE)'; then \
	  echo "installing the locked versions of $(LOCK)"; \
	  $(BIN)/pip install -q --require-hashes -r $(LOCK) && \
	  $(BIN)/pip install -q --no-deps -e .; \
	else \
	  echo "$(LOCK) is for CPython 3.11 on x86-64 Linux, this is $$($(BIN)/python -c \
	    'import platform; print(platform.python_implementation(), platform.python_version(), \
	    platform.system(), platform.machine())'): installing the ranges of pyproject.toml"; \
	  $(BIN)/pip install -q -e '.[$(EXTRAS)]'; \
	fi
	touch $@

# Re-resolve the lock after editing pyproject.toml's dependencies: pins that still satisfy it
# are kept. `make lock UPGRADE=1` moves every pin to the newest release allowed.
lock: $(STAMP)
	$(BIN)/uv pip compile pyproject.toml $(foreach e,$(subst $(comma), ,$(EXTRAS)),--extra $(e)) \
	  --python-version 3.11 --python-platform x86_64-unknown-linux-gnu --generate-hashes \
	  --custom-compile-command "make lock" $(if $(UPGRADE),--upgrade) -q -o $(LOCK)
comma := ,

test: $(STAMP)
	$(BIN)/python -m pytest

# The simulator-dependent tests again with numpy's AVX-512 code switched off, as on a CPU
# without AVX-512 (there, and on any such CPU, this runs the same code as `make test`).
# tests/cpu.py prints the AVX-512 targets this numpy dispatches; CI runs this after `make test`.
# The reliability notebook is left out (it would add about 100 s to the 2-3 minutes):
# `make test-noavx512 WITH_NOTEBOOK=1` runs it too.
NOAVX512_TESTS := tests/sim tests/test_nav.py tests/test_pulling.py tests/test_attention.py \
	tests/test_faults.py tests/test_localization.py tests/test_ch3_results.py \
	tests/test_sensitivity.py tests/test_episode_paths.py tests/test_fast_paths.py \
	tests/test_sweep.py
RELIABILITY_NB := "tests/test_notebooks.py::test_notebook_runs_and_is_reproducible[reliability.md]"
test-noavx512: $(STAMP)
	@off="$$($(BIN)/python tests/cpu.py)"; \
	  echo "NPY_DISABLE_CPU_FEATURES=$$off"; \
	  NPY_DISABLE_CPU_FEATURES="$$off" $(BIN)/python -m pytest -p no:cacheprovider \
	    $(NOAVX512_TESTS) $(if $(WITH_NOTEBOOK),$(RELIABILITY_NB))

book: $(STAMP)
	$(BIN)/sphinx-build -E -T -W --keep-going -b html book book/_build/html
	$(MAKE) browser-test

# Opens the built book in headless Chromium (skips, saying why, without chromium).
browser-test: $(STAMP)
	$(BIN)/python -m pytest tests/test_book_browser.py -q -rs -p no:cacheprovider

# The student edition: the exercise notebooks without solutions, in build/student/.
# A notebook a student has edited there is kept; the fresh copy goes alongside (NAME.new.md).
exercises: $(STAMP)
	$(BIN)/python -m fdes_theory.classroom student-edition --out build/student

# make check EX=ex01_next_state [NB=path/to/notebook.md]
check: $(STAMP)
	@test -n "$(EX)" || { echo "usage: make check EX=<name> [NB=notebook.md]; exercises:"; \
	  $(BIN)/python -m fdes_theory.classroom list; exit 2; }
	$(BIN)/python -m fdes_theory.classroom check $(EX) $(if $(NB),--notebook $(NB))

# Mutation testing of the core (not run in CI): prints the score and the survivors and keeps
# them in tests/mutation/score.json, which the book shows. FILES=fdes_theory/algebra.py runs
# one module (score.json is then left alone).
mutants: $(STAMP)
	$(BIN)/python tests/mutation/score.py $(if $(JOBS),--jobs $(JOBS)) $(FILES)

bench: $(STAMP)
	$(BIN)/python -m fdes_theory bench

# JupyterLab on the repository (notebooks/, exercises/, build/student/): jupytext.toml
# pairs every .md notebook with an .ipynb copy, and the settings in .jupyter/lab open
# .md files as notebooks on a double click.
lab: $(STAMP)
	JUPYTERLAB_SETTINGS_DIR=$(CURDIR)/.jupyter/lab/user-settings \
	  $(BIN)/jupyter lab --allow-root --ServerApp.root_dir=$(CURDIR)

clean:
	rm -rf book/_build
