# The README's commands. Every target sets up .venv on a fresh machine first.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
MATHJAX := book/_static/mathjax/tex-mml-chtml.js
MATHJAX_NPM ?= mathjax@3.2.2

.PHONY: test book lab bench clean exercises check browser-test mutants

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/pip install -q -e '.[test,book,lab,dev,fast,mutation]'
	touch $@

test: $(STAMP)
	$(BIN)/python -m pytest

book: $(STAMP) $(MATHJAX)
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

# MathJax 3 for offline use: the es5/ build of the npm package, fonts included
# (es5/output/chtml/fonts/woff-v2). Extracted in a temp dir, moved into place last.
$(MATHJAX):
	rm -rf $(dir $@)
	set -e; tmp=$$(mktemp -d); trap 'rm -rf "$$tmp"' EXIT; \
	  (cd "$$tmp" && npm pack --silent $(MATHJAX_NPM) >/dev/null && tar -xzf mathjax-*.tgz package/es5); \
	  test -f "$$tmp/package/es5/output/chtml/fonts/woff-v2/MathJax_Main-Regular.woff"; \
	  mkdir -p $(dir $(patsubst %/,%,$(dir $@))); mv "$$tmp/package/es5" $(dir $@)
	test -f $@

# Mutation testing of the core (not run in CI): prints the score and the survivors and keeps
# them in tests/mutation/score.json, which the book shows. FILES=fdes_theory/algebra.py runs
# one module (score.json is then left alone).
mutants: $(STAMP)
	$(BIN)/python tests/mutation/score.py $(FILES)

bench: $(STAMP)
	$(BIN)/python -m fdes_theory bench

# JupyterLab on the repository (notebooks/, exercises/, build/student/): jupytext.toml
# pairs every .md notebook with an .ipynb copy, and the settings in .jupyter/lab open
# .md files as notebooks on a double click.
lab: $(STAMP)
	JUPYTERLAB_SETTINGS_DIR=$(CURDIR)/.jupyter/lab/user-settings \
	  $(BIN)/jupyter lab --allow-root --ServerApp.root_dir=$(CURDIR)

clean:
	rm -rf book/_build book/_static/mathjax
