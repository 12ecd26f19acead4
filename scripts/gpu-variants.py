#!/usr/bin/env python3
"""GPU-oriented variants of shaders/raytracer.wgsl for scripts/gpu-bench.sh.

Writes .gl/switch.wgsl (the scene as a switch over the sphere index instead
of a function-local array, which NVIDIA keeps in local memory when it is
indexed dynamically) and .gl/carried.wgsl (the same, with the hit sphere
carried in the hit instead of looked up again). Both draw the same pixels;
neither is measured on a GPU yet. Run from the repository root:
    python3 scripts/gpu-variants.py
"""
import os
os.makedirs('.gl', exist_ok=True)
s = open('shaders/raytracer.wgsl').read()
start = s.index("/// The ten spheres, the bouncing ones at `heights`")
end = s.index("// ---------------------------------------------------------------------------\n// The camera")
switch_scene = '''struct Scene {
    heights: vec4<f32>,
}

fn build_scene(heights: vec4<f32>) -> Scene {
    return Scene(heights);
}

fn scene_sphere(scene: Scene, index: u32) -> Sphere {
    let white = vec3<f32>(0.9, 0.9, 0.9);
    switch index {
        case 0u: { return bouncing_sphere(vec3<f32>(-1.0, scene.heights[0], 0.0), 1.0, vec3<f32>(0.1, 0.3, 0.7), 0.1, 128.0, 0.3); }
        case 1u: { return bouncing_sphere(vec3<f32>(1.0, scene.heights[1], 0.0), 0.3, vec3<f32>(0.5, 0.1, 0.4), 0.1, 32.0, 0.3); }
        case 2u: { return bouncing_sphere(vec3<f32>(-4.0, scene.heights[2], 2.0), 0.4, vec3<f32>(0.2, 0.8, 0.2), 0.2, 32.0, 0.3); }
        case 3u: { return bouncing_sphere(vec3<f32>(0.5, scene.heights[3], 4.3), 0.7, vec3<f32>(0.1, 0.1, 0.1), 0.5, 32.0, 1.0); }
        case 4u: { return wall_sphere(vec3<f32>(0.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), white, 0.1); }
        case 5u: { return wall_sphere(vec3<f32>(0.0, 5.0, 0.0), vec3<f32>(0.0, -1.0, 0.0), white, 0.1); }
        case 6u: { return wall_sphere(vec3<f32>(-5.0, 0.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), 0.3); }
        case 7u: { return wall_sphere(vec3<f32>(5.0, 0.0, 0.0), vec3<f32>(-1.0, 0.0, 0.0), vec3<f32>(0.0, 0.0, 1.0), 0.3); }
        case 8u: { return wall_sphere(vec3<f32>(0.0, 0.0, -5.0), vec3<f32>(0.0, 0.0, 1.0), white, 0.3); }
        default: { return wall_sphere(vec3<f32>(0.0, 0.0, 15.0), vec3<f32>(0.0, 0.0, -1.0), white, 0.5); }
    }
}

'''
s = s[:start] + switch_scene + s[end:]
s = s.replace("scene: ptr<function, array<Sphere, SPHERE_COUNT>>", "scene: Scene")
s = s.replace("(*scene)[index]", "scene_sphere(scene, index)")
s = s.replace("(*scene)[hit.sphere_index]", "scene_sphere(scene, u32(hit.sphere_index))")
s = s.replace("var scene = build_scene(", "let scene = build_scene(")
s = s.replace("trace(&scene,", "trace(scene,")
assert "(*scene)" not in s and "&scene" not in s
open('.gl/switch.wgsl', 'w').write(s)

old_hit = '''    sphere_index: i32,
    distance: f32,
}'''
assert old_hit in s
c = s.replace(old_hit, '''    sphere_index: i32,
    distance: f32,
    sphere: Sphere,
}''')
old_loop = '''    var hit = Hit(-1, NO_HIT);
    for (var index = 0u; index < SPHERE_COUNT; index++) {
        let distance = sphere_intersect(scene_sphere(scene, index), origin, direction);
        if distance != NO_HIT && (distance < hit.distance || hit.distance == NO_HIT) {
            hit = Hit(i32(index), distance);
        }
    }'''
assert old_loop in c
c = c.replace(old_loop, '''    var hit = Hit(-1, NO_HIT, scene_sphere(scene, 0u));
    for (var index = 0u; index < SPHERE_COUNT; index++) {
        let candidate = scene_sphere(scene, index);
        let distance = sphere_intersect(candidate, origin, direction);
        if distance != NO_HIT && (distance < hit.distance || hit.distance == NO_HIT) {
            hit = Hit(i32(index), distance, candidate);
        }
    }''')
c = c.replace("let sphere = scene_sphere(scene, u32(hit.sphere_index));", "let sphere = hit.sphere;")
assert "hit.sphere;" in c
open('.gl/carried.wgsl', 'w').write(c)
