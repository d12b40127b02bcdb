# Two commands on a fresh machine: `make demo` and `make test`.
# Each creates .venv if it is missing and installs what it needs into it.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.zmpq-installed
OUT ?= out

.PHONY: demo test lint typecheck pytest docs bench clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test,docs,mujoco]"
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/zmpq robots
	$(BIN)/zmpq stand --robot talos
	$(BIN)/zmpq walk --robot talos --steps 20 --step-length 0.2 --push 4.0:y:80:0.1 --out $(OUT)/walk

lint: $(STAMP)
	$(BIN)/ruff check zmpq tests bench examples
	$(BIN)/ruff format --check zmpq tests bench examples

typecheck: $(STAMP)
	$(BIN)/mypy zmpq

pytest: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python -m pytest -q

docs: $(STAMP)
	$(BIN)/sphinx-build -W --keep-going -q -b html docs docs/_build/html

test: lint typecheck pytest docs

bench: $(STAMP)
	for script in bench/bench_*.py; do $(BIN)/python $$script || exit 1; done

clean:
	rm -rf $(VENV) $(OUT) docs/_build .pytest_cache .mypy_cache .ruff_cache
