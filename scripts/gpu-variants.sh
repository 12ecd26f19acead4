#!/usr/bin/env bash
# The grid's compute pass against variants of its shader, side by side on
# one adapter (docs/speed.md, "Variants of the compute grid"): other
# workgroup shapes (occupancy and coherence), the live options read as
# constants instead of uniforms (registers and folding), and "sample lanes",
# where the lanes of a workgroup trace the nine samples of a few pixels each
# instead of one pixel's nine in turn, summed through workgroup memory in
# the shipped order (the same bytes). Every variant is the build's own
# shader (`spheres shader`) with `cs_main` changed, so it tests that one
# change alone.
#
#   scripts/gpu-variants.sh OUT_DIR [SPHERES_BINARY]
#
# Writes the variants into OUT_DIR and each timing line into
# OUT_DIR/variants.log: at 3840×2160 and 1920×1080, DEPTH 3 and 8, two
# rounds, the shipped shader first in each (SIZES="WxH ..." for others).
# Meant for a GPU; on lavapipe each frame at those sizes takes seconds.
set -uo pipefail
out=${1:?usage: scripts/gpu-variants.sh OUT_DIR [SPHERES_BINARY]}
spheres=${2:-target/release/spheres}
here=$(dirname "$0")
mkdir -p "$out"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
"$spheres" shader >"$out/shipped.wgsl" || exit 1
bash "$here/constant-options-shader.sh" "$spheres" >"$out/constants.wgsl" || exit 1

python3 - "$out" <<'EOF'
import pathlib, sys

out = pathlib.Path(sys.argv[1])
shipped = (out / "shipped.wgsl").read_text()
head = "@compute @workgroup_size(8, 8)\nfn cs_main"
start = shipped.index(head)
end = shipped.index("\n}\n", start) + 3


def with_cs_main(name, entry):
    (out / f"{name}.wgsl").write_text(shipped[:start] + entry + shipped[end:])


for x, y in [(16, 4), (4, 16), (32, 1), (32, 2), (8, 4), (16, 16)]:
    with_cs_main(f"tile_{x}x{y}", shipped[start:end].replace("(8, 8)", f"({x}, {y})", 1))


def sample_lanes(shape, lanes, pixel):
    """A workgroup of `lanes` invocations over `lanes` pixels: pass j traces
    pair k = lane + lanes * j, sample k % 9 of pixel k / 9 (placed by
    `pixel`, a WGSL expression of k and the workgroup's id)."""
    pairs = lanes * 9
    return f"""var<workgroup> sample_colours: array<vec3<f32>, {pairs}>;
@compute @workgroup_size({shape})
fn cs_main(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) lane: u32) {{
    let size = vec2<u32>(frame.resolution);
    let constants = frame_constants();
    let scene = build_scene(constants.bounce_heights);
    for (var j = 0u; j < 9u; j++) {{
        let k = lane + {lanes}u * j;
        let p = {pixel};
        var c = vec3<f32>(0.0);
        if p.x < size.x && p.y < size.y {{
            let frag_coord = vec2<f32>(f32(p.x) + 0.5, frame.resolution.y - (f32(p.y) + 0.5)) + frame.jitter;
            let direction = primary_ray_direction(frag_coord + grid_sample_offset(k % 9u), frame.resolution,
                                                  constants.camera);
            c = trace(scene, constants.camera.position, direction);
        }}
        sample_colours[k] = c;
    }}
    workgroupBarrier();
    let k = lane * 9u;
    let p = {pixel};
    if p.x < size.x && p.y < size.y {{
        var colour = vec3<f32>(0.0);
        for (var s = 0u; s < 9u; s++) {{
            colour += sample_colours[k + s];
        }}
        textureStore(compute_target, p, vec4<f32>(colour / 9.0, 1.0));
    }}
}}
"""


with_cs_main("lanes_row64", sample_lanes("64", 64, "vec2<u32>(group.x * 64u + k / 9u, group.y)"))
with_cs_main("lanes_tile8x8", sample_lanes("8, 8", 64,
             "vec2<u32>(group.x * 8u + (k / 9u) % 8u, group.y * 8u + (k / 9u) / 8u)"))
with_cs_main("lanes_warp8x4", sample_lanes("8, 4", 32,
             "vec2<u32>(group.x * 8u + (k / 9u) % 8u, group.y * 4u + (k / 9u) / 8u)"))
EOF
[ $? -eq 0 ] || exit 1

log="$out/variants.log"
: >"$log"
for size in ${SIZES:-3840x2160 1920x1080}; do
  for depth in 3 8; do
    for round in 1 2; do
      for shader in "$out"/shipped.wgsl "$out"/constants.wgsl "$out"/tile_*.wgsl "$out"/lanes_*.wgsl; do
        median=$(timeout 120 "$spheres" bench --size "$size" --frames 20 --entry compute --shader "$shader" \
          --set DEPTH=$depth 2>&1 | sed -n 's/^compute: *median_ms: \([0-9.]*\).*/\1/p')
        echo "$size DEPTH=$depth round $round $(basename "$shader" .wgsl) ${median:-failed}" | tee -a "$log"
      done
    done
  done
done
"$spheres" bench --size 64x36 --frames 1 --entry compute 2>&1 | grep '^device' | tee -a "$log"
