#!/usr/bin/env bash
# The test command: installs what the tests need when it is missing
# (lavapipe, Xvfb, xdotool, xwd, Chromium), then runs every test on lavapipe
# (and the browser page's test on Chromium's SwiftShader), the timed ones
# last and alone.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --tests
# Mesa warns on every start without it.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
# CI builds once, from a clean checkout: incremental compilation's
# bookkeeping would only cost time there.
[ "${CI:-}" = true ] && export CARGO_INCREMENTAL=0
cargo test --locked "$@"
# The tests that hold a frame time (the window under a frame budget) need
# the machine to themselves, so they are ignored above and run here one at
# a time; with arguments (a filter) only the tests asked for run.
if [ $# -eq 0 ]; then
  cargo test --locked --test suite -- --ignored --test-threads 1
fi
