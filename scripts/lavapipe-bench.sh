#!/usr/bin/env bash
# Adaptive antialiasing against the grid on lavapipe, the issue's two
# sizes, at several rasterizer thread counts: the numbers behind
# docs/adaptive.md's "On a quiet host". Each line of OUT_DIR/lavapipe.log is
# one `spheres bench --entry fragment --entry adaptive` run (the two frames
# alternate within it); OUT_DIR/summary.txt holds the medians and ratios.
# With ORIGINAL.glsl, the original shader is timed beside them once per
# size at the first thread count.
#
#   scripts/lavapipe-bench.sh OUT_DIR [SPHERES_BINARY [ORIGINAL.glsl]]
#
# THREADS (default "1 2 4 8 16"), SIZES ("640x360 1000x563"), RUNS (3) and
# FRAMES (20) set the matrix. Lavapipe is chosen through VK_ICD_FILENAMES,
# so a machine with a GPU measures it too; an ICD set beforehand is kept
# (a lavapipe of another Mesa: for one carried to another machine, its
# libvulkan_lvp.so and the libraries `ldd` lists but libc and libm, on
# LD_LIBRARY_PATH, and a copy of lvp_icd.*.json naming that file).
#
# Time it on an otherwise idle machine: on a loaded VM the adaptive frame's
# three passes suffer more from a descheduled thread than the grid's one.
set -uo pipefail
out=${1:?usage: scripts/lavapipe-bench.sh OUT_DIR [SPHERES_BINARY [ORIGINAL.glsl]]}
spheres=${2:-target/release/spheres}
original=${3:-}
mkdir -p "$out"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
if [ -z "${VK_ICD_FILENAMES:-}" ]; then
  icd=$(ls /usr/share/vulkan/icd.d/lvp_icd.*.json 2>/dev/null | head -n 1)
  [ -n "$icd" ] || { echo "no lavapipe ICD in /usr/share/vulkan/icd.d (apt install mesa-vulkan-drivers)" >&2; exit 1; }
  export VK_ICD_FILENAMES=$icd
fi
log="$out/lavapipe.log"
summary="$out/summary.txt"
{ nproc; lscpu | grep -E "Model name|L3"; cat /proc/loadavg; } >"$log"
: >"$summary"
threads=${THREADS:-1 2 4 8 16}
for t in $threads; do
  for size in ${SIZES:-640x360 1000x563}; do
    grid=() adaptive=()
    for run in $(seq "${RUNS:-3}"); do
      echo "== threads $t size $size run $run" >>"$log"
      result=$(LP_NUM_THREADS=$t "$spheres" bench --size "$size" --frames "${FRAMES:-20}" --entry fragment \
        --entry adaptive 2>&1) || { echo "$result" >&2; exit 1; }
      echo "$result" | grep -E "^(device|fragment|adaptive)" >>"$log"
      grid+=("$(echo "$result" | awk '/^fragment:/ {print $3}' | tr -d ,)")
      adaptive+=("$(echo "$result" | awk '/^adaptive:/ {print $3}' | tr -d ,)")
    done
    python3 - "$t" "$size" "${grid[*]}" "${adaptive[*]}" >>"$summary" <<'EOF'
import statistics, sys
threads, size, grid, adaptive = sys.argv[1], sys.argv[2], sys.argv[3].split(), sys.argv[4].split()
grid, adaptive = [float(g) for g in grid], [float(a) for a in adaptive]
ratios = " / ".join(f"{a / g:.2f}" for g, a in zip(grid, adaptive))
print(f"threads {threads:>2} {size:>9}: grid {' / '.join(f'{g:.1f}' for g in grid)} ms, adaptive "
      f"{' / '.join(f'{a:.1f}' for a in adaptive)} ms, adaptive / grid {ratios}, "
      f"{statistics.median(grid) / statistics.median(adaptive):.2f} times faster")
EOF
  done
done
if [ -n "$original" ]; then
  first=${threads%% *}
  for size in ${SIZES:-640x360 1000x563}; do
    echo "== threads $first size $size against the original" | tee -a "$summary" >>"$log"
    LP_NUM_THREADS=$first "$spheres" bench --size "$size" --frames 3 --entry fragment --entry adaptive \
      --glsl "$original" 2>&1 | grep -E "^(fragment|adaptive|ratio|[^ ]*glsl)" | tee -a "$summary" >>"$log"
  done
fi
cat "$summary"
