# The README's commands. Every target sets up .venv on a fresh machine first.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
MATHJAX := book/_static/mathjax/tex-mml-chtml.js
MATHJAX_NPM ?= mathjax@3.2.2

.PHONY: test book lab bench clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/pip install -q -e '.[test,book,lab,dev]'
	touch $@

test: $(STAMP)
	$(BIN)/python -m pytest

book: $(STAMP) $(MATHJAX)
	$(BIN)/sphinx-build -E -T -W --keep-going -b html book book/_build/html

# MathJax 3 for offline use: the es5/ build of the npm package, fonts included
# (es5/output/chtml/fonts/woff-v2). Extracted in a temp dir, moved into place last.
$(MATHJAX):
	rm -rf $(dir $@)
	set -e; tmp=$$(mktemp -d); trap 'rm -rf "$$tmp"' EXIT; \
	  (cd "$$tmp" && npm pack --silent $(MATHJAX_NPM) >/dev/null && tar -xzf mathjax-*.tgz package/es5); \
	  test -f "$$tmp/package/es5/output/chtml/fonts/woff-v2/MathJax_Main-Regular.woff"; \
	  mkdir -p $(dir $(patsubst %/,%,$(dir $@))); mv "$$tmp/package/es5" $(dir $@)
	test -f $@

bench: $(STAMP)
	$(BIN)/python -m fdes_theory bench

lab: $(STAMP)
	$(BIN)/jupyter lab --allow-root notebooks

clean:
	rm -rf book/_build book/_static/mathjax
