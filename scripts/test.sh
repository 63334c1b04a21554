#!/usr/bin/env bash
# Set up (scripts/setup.sh), then run every test: unit, property and doctests, exercise and
# grading tests, browser tests, and nbval on the chapter notebooks (strict: stored outputs must
# be current).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MPLBACKEND=Agg PYTHONHASHSEED=0
.venv/bin/python -m ruff check course_lib tests scripts benchmarks solutions/answer_key.py
.venv/bin/python -m pytest -q -ra
.venv/bin/python -m pytest -q --nbval --nbval-current-env \
    --nbval-sanitize-with tests/nbval_sanitize.cfg --nbval-cell-timeout=120 notebooks/
