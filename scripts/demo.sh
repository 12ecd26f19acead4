#!/usr/bin/env bash
# The demo: installs a Vulkan driver when none is there (lavapipe runs on
# the CPU; a real GPU's driver is used when present), then opens the window.
# Arguments go to `spheres`, for example: scripts/demo.sh --set DEPTH=5
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
cargo run --release --locked -- "$@"
