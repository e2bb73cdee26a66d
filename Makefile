# Riser Workbench.  Fresh machine: `make report` (the main job) or `make test`.
# Needs only python3 (with its venv module) and make.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
# Touched after a successful install; older than pyproject.toml means reinstall.
STAMP  := $(VENV)/.installed

.DEFAULT_GOAL := report
.PHONY: venv report test derive clean distclean

venv: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -e '.[test]'
	touch $@

# Build the verification report at report/build/index.html.
report: venv
	$(BIN)/riser report

# Fail if generated/ is stale, then run the tests.
test: venv
	$(BIN)/riser derive --check
	$(BIN)/python -m pytest -q

# Regenerate generated/ from the derivation (after editing the model).
derive: venv
	$(BIN)/riser derive

clean:
	rm -rf report/build build .pytest_cache .hypothesis *.egg-info
	find . -path ./$(VENV) -prune -o -name __pycache__ -type d -prune -exec rm -rf {} +

distclean: clean
	rm -rf $(VENV)
