#!/usr/bin/env bash
# Set up (scripts/setup.sh), then run a robocourse command: `bash scripts/run.sh lab`, `... notes`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
exec .venv/bin/robocourse "$@"
