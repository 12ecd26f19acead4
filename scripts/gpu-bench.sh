#!/usr/bin/env bash
# The GPU benchmark matrix behind the README's "On a real GPU" table: the
# fragment pass, the compute entry point and the original's GLSL through the
# Shadertoy host, side by side in one run, at 1920×1080 and 3840×2160 with
# antialiasing on and off at the seed's DEPTH 3; then the speed/accuracy
# sweep at 1920×1080.
#
#   scripts/gpu-bench.sh OUT_DIR [SPHERES_BINARY [VARIANT.wgsl ...]]
#
# Every line of every run goes to OUT_DIR/bench.log; the sweep writes its
# table, CSV and chart into OUT_DIR/sweep. The binary defaults to the release
# build, so the script runs where cargo is missing, given the binary. Each
# VARIANT shader is timed the same way right after the built-in one, with
# the GLSL host beside it in each run as the common yardstick
# (for example the shipped shader of an earlier commit). FRAMES sets
# the frames per run (30), SWEEP=0 skips the sweep, SWEEP_SIZE, SWEEP_FRAMES
# and SWEEP_REFERENCE_GRID shape it.
set -uo pipefail
out=${1:?usage: scripts/gpu-bench.sh OUT_DIR [SPHERES_BINARY [VARIANT.wgsl ...]]}
spheres=${2:-target/release/spheres}
variants=("${@:3}")
mkdir -p "$out"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
log="$out/bench.log"
: >"$log"

for size in 1920x1080 3840x2160; do
  for aa in true false; do
    for shader in "" "${variants[@]}"; do
      echo "== bench --size $size --set ANTIALIASING_ENABLED=$aa ${shader:+--shader $shader}" | tee -a "$log"
      "$spheres" bench --size "$size" --frames "${FRAMES:-30}" --entry fragment --entry compute --entry glsl \
        --set "ANTIALIASING_ENABLED=$aa" ${shader:+--shader "$shader"} 2>&1 | tee -a "$log"
    done
  done
done
# The sweep comes last: it is the longest, and the table above matters most.
# SWEEP=0 leaves it out.
[ "${SWEEP:-1}" = 0 ] && exit 0
sweep_size=${SWEEP_SIZE:-1920x1080}
echo "== bench --sweep --size $sweep_size" | tee -a "$log"
"$spheres" bench --sweep --size "$sweep_size" --frames "${SWEEP_FRAMES:-15}" \
  --reference-grid "${SWEEP_REFERENCE_GRID:-6}" --out "$out/sweep" 2>&1 | tee -a "$log"
