#!/usr/bin/env bash
# The test command: installs what the tests need when it is missing
# (lavapipe, Xvfb, xdotool, xwd, Chromium), then runs every test on lavapipe
# (and the browser page's test on Chromium's SwiftShader).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --tests
# Mesa warns on every start without it.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
# CI builds once, from a clean checkout: incremental compilation's
# bookkeeping would only cost time there.
[ "${CI:-}" = true ] && export CARGO_INCREMENTAL=0
cargo test --locked "$@"
