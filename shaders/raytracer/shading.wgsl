//! Light, shadow and reflection (chapters 6, 7 and 8): a ray traced
//! through up to DEPTH bounces to its colour.


/// Whether `point` is in a cast shadow (chapter 7): the ray towards the light
/// hits a sphere nearer than the light itself. Which sphere is nearest does
/// not matter here, only whether any hit lies before the light, so the loop
/// keeps one flag and no index (and no early exit, which costs more than it
/// saves on 8-wide CPU SIMD). The spheres tried are the first
/// `occluder_count()` of the scene.
///
/// The robust form needs no root for that: the nearer root t₁ lies in
/// (0, distance) exactly when it lies ahead (`meets_ahead`) and the ray
/// enters the sphere on that stretch (`nearest_approach` below 0). The same decision as comparing t₁, without
/// its square root and division, four times a bounce (docs/speed.md, "Figures behind the code").
fn in_shadow(scene: Scene, point: vec3<f32>, light: Lighting) -> bool {
    var occluded = false;
    for (var index = 0u; index < occluder_count(); index++) {
        let sphere = scene_sphere(scene, index);
        if INTERSECTION == INTERSECTION_ROBUST {
            let quadratic = robust_quadratic(sphere, point, light.to_light);
            let enters = meets_ahead(quadratic) && nearest_approach(quadratic, light.light_distance) < 0.0;
            occluded = occluded | enters;
        } else {
            let distance = sphere_intersect(sphere, point, light.to_light);
            occluded = occluded | (distance != NO_HIT && distance < light.light_distance);
        }
    }
    return occluded;
}

/// How many of the scene's spheres can cast a shadow: the bouncing ones,
/// which come first. The room spheres are skipped: the light (3, 3, 3) lies
/// inside the room, each wall sphere lies entirely behind its anchor plane,
/// and a shaded point lies on the room side of every plane or, on a curved
/// wall, less than the wall's sagitta (at most 20² / (8 · WALL_RADIUS), 0.05
/// at radius 1000) behind one, from where its ray to the light leaves the
/// wall. Below radius 1000 the walls are tested after all.
fn occluder_count() -> u32 {
    return select(BOUNCING_SPHERE_COUNT, SPHERE_COUNT, SHADOW_RAYS_TEST_WALLS || WALL_RADIUS < 1000.0);
}

/// The Phong model's directions at a hit (Formeln 15–18), and how far the
/// light is, computed once for the shading, the shadow ray and the probe's
/// cone test.
struct Lighting {
    to_light: vec3<f32>,
    light_distance: f32,
    /// R·V: the cosine between the reflected light and the way to the camera.
    highlight_cosine: f32,
    /// The specular term before its strength: max(0, R·V) to the power shininess.
    specular: f32,
}

fn lighting(sphere: Sphere, point: vec3<f32>, normal: vec3<f32>, camera_position: vec3<f32>) -> Lighting {
    let to_light = normalize(LIGHT_POSITION - point);
    // The camera position serves every bounce, also for reflected rays, as
    // in the original.
    let to_camera = normalize(camera_position - point);
    // R = reflect(−L, N) = 2(N·L)N − L has unit length already (the
    // original normalises it again), so R·V = 2(N·L)(N·V) − L·V: three dot
    // products instead of building R and normalising it: faster on
    // lavapipe, a level's change in a few pixels (docs/speed.md, "Figures behind the code").
    let along_normal = dot(normal, to_light);
    let highlight_cosine = 2.0 * along_normal * dot(normal, to_camera) - dot(to_light, to_camera);
    let specular = specular_power(max(0.0, highlight_cosine), sphere.shininess);
    return Lighting(to_light, length(LIGHT_POSITION - point), highlight_cosine, specular);
}

/// `base` to the power `exponent`, as the adapter does it fastest (see
/// CPU_ADAPTER).
fn specular_power(base: f32, exponent: f32) -> f32 {
    if CPU_ADAPTER {
        return power_of_two_power(base, exponent);
    }
    return pow(base, exponent);
}

/// How many squarings `power_of_two_power` takes at most: to the power 128.
const SQUARINGS_MAX: u32 = 7u;

/// `base` to the power `exponent`, for an exponent that is a power of two
/// up to 2^SQUARINGS_MAX, as every shininess of the scene is (32 and 128):
/// by squaring, seven multiplications, in place of pow's exp2(exponent ·
/// log2(base)), which lavapipe evaluates with polynomials. Exact to a few
/// ulps, as pow is (two of 691 200 pixels came out a level apart).
fn power_of_two_power(base: f32, exponent: f32) -> f32 {
    var power = base;
    for (var squaring = 1u; squaring <= SQUARINGS_MAX; squaring++) {
        power = select(power, power * power, f32(1u << squaring) <= exponent);
    }
    return power;
}

/// Colour of a point on `sphere` with `normal` under the Phong model
/// (Formeln 12–19), lit unless `shadowed`. In shadow only the ambient term
/// remains (Formel 19): the port follows the document here, not the
/// original's comma-expression slip that let a shadowed reflection keep the
/// previous bounce's diffuse term.
fn shade(sphere: Sphere, normal: vec3<f32>, light: Lighting, shadowed: bool) -> vec3<f32> {
    var intensity = sphere.ambient_strength;
    if !shadowed {
        let diffuse = max(0.0, dot(light.to_light, normal));
        intensity += diffuse + sphere.specular_strength * light.specular;
    }
    return sphere.colour * LIGHT_COLOUR * intensity;
}

/// What tracing one ray found: its colour and, when probing, what the
/// adaptive antialiasing needs to know about the rays around it.
struct Traced {
    colour: vec3<f32>,
    /// A hash of the path: the sphere each bounce hit (or none) and whether
    /// it was in shadow. Rays with the same path see the same surfaces under
    /// the same light, so their colours vary smoothly between them.
    path: u32,
    /// Some ray of the probed cone may take another path, or see a
    /// highlight the centre misses (see `cone_may_differ`).
    near_edge: bool,
}

/// Colour seen along one primary ray, with up to DEPTH − 1 reflections
/// (chapter 8, Formel 22), iteratively since WGSL has no recursion: the first
/// hit gives c₀ and the weight f₀; each later hit adds weight · cₖ and then
/// scales the weight by its own reflectiveness. A ray that escapes adds nothing
/// more, so the loop ends there.
///
/// With `probing`, the ray also stands for the cone `primary_cone` around it
/// (the rays of one pixel's samples): the path is hashed and each bounce that
/// can still change the pixel checks whether the cone meets an edge. The
/// colour is computed the same way either way; `trace` leaves probing out.
fn trace_ray(scene: Scene, camera_position: vec3<f32>,
             primary_direction: vec3<f32>, probing: bool, primary_cone: Cone) -> Traced {
    var colour = BACKGROUND_COLOUR;
    var weight = 1.0;
    var origin = camera_position;
    var direction = primary_direction;
    var path = PATH_HASH_START;
    var near_edge = false;
    var cone = primary_cone;
    // The sphere the ray leaves (none for the primary ray).
    var left_sphere = -1;
    // DEPTH is at least 1; the loop tests for its end last (see
    // `pixel_colour`).
    var bounce = 0u;
    loop {
        let hit = closest_hit(scene, origin, direction);
        if hit.sphere_index < 0 {
            path = extend_path(path, 0u);
            break;
        }
        let sphere = hit_sphere(scene, hit);
        let point = origin + direction * hit.distance;
        let normal = surface_normal(sphere, point);
        let light = lighting(sphere, point, normal, camera_position);
        let shadowed = in_shadow(scene, point, light);
        let hit_colour = shade(sphere, normal, light, shadowed);
        if probing {
            path = extend_path(path, u32(hit.sphere_index + 1) | (u32(shadowed) << 4u));
            // The cone's radius across the ray where it arrives, and the
            // length it covers on the surface (longer where the ray grazes).
            let across = cone.width + cone.spread * hit.distance;
            let along_surface = across / max(abs(dot(direction, normal)), GRAZING_COSINE);
            if !near_edge && weight * BRIGHTEST_HIT >= EDGE_LEVEL {
                near_edge = cone_may_differ(scene, hit, sphere, left_sphere, origin, direction, point, normal,
                                            light, cone, across, along_surface, camera_position, weight);
            }
            // A sphere of radius r turns the normals across a footprint of
            // length l by up to l / r, and the reflected rays by twice that;
            // reflection keeps the bundle's width across the ray.
            cone = Cone(across, cone.spread + CURVATURE_MARGIN * 2.0 * along_surface / sphere.radius);
        }
        if bounce == 0u {
            colour = hit_colour;
        } else {
            colour += weight * hit_colour;
        }
        weight *= sphere.reflectiveness;
        // All later bounces together add at most weight · BRIGHTEST_HIT per
        // bounce left; once that is under half a level the frame cannot
        // change by more than one level, so the ray stops.
        if weight * BRIGHTEST_HIT * f32(DEPTH - 1u - bounce) < HALF_LEVEL {
            break;
        }
        origin = point;
        direction = reflect(direction, normal);
        left_sphere = hit.sphere_index;
        bounce++;
        if bounce >= DEPTH {
            break;
        }
    }
    return Traced(colour, path, near_edge);
}

/// The colour along one primary ray (see `trace_ray`).
fn trace(scene: Scene, camera_position: vec3<f32>, primary_direction: vec3<f32>) -> vec3<f32> {
    return trace_ray(scene, camera_position, primary_direction, false, Cone(0.0, 0.0)).colour;
}
