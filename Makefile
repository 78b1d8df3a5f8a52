# Two commands do all the set-up on a fresh machine:
#   make run    the main job: boomdeploy reproduce into out/ (creates .venv on first use)
#   make test   the test suite on both cores (creates .venv and installs Chromium on first use); .ci/run calls exactly this
#   make test-fast  everything but the tests marked slow, for the edit-test loop (about a minute)
# and one for the documentation:
#   make site   the documentation site into site/ (docs/build_site.py; open site/index.html)
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin

.PHONY: run test test-fast site chromium clean

$(BIN)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test,docs]"
	touch $@

# Debian's Chromium for the site's browser test: installed when missing (CI runs as root), else nothing.
chromium:
	@command -v chromium >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing Debian's chromium (the site's browser test)"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
	  else echo "chromium is missing: run 'sudo apt-get install chromium' (the site's test needs it)" >&2; exit 1; fi; }

run: $(BIN)/.installed
	$(BIN)/boomdeploy reproduce --out out

# two workers (the machine's cores); a test file stays on one worker (--dist loadfile), because the
# site's test builds into one fixed folder and a module's fixtures are built once
test: $(BIN)/.installed chromium
	$(BIN)/python -m pytest -n 2 --dist loadfile

test-fast: $(BIN)/.installed
	$(BIN)/python -m pytest -n 2 --dist loadfile -m "not slow"

site: $(BIN)/.installed chromium
	$(BIN)/python docs/build_site.py --check

clean:
	rm -rf $(VENV) out site build docs/gallery docs/notebooks
