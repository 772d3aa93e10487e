#!/usr/bin/env bash
# Every test: set up, lint (ruff), type-check the pure packages (mypy), then the whole pytest
# suite: unit tests, headless GL tests, CLI tests and windowed tests under Xvfb.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/setup.sh"
cd "$root"
export EGL_PLATFORM="${EGL_PLATFORM:-surfaceless}"
# In CI a missing GL context or display is a failure, never a silent skip.
if [ -n "${CI:-}" ]; then export FXLAB_REQUIRE_GL=1 FXLAB_REQUIRE_DISPLAY=1; fi
echo "== ruff"
.venv/bin/ruff check fxlab tests tools
echo "== mypy (strict, whole package)"
.venv/bin/mypy fxlab
echo "== pytest"
.venv/bin/python -m pytest -q -p no:cacheprovider "$@"
