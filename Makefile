# Quick start: `make demo` (set up + end-to-end demo on the simulator), `make test` (set up + tests).
.PHONY: setup demo test test-all
setup:
	@bash scripts/setup_env.sh

demo: setup
	.venv/bin/unitachand demo --out outputs/demo

test: setup
	.venv/bin/python -m pytest -q

test-all: setup
	.venv/bin/python -m pytest -q -m ""
