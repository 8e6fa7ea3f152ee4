#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job: the headless full-cell simulation.
# Extra arguments go to `conchrc run`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${CONCHRC_BUILD_DIR:-$root/build}"
bash "$root/scripts/build.sh"
exec "$build_dir/app/conchrc" run "$@"
