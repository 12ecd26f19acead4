#!/usr/bin/env bash
# The GPU benchmark matrix behind docs/speed.md's "On a real GPU": at
# 1920×1080 and 3840×2160, the fragment pass, the compute entry point,
# adaptive antialiasing in both forms, the original's algorithm restated in
# GLSL and, when given, the original shader itself through the Shadertoy
# host, side by side in one `spheres bench` each; antialiasing on and off at
# the seed's DEPTH 3, and on at DEPTH 8; what `PASS = "auto"` chooses; and
# the frame budget's choice at 4K for 4, 8 and 16.7 ms, each from an empty
# cost cache (so each start measures the adapter's costs first).
# Then the golden frames and a few adaptive ones rendered on this adapter
# through each pass (tar'd into OUT_DIR/frames.tar), for
# tests/suite/gpu_frames.rs to compare with the goldens once unpacked into
# tests/gpu-frames/ADAPTER/.
#
#   scripts/gpu-bench.sh OUT_DIR [SPHERES_BINARY [ORIGINAL.glsl [BEFORE_BINARY]]]
#
# Every line goes to OUT_DIR/bench.log, the adapter's clocks to
# OUT_DIR/smi.txt (at rest) and OUT_DIR/clocks.csv (while it runs). The binary defaults to the release build, so the script
# runs where cargo is missing. BEFORE_BINARY, an earlier build, is timed
# first at each size for the before/after of a change. FRAMES sets the
# frames per run (10); FRAMES_ONLY=1 skips the benchmarks and renders only
# the frames. CONSTANT_SHADER=FILE (from scripts/constant-options-shader.sh)
# times the same entries with the live options as constants beside the
# build's own uniforms, at each size.
set -uo pipefail
out=${1:?usage: scripts/gpu-bench.sh OUT_DIR [SPHERES_BINARY [ORIGINAL.glsl [BEFORE_BINARY]]]}
spheres=${2:-target/release/spheres}
original=${3:-}
before=${4:-}
mkdir -p "$out"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
log="$out/bench.log"
: >"$log"
{ nvidia-smi && nvidia-smi -q -d CLOCK; } >"$out/smi.txt" 2>&1
# The clocks while the benchmarks run, every half second.
nvidia-smi --query-gpu=timestamp,clocks.sm,clocks.mem,power.draw,utilization.gpu --format=csv -lms 500 \
  >"$out/clocks.csv" 2>/dev/null &
sampler=$!
trap 'kill $sampler 2>/dev/null' EXIT
frames=${FRAMES:-10}
glsl=()
[ -n "$original" ] && glsl=(--glsl "$original")

run() {
  echo "== $*" | tee -a "$log"
  timeout 300 "$@" 2>&1 | tee -a "$log"
}

sizes="1920x1080 3840x2160"
[ -n "${FRAMES_ONLY:-}" ] && sizes=""
for size in $sizes; do
  [ -n "$before" ] && run "$before" bench --size "$size" --frames "$frames" --entry fragment --entry compute \
    --entry adaptive --entry adaptive-compute
  [ -n "${CONSTANT_SHADER:-}" ] && run "$spheres" bench --size "$size" --frames "$frames" --entry fragment \
    --entry compute --entry adaptive --entry adaptive-compute --shader "$CONSTANT_SHADER"
  run "$spheres" bench --size "$size" --frames "$frames" --entry fragment --entry compute --entry adaptive \
    --entry adaptive-compute --entry glsl "${glsl[@]}"
  run "$spheres" bench --size "$size" --frames "$frames" --entry fragment --entry compute "${glsl[@]}" \
    --set ANTIALIASING_ENABLED=false
  run "$spheres" bench --size "$size" --frames "$frames" --entry fragment --entry compute --entry adaptive \
    --entry adaptive-compute "${glsl[@]}" --set DEPTH=8
  # What the window costs a frame (the chosen pass and its copy onto an
  # 8-bit target), grid and adaptive; with no --entry, bench says its choice.
  run "$spheres" bench --size "$size" --frames "$frames" --entry window --entry compute
  run "$spheres" bench --size "$size" --frames "$frames" --entry window --entry adaptive-compute \
    --set ANTIALIASING_MODE=adaptive
  run "$spheres" bench --size "$size" --frames "$frames" --set ANTIALIASING_MODE=adaptive
done
# The frame budget at 4K (docs/speed.md): the point chosen for a 4, 8 and
# 16.7 ms frame, its error and the median, before and after a change.
if [ -z "${FRAMES_ONLY:-}" ]; then
  for budget in 4 8 16.7; do
    [ -n "$before" ] && run "$before" bench --size 3840x2160 --frames 600 --set FRAME_BUDGET_MS=$budget
    SPHERES_CACHE_DIR=$(mktemp -d) run "$spheres" bench --size 3840x2160 --frames 600 --set FRAME_BUDGET_MS=$budget
  done
fi

# The golden frames (tests/suite/golden_frames.rs) and adaptive frames, as
# this adapter draws them through each pass: NAME__PASS.png.
frames_dir=$(mktemp -d)
render() {
  for pass in fragment compute; do
    timeout 60 "$spheres" render --size 320x180 --out "$frames_dir/$1__$pass.png" --time "$2" --mouse "$3,0" \
      --set PASS=$pass "${@:4}" >>"$out/render.log" 2>&1
  done
}
# The cases of tests/golden/cases.txt: name, time, mouse x, then --set
# options and +adaptive where the case is drawn in adaptive mode too.
cases=$(dirname "$0")/../tests/golden/cases.txt
grep -v '^#' "$cases" | while read -r name time mouse rest; do
  [ -z "$name" ] && continue
  sets=()
  for word in $rest; do [ "$word" != "+adaptive" ] && sets+=(--set "$word"); done
  render "$name" "$time" "$mouse" "${sets[@]}"
  case " $rest " in *" +adaptive "*) render "adaptive_$name" "$time" "$mouse" "${sets[@]}" --set ANTIALIASING_MODE=adaptive;; esac
done
tar cf "$out/frames.tar" -C "$frames_dir" .
