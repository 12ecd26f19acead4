//! Ray-sphere intersection (chapters 4 and 5), robust and textbook, and
//! the nearest hit of a ray in the scene.


/// Distance along the unit direction `direction` from `origin` to the nearer
/// intersection with `sphere`, or NO_HIT. Formeln 10 and 11 with ‖D‖ = 1:
/// only the nearer root t₁ counts, and only when it lies ahead (t₁ > 0), so a
/// ray that starts on a sphere's outside surface and leaves it never hits it.
fn sphere_intersect(sphere: Sphere, origin: vec3<f32>, direction: vec3<f32>) -> f32 {
    if INTERSECTION == INTERSECTION_ROBUST {
        return sphere_intersect_robust(sphere, origin, direction);
    }
    return sphere_intersect_textbook(sphere, origin, direction);
}

/// The same root without cancellation, for any radius in f32.
///
/// With q = origin − anchor and centre = anchor − r·n, the quadratic's terms
/// become b' = D·q + r (D·n) and c = |K − A|² − r² = q·q + 2r (q·n): the two
/// r² that the textbook form subtracts never appear. The nearer root is then
/// taken as t₁ = c / (√(b'² − c) − b'), which adds two positive numbers where
/// (−b' − √(b'² − c)) would subtract two nearly equal ones. A ray heading away
/// from the centre (b' ≥ 0) or starting inside or on the sphere (c ≤ 0) has
/// no positive nearer root, exactly as in the textbook form.
fn sphere_intersect_robust(sphere: Sphere, origin: vec3<f32>, direction: vec3<f32>) -> f32 {
    return nearer_root(robust_quadratic(sphere, origin, direction));
}

/// The robust form's terms for one ray and one sphere.
struct Quadratic {
    half_b: f32,
    c: f32,
    discriminant: f32,
}

fn robust_quadratic(sphere: Sphere, origin: vec3<f32>, direction: vec3<f32>) -> Quadratic {
    let from_anchor = origin - sphere.anchor;
    let half_b = dot(direction, from_anchor) + sphere.radius * dot(direction, sphere.facing);
    let c = dot(from_anchor, from_anchor) + 2.0 * sphere.radius * dot(from_anchor, sphere.facing);
    return Quadratic(half_b, c, half_b * half_b - c);
}

/// The least value of the quadratic f(t) = t² + 2b't + c on 0 ≤ t ≤ `t_max`,
/// at its vertex t* = −b' clamped into that stretch. With a unit direction,
/// f(t) + r² is the squared distance of the ray's point at t from the
/// sphere's centre, so this is how near the ray comes to the centre on the
/// stretch, as a squared distance less r²: below 0, the stretch enters the
/// sphere. No square root and no division, unlike the root itself.
fn nearest_approach(quadratic: Quadratic, t_max: f32) -> f32 {
    let t = clamp(-quadratic.half_b, 0.0, t_max);
    return t * (t + 2.0 * quadratic.half_b) + quadratic.c;
}

/// Whether the nearer root lies ahead: the ray starts outside the sphere
/// (c > 0), heads towards its centre (b' < 0) and its line meets the sphere
/// (b'² − c > 0).
fn meets_ahead(quadratic: Quadratic) -> bool {
    return quadratic.half_b < 0.0 && quadratic.c > 0.0 && quadratic.discriminant > 0.0;
}

/// t₁ = c / (√(b'² − c) − b'), or NO_HIT.
fn nearer_root(quadratic: Quadratic) -> f32 {
    if !meets_ahead(quadratic) {
        return NO_HIT;
    }
    return quadratic.c / (sqrt(quadratic.discriminant) - quadratic.half_b);
}

/// The original's form: the quadratic with the full centre, as Formel 11
/// writes it. Exact enough for the seed's radius; for radii of 10⁶ and more
/// its |K − A|² − r² loses most digits in f32.
fn sphere_intersect_textbook(sphere: Sphere, origin: vec3<f32>, direction: vec3<f32>) -> f32 {
    let to_origin = origin - sphere.centre;
    let b = 2.0 * dot(direction, to_origin);
    // |K − A|² as the original computes it: the length, squared.
    let distance_to_centre = length(to_origin);
    let c = distance_to_centre * distance_to_centre - sphere.radius * sphere.radius;
    let discriminant = b * b - 4.0 * c;
    if discriminant > 0.0 {
        let nearer = (-b - sqrt(discriminant)) / 2.0;
        if nearer > 0.0 {
            return nearer;
        }
    }
    return NO_HIT;
}

struct Hit {
    /// Index into the scene, or −1 for a ray that hits nothing.
    sphere_index: i32,
    distance: f32,
    /// On a CPU adapter, the sphere hit (any sphere for a miss), carried
    /// along rather than built again from its index: a switch whose index
    /// varies across lavapipe's SIMD lanes runs every case, which cost more
    /// than keeping the nearest candidate's properties does. On a GPU the
    /// properties would hold registers through the loop: see `hit_sphere`.
    sphere: Sphere,
}

/// The nearest sphere along the ray (chapter 5): every sphere that can be
/// hit is tried and the smallest positive distance wins (for the bouncing
/// spheres, without computing every distance: below).
///
/// Of the room's six spheres, the ray can reach only the three it heads
/// towards, one per axis: each room sphere lies behind its surface, and a
/// ray running away from a surface (D·n ≥ 0) never meets it before the
/// surface ahead of it, if at all (its nearer root is negative or, at a
/// grazing angle, far beyond the room). So three walls are tried instead of
/// six, chosen per ray without a branch; the nearest hit is the same.
fn closest_hit(scene: Scene, origin: vec3<f32>, direction: vec3<f32>) -> Hit {
    var hit = Hit(-1, NO_HIT, scene_sphere(scene, 0u));
    if INTERSECTION == INTERSECTION_ROBUST {
        // The bouncing spheres never overlap (across the floor their centres
        // lie farther apart than their radii together, at any height), so a
        // ray's stretches inside them are disjoint, and the one it enters
        // first is the one whose stretch's middle, the vertex t* = −b',
        // comes first. So the root, with its square root and division, is
        // taken once, for that sphere, instead of once for each (faster on
        // lavapipe: docs/speed.md, "Figures behind the code"), frames bit for bit. (The room's
        // spheres overlap beyond its corners, so they compare their roots.)
        // The nearest so far, its vertex −b' starting beyond the room.
        var nearest = Quadratic(-FAR, 0.0, 0.0);
        for (var index = 0u; index < BOUNCING_SPHERE_COUNT; index++) {
            let sphere = scene_sphere(scene, index);
            let quadratic = robust_quadratic(sphere, origin, direction);
            let nearer = meets_ahead(quadratic) && quadratic.half_b > nearest.half_b;
            nearest = Quadratic(select(nearest.half_b, quadratic.half_b, nearer), select(nearest.c, quadratic.c, nearer),
                                select(nearest.discriminant, quadratic.discriminant, nearer));
            hit.sphere_index = select(hit.sphere_index, i32(index), nearer);
            hit.sphere = select_carried(hit.sphere, sphere_where(hit.sphere, sphere, nearer));
        }
        hit.distance = select(NO_HIT, nearer_root(nearest), hit.sphere_index >= 0);
    } else {
        for (var index = 0u; index < BOUNCING_SPHERE_COUNT; index++) {
            let sphere = scene_sphere(scene, index);
            hit = nearer_hit(hit, i32(index), sphere, sphere_intersect(sphere, origin, direction));
        }
    }
    let heading = vec3<bool>(direction.y > 0.0, direction.x > 0.0, direction.z > 0.0);
    for (var pair = 0u; pair < 3u; pair++) {
        let wall = room_wall(pair, heading[pair]);
        hit = nearer_hit(hit, i32(wall.index), wall.sphere, sphere_intersect(wall.sphere, origin, direction));
    }
    return hit;
}

/// `chosen` where `condition` holds, else `otherwise`.
fn sphere_where(otherwise: Sphere, chosen: Sphere, condition: bool) -> Sphere {
    if condition {
        return chosen;
    }
    return otherwise;
}

/// `hit`, or `sphere` (scene index `index`) at `distance` when that is a
/// hit and nearer.
fn nearer_hit(hit: Hit, index: i32, sphere: Sphere, distance: f32) -> Hit {
    if distance != NO_HIT && (distance < hit.distance || hit.distance == NO_HIT) {
        return Hit(index, distance, select_carried(hit.sphere, sphere));
    }
    return hit;
}

/// `candidate` where the hit carries its sphere (CPU_ADAPTER), else the
/// first sphere unchanged, so that nothing is carried.
fn select_carried(carried: Sphere, candidate: Sphere) -> Sphere {
    if CPU_ADAPTER {
        return candidate;
    }
    return carried;
}

/// The sphere `hit` hit: carried on a CPU adapter, else looked up.
fn hit_sphere(scene: Scene, hit: Hit) -> Sphere {
    if CPU_ADAPTER {
        return hit.sphere;
    }
    return scene_sphere(scene, u32(hit.sphere_index));
}

/// Unit normal at `point` on `sphere` (Formel 12). The robust form adds the
/// small offset from the anchor to the large r·n instead of subtracting the
/// large centre from the point.
fn surface_normal(sphere: Sphere, point: vec3<f32>) -> vec3<f32> {
    if INTERSECTION == INTERSECTION_ROBUST {
        return normalize((point - sphere.anchor) + sphere.radius * sphere.facing);
    }
    return normalize(point - sphere.centre);
}
