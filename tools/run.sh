#!/usr/bin/env bash
# The main job: set up, then open the workbench on the default effect when a display is
# available, or render the default effect headlessly to a PNG and print where it is.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/setup.sh"
cd "$root"
exec .venv/bin/fxlab start "$@"
