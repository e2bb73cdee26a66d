# Riser Workbench.  Fresh machine: `make report` (the main job) or `make test`.
# Needs only python3 (with its venv module) and make; `make browser` installs
# Debian's chromium (as root) for the browser test and `riser report --pdf`.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
# Touched after a successful install; older than pyproject.toml means reinstall.
STAMP  := $(VENV)/.installed
# Where Debian puts the browser (report/browser.py looks there and on PATH).
CHROMIUM ?= /usr/bin/chromium

.DEFAULT_GOAL := report
.PHONY: venv browser report report-quick verify verify-quick test derive clean distclean

venv: $(STAMP)

# The tests' extras and the peers (MoorDyn: one binary wheel, no dependencies, under a second
# to install): its tests run with the suite instead of being skipped.
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -e '.[test,peers]'
	touch $@

# Headless Chromium for the browser test and the PDF: Debian's package, installed
# with apt-get when missing (root only; otherwise say what to run).
browser:
	@if [ -x "$(CHROMIUM)" ] || command -v chromium >/dev/null 2>&1; then \
	  echo "chromium: $$(command -v chromium || echo $(CHROMIUM))"; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	  echo "installing chromium (apt-get install -y chromium)"; \
	  DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium >/dev/null && \
	  echo "chromium: $$(command -v chromium)"; \
	else \
	  echo "chromium is missing: run 'apt-get install -y chromium' as root (Debian), then 'make test'" >&2; \
	  exit 1; \
	fi

# The main job: every verification case (reusing unchanged records), then the
# report at report/build/index.html (and index.pdf) built from those records.
# The report is built even when a case fails (it shows the failure on top);
# the target then exits with riser verify's status.
report: venv browser
	$(BIN)/riser verify; status=$$?; $(BIN)/riser report --pdf && exit $$status

# The quick cases only, and the report of their records.
report-quick: venv browser
	$(BIN)/riser verify --quick; status=$$?; $(BIN)/riser report && exit $$status

verify: venv
	$(BIN)/riser verify

verify-quick: venv
	$(BIN)/riser verify --quick

# Fail if generated/ is stale or an import breaks the data flow (the layer
# contracts of pyproject.toml), then run the tests (the browser test included)
# on every core (pytest-xdist; each test is independent of the others' order);
# pytest prints the suite's wall time and its slowest tests.
test: venv browser
	$(BIN)/riser derive --check
	$(BIN)/lint-imports
	$(BIN)/python -m pytest -q -n auto --durations=15

# Regenerate generated/ from the derivation (after editing the model).
derive: venv
	$(BIN)/riser derive

clean:
	rm -rf report/build build .pytest_cache .hypothesis *.egg-info
	find . -path ./$(VENV) -prune -o -name __pycache__ -type d -prune -exec rm -rf {} +

distclean: clean
	rm -rf $(VENV) results
