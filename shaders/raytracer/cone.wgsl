//! Adaptive antialiasing's probe: the cone around a pixel's centre ray
//! and the tests for whether its nine sample rays may see different paths.

// The probe traces a pixel's centre sample as the axis of a cone that holds
// all nine sample rays, and asks at every bounce that can still change the
// pixel whether some ray of the cone may take another path than the axis:
// hit another sphere (a silhouette, a corner of the room), cross a shadow's
// edge, or catch a highlight the axis misses. That test is what keeps thin
// features: one narrower than a pixel, between the centres of two pixels, is
// invisible to their centre samples but not to the cone around them.

/// The bundle of a pixel's sample rays, as a cone around the centre ray:
/// `width` at the ray's origin, growing by `spread` per unit of distance.
struct Cone {
    width: f32,
    spread: f32,
}

/// The cone's radius at the screen for the seed's samples, in pixels: they
/// lie 0.3 px from the centre in x and y, √(0.3² + 0.3²) = 0.4243 px on the
/// diagonal (an n × n grid's: `sample_cone_pixels`). Up to the first curved
/// bounce this holds them exactly: the primary rays and their mirror images
/// in the flat-enough walls stay within it.
const CONE_PIXELS: f32 = 0.43;
/// What a curved surface does to the cone is taken to first order: across a
/// footprint of length l a sphere of radius r turns the normals by l / r.
/// That underestimates where the axis meets a sphere near its silhouette
/// (the rays farther out land where the surface turns faster: up to twice
/// the turn), so every turn derived from curvature is taken this many times.
const CURVATURE_MARGIN: f32 = 2.0;
/// A bounce whose whole contribution is under this (one 8-bit level) cannot
/// change the pixel visibly, whatever its cone meets.
const EDGE_LEVEL: f32 = 1.0 / 255.0;
/// Below this cosine between ray and normal a footprint is taken as this
/// long: grazing footprints are long, and the tests grow with them.
const GRAZING_COSINE: f32 = 0.05;
/// Farther than anything in the room.
const FAR: f32 = 1e30;
/// FNV-1a, for hashing paths.
const PATH_HASH_START: u32 = 2166136261u;
const PATH_HASH_PRIME: u32 = 16777619u;

fn extend_path(path: u32, step: u32) -> u32 {
    return (path ^ step) * PATH_HASH_PRIME;
}

// The cone's tests compare how near the axis comes to a sphere's centre
// (`nearest_approach`) with the sphere grown or shrunk by the cone's width
// w: (r ± w)² − r² = w(w ± 2r). One value serves both, and a few
// operations decide each width.

/// Whether some ray within `width` of the axis may touch the sphere of
/// `radius` that the axis approaches as near as `nearest` (see
/// `nearest_approach`): the axis against the sphere grown by `width`.
fn cone_touches(nearest: f32, radius: f32, width: f32) -> bool {
    return nearest <= width * (width + 2.0 * radius);
}

/// Whether every ray within `width` of the axis hits the sphere of
/// `quadratic` (approached as near as `nearest`): the axis against the
/// sphere shrunk by `width`, which must start outside it (c > (r − w)² − r²).
fn cone_surely_hits(quadratic: Quadratic, nearest: f32, radius: f32, width: f32) -> bool {
    let shrunk = width * (width - 2.0 * radius);
    return radius > width && quadratic.c > shrunk && nearest <= shrunk;
}

/// Whether some ray of the cone that arrives around `point` on `sphere`,
/// the one `hit` hit, may see something else than the axis: another first hit, another
/// shadow, or a brighter highlight. `across` is the cone's radius across the
/// ray there, `along_surface` the length it covers on the surface, `weight`
/// the bounce's share of the pixel. The cone leaves `left_sphere` (−1: the
/// camera), which, being convex, none of its rays can hit again.
fn cone_may_differ(scene: Scene, hit: Hit, sphere: Sphere, left_sphere: i32, origin: vec3<f32>,
                   direction: vec3<f32>, point: vec3<f32>, normal: vec3<f32>, light: Lighting, cone: Cone,
                   across: f32, along_surface: f32, camera_position: vec3<f32>, weight: f32) -> bool {
    let to_light = light.to_light;
    let light_distance = light.light_distance;
    let hit_index = u32(hit.sphere_index);
    // Another first hit: the cone slips off the hit sphere's silhouette...
    let own = robust_quadratic(sphere, origin, direction);
    var differs = !cone_surely_hits(own, nearest_approach(own, FAR), sphere.radius, across);
    // ...or touches a bouncing sphere before it (rays that land farther
    // along the surface than the axis travel up to `along_surface` more)...
    let reach = hit.distance + along_surface;
    let widest = cone.width + cone.spread * reach;
    for (var index = 0u; index < BOUNCING_SPHERE_COUNT; index++) {
        let other = scene_sphere(scene, index);
        let touched = cone_touches(nearest_approach(robust_quadratic(other, origin, direction), reach), other.radius, widest);
        differs = differs | (index != hit_index && i32(index) != left_sphere && touched);
    }
    // ...or lands so close to a wall that part of it lands there (a corner;
    // from inside the room a wall can come before the hit only there). The
    // footprint is an ellipse on the surface: `along_surface` in the
    // direction the ray runs along it, `across` crosswise. The distance to
    // a wall is taken to its anchor's tangent plane: the wall sphere lies
    // wholly behind that plane, so no point of the room is nearer to the
    // wall than to the plane, and the test can only flag more.
    // Each wall faces along an axis, so the footprint's reach towards it is
    // that axis's component of the reach along all three.
    let lengthwise = normalize(direction - dot(direction, normal) * normal + 1e-6 * normal.yzx);
    let crosswise = cross(normal, lengthwise);
    let reach_along_axes = along_surface * abs(lengthwise) + across * abs(crosswise);
    for (var index = BOUNCING_SPHERE_COUNT; index < SPHERE_COUNT; index++) {
        let wall = scene_sphere(scene, index);
        let reach_towards = dot(reach_along_axes, abs(wall.facing));
        let wall_near = dot(point - wall.anchor, wall.facing) < reach_towards;
        differs = differs | (index != hit_index && i32(index) != left_sphere && wall_near);
    }
    // Another shadow: where the hit sphere turns away from the light (or
    // nearly: across the footprint the normals turn by up to footprint /
    // radius, the light's direction by footprint / distance), a ray to the
    // light starts into the sphere itself, and whether that counts as its
    // own shadow is decided by the last bits of the intersection: the
    // highlight, the one term the shadow then takes away, flickers there
    // (below, with the highlight)...
    let light_turn = CURVATURE_MARGIN * along_surface / sphere.radius + along_surface / light_distance;
    let may_shadow_itself = dot(normal, to_light) <= light_turn;
    // ...or some ray to the light passes an occluder that the axis's ray
    // misses, or the other way round. The footprint's rays to the light lie
    // within its width across the light's direction, and they converge on
    // the light: at an occluder whose nearest approach is at t* (less its
    // radius, to be safe) they lie within that width times 1 − t* / distance.
    // (|a × l| = √(1 − (a·l)²) for unit vectors: a dot product, not a cross
    // product and a length.)
    let lengthwise_to_light = dot(lengthwise, to_light);
    let crosswise_to_light = dot(crosswise, to_light);
    let across_light = along_surface * sqrt(max(0.0, 1.0 - lengthwise_to_light * lengthwise_to_light))
                     + across * sqrt(max(0.0, 1.0 - crosswise_to_light * crosswise_to_light));
    let per_light_distance = 1.0 / light_distance;
    for (var index = 0u; index < occluder_count(); index++) {
        let occluder = scene_sphere(scene, index);
        let quadratic = robust_quadratic(occluder, point, to_light);
        let converged = clamp(1.0 - (-quadratic.half_b - occluder.radius) * per_light_distance, 0.0, 1.0);
        let width = across_light * converged;
        let nearest = nearest_approach(quadratic, light_distance);
        let partly = cone_touches(nearest, occluder.radius, width) != cone_surely_hits(quadratic, nearest, occluder.radius, width);
        differs = differs | (index != hit_index && partly);
    }
    // A brighter highlight: across the footprint the reflected light turns
    // by up to twice the normal's turn (footprint / radius), and the
    // directions to light and camera turn a little; the highlight's peak may
    // lie that much closer than at the axis: cos(a − turn) = cos a cos turn
    // + sin a sin turn, with cos and sin of the small turn to second order.
    let cosine = clamp(light.highlight_cosine, -1.0, 1.0);
    let turn = min(CURVATURE_MARGIN * 2.0 * along_surface / sphere.radius + along_surface / light_distance
                   + along_surface / length(camera_position - point), 1.0);
    let sine = sqrt(max(0.0, 1.0 - cosine * cosine));
    let turned = select(cosine * (1.0 - 0.5 * turn * turn) + sine * turn, 1.0, sine <= turn);
    let brightest = specular_power(max(0.0, turned), sphere.shininess);
    let at_axis = light.specular;
    let colour = sphere.colour * LIGHT_COLOUR;
    let strongest = max(colour.r, max(colour.g, colour.b)) * sphere.specular_strength * weight;
    // A highlight much wider than the turn (its lobe pow(cos a, n) is about
    // 1 / √n wide) is resolved by the neighbouring centres, whose colours
    // then decide; only a narrower one can hide between them.
    let unresolved = turn * sqrt(sphere.shininess) > 1.0 / 3.0;
    differs = differs | (unresolved && strongest * (brightest - at_axis) > EDGE_LEVEL);
    differs = differs | (may_shadow_itself && strongest * brightest > EDGE_LEVEL);
    return differs;
}
