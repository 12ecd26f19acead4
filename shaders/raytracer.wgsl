//! The bouncing-spheres raytracer as one full-screen fragment pass.
//!
//! A port of the Shadertoy shader documented in the seed document
//! ("Springende Sphären"); the chapter and formula numbers below are the
//! document's. Everything the host changes per frame arrives in `frame`
//! (resolution, time, mouse), and so do the continuous options (field of
//! view, camera, bounce, walls, threshold), so that dragging one rebuilds
//! nothing; the discrete options (depth, sampling, modes) are pipeline
//! constants (`override`), so the compiled shader holds only the branches
//! and loops that the configuration needs. The expressions follow the original shader's order of
//! operations where that order changes f32 rounding, so that frames match the
//! original pixel for pixel away from object edges.

// ---------------------------------------------------------------------------
// Options: the original's top block, set by the host as pipeline constants.
// ---------------------------------------------------------------------------

/// 9 samples per pixel on a 3×3 grid instead of 1 (chapter 9).
override ANTIALIASING_ENABLED: bool = true;
/// 0: the seed's sampling, as ANTIALIASING_ENABLED says. n ≥ 1: n × n samples
/// spread evenly over the whole pixel instead (the port's own, for trading
/// speed against accuracy beyond the seed's two settings).
override SAMPLE_GRID: u32 = 0u;
/// While ANTIALIASING_ENABLED: 0 "grid", the seed's nine samples everywhere;
/// 1 "adaptive", the centre sample first (`fs_probe`) and the other eight only
/// where they can change the pixel (`fs_resolve_easy`, `fs_resolve_full`).
override ANTIALIASING_MODE: u32 = 0u;
const ANTIALIASING_ADAPTIVE: u32 = 1u;
/// Adaptive: tint the pixels that traced all nine samples magenta.
override ANTIALIASING_DEBUG: bool = false;
/// Rays per sample: the primary ray plus up to DEPTH − 1 reflections (chapter 8).
override DEPTH: u32 = 3u;
/// The config's INTERSECTION as its index in the list of choices:
/// 0 "robust", the cancellation-free intersection (`sphere_intersect_robust`);
/// 1 "textbook", the original's quadratic (`sphere_intersect_textbook`).
override INTERSECTION: u32 = 0u;
const INTERSECTION_ROBUST: u32 = 0u;
/// Set by the host for a CPU adapter (lavapipe, SwiftShader), whose SIMD
/// runs every case of a switch whose index varies across its lanes and
/// evaluates `pow` with polynomials: there the hit sphere is carried
/// through `closest_hit` and the specular power taken by squaring (13 % and
/// 2 to 5 % faster on lavapipe). A GPU looks the sphere up and calls `pow`, which
/// its hardware does faster (an H100's grid: 5.99 ms at 3840×2160 against
/// 8.04 with both; docs/speed.md).
override CPU_ADAPTER: bool = false;
/// Whether shadow rays also test the six room spheres. They cannot occlude
/// the light (see `occluder_count`) once the walls are flat enough, so the
/// host sets this only for a WALL_RADIUS below 1000 (`pipeline_constants` in
/// src/render/shader.rs); the tests turn it on to prove the frame unchanged.
override SHADOW_RAYS_TEST_WALLS: bool = false;

// ---------------------------------------------------------------------------
// Per-frame input, laid out in 16-byte groups (see src/render/frame.rs).
// ---------------------------------------------------------------------------

/// The original's continuous options, which the host writes into the uniform
/// block with every frame, so that changing one rebuilds nothing (the keys
/// that `reaches: Uniform` in src/config/options.rs, in the table's order).
struct LiveOptions {
    /// START_FOV: field of view in degrees, centre of its oscillation
    /// (chapter 3.3).
    start_fov: f32,
    /// VARIANCE_FOV: amplitude of the field-of-view oscillation, degrees.
    variance_fov: f32,
    /// CAMERA_HEIGHT: camera y.
    camera_height: f32,
    /// RADIUS_OF_CAMERA_ORBIT: radius of the camera's orbit around the y
    /// axis (chapter 3.5).
    radius_of_camera_orbit: f32,
    /// JUMP_HEIGHT: bounce amplitude of the four spheres (chapter 10).
    jump_height: f32,
    /// WALL_RADIUS: radius of the six spheres that form the room. Their
    /// surfaces stay where the seed puts them (y = 0 and 5, x = ±5, z = −5
    /// and 15) at any radius: each centre lies WALL_RADIUS behind its surface.
    wall_radius: f32,
    /// ANTIALIASING_THRESHOLD, adaptive: how many 8-bit levels the centre
    /// samples of a pixel's 3×3 neighbourhood may differ by, per channel, for
    /// it to take the centre sample with a curvature correction instead of
    /// all nine (or a third of it for what that correction leaves out; see
    /// `resolve_easy`).
    antialiasing_threshold: f32,
    /// Rounds the block up to a multiple of 16 bytes.
    padding: f32,
}

struct FrameUniforms {
    /// iResolution.xy: the target's size in pixels.
    resolution: vec2<f32>,
    /// iTime in seconds.
    time: f32,
    /// Keeps `mouse` on a 16-byte boundary, as WGSL lays it out anyway.
    padding: f32,
    /// iMouse: xy the drag position, zw where it began (Shadertoy's semantics).
    mouse: vec4<f32>,
    /// Offset in pixels added to every sample of the frame: (0, 0) except
    /// when frames are accumulated, which jitter it over the pixel.
    jitter: vec2<f32>,
    /// Keeps `options` on a 16-byte boundary.
    padding_end: vec2<f32>,
    /// The continuous options.
    options: LiveOptions,
}

@group(0) @binding(0) var<uniform> frame: FrameUniforms;

// ---------------------------------------------------------------------------
// The scene (chapter 2): only spheres and one point light.
// ---------------------------------------------------------------------------

struct Sphere {
    centre: vec3<f32>,
    radius: f32,
    /// The point of the surface that faces the room, and the surface's unit
    /// normal there (pointing away from the centre): centre = anchor −
    /// radius · facing. The robust intersection works relative to the anchor,
    /// so that a huge sphere's large coordinates never cancel.
    anchor: vec3<f32>,
    facing: vec3<f32>,
    colour: vec3<f32>,
    ambient_strength: f32,
    specular_strength: f32,
    shininess: f32,
    reflectiveness: f32,
}

const SPHERE_COUNT: u32 = 10u;
/// The bouncing spheres come first in the scene array.
const BOUNCING_SPHERE_COUNT: u32 = 4u;
const BACKGROUND_COLOUR: vec3<f32> = vec3<f32>(0.2, 0.2, 0.2);
const LIGHT_POSITION: vec3<f32> = vec3<f32>(3.0, 3.0, 3.0);
const LIGHT_COLOUR: vec3<f32> = vec3<f32>(1.0, 1.0, 1.0);
/// The brightest colour one hit can add, per channel: colour 1.0 (the red
/// and blue walls) times ambient 0.1 + diffuse 1 + specular 0.8.
const BRIGHTEST_HIT: f32 = 1.9;
/// Half an 8-bit level: light below this cannot change the stored value by
/// more than one level.
const HALF_LEVEL: f32 = 0.5 / 255.0;
/// What `sphere_intersect` returns for a miss (the document's −1).
const NO_HIT: f32 = -1.0;

// ---------------------------------------------------------------------------
// Sine and cosine with the same value on every device.
// ---------------------------------------------------------------------------
//
// WGSL leaves the precision of sin, cos and tan to the implementation, and
// they differ: SwiftShader's (Chromium's software WebGPU) moved the camera
// and the spheres enough that 0.5 % of a frame's pixels changed by more than
// two levels, where lavapipe's matched the f64 reference to 0.007 %. These
// use only +, − and ×, so every device computes the frame's camera and sphere
// positions to within an ulp or two. They run once per vertex of the
// full-screen triangle (see `FrameConstants`), not per pixel.

/// π/2 in three parts for the range reduction (Cody and Waite): the first
/// has 8 significant bits and the second 11, so that k times each is exact in
/// f32 for |k| < 2¹³, that is for |x| up to about 12 800; the third is the rest.
const HALF_PI_HIGH: f32 = 1.5703125;
const HALF_PI_MIDDLE: f32 = 4.837512969970703e-4;
const HALF_PI_LOW: f32 = 7.549790126404332e-8;
const TWO_OVER_PI: f32 = 0.63661975;

/// x = quarter_turns · π/2 + rest, with |rest| ≤ π/4.
struct QuarterTurns {
    rest: f32,
    /// quarter_turns modulo 4 (two's complement makes −1 & 3 = 3).
    quadrant: i32,
}

fn reduce_to_quarter_turns(x: f32) -> QuarterTurns {
    let turns = round(x * TWO_OVER_PI);
    let rest = ((x - turns * HALF_PI_HIGH) - turns * HALF_PI_MIDDLE) - turns * HALF_PI_LOW;
    return QuarterTurns(rest, i32(turns) & 3);
}

/// Taylor series to x⁹ and x¹⁰: on |x| ≤ π/4 the first term left out is
/// below 2·10⁻⁹, far under half an ulp of the result.
fn sin_near_zero(x: f32) -> f32 {
    let x2 = x * x;
    return x + x * x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362880.0))));
}

fn cos_near_zero(x: f32) -> f32 {
    let x2 = x * x;
    return 1.0 + x2 * (-0.5 + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40320.0 + x2 * (-1.0 / 3628800.0)))));
}

fn portable_sin(x: f32) -> f32 {
    let reduced = reduce_to_quarter_turns(x);
    let odd_quadrant = (reduced.quadrant & 1) == 1;
    let value = select(sin_near_zero(reduced.rest), cos_near_zero(reduced.rest), odd_quadrant);
    return select(value, -value, reduced.quadrant >= 2);
}

fn portable_cos(x: f32) -> f32 {
    let reduced = reduce_to_quarter_turns(x);
    let odd_quadrant = (reduced.quadrant & 1) == 1;
    let value = select(cos_near_zero(reduced.rest), sin_near_zero(reduced.rest), odd_quadrant);
    return select(value, -value, reduced.quadrant == 1 || reduced.quadrant == 2);
}

fn portable_tan(x: f32) -> f32 {
    return portable_sin(x) / portable_cos(x);
}

/// Height of a bouncing sphere's centre: Formel 24 plus the radius, so that
/// the sphere rests on the floor instead of sinking to its middle.
fn bounce_height(time: f32, frequency: f32, radius: f32) -> f32 {
    return abs(frame.options.jump_height * portable_sin(time * frequency)) + radius;
}

/// A bouncing sphere resting on its centre; its anchor is its top.
fn bouncing_sphere(centre: vec3<f32>, radius: f32, colour: vec3<f32>, ambient_strength: f32,
                   shininess: f32, reflectiveness: f32) -> Sphere {
    let up = vec3<f32>(0.0, 1.0, 0.0);
    return Sphere(centre, radius, centre + radius * up, up, colour, ambient_strength, 0.7, shininess, reflectiveness);
}

/// A room sphere of radius WALL_RADIUS whose surface passes through `anchor`
/// with normal `facing` (pointing into the room).
fn wall_sphere(anchor: vec3<f32>, facing: vec3<f32>, colour: vec3<f32>, reflectiveness: f32) -> Sphere {
    // With the seed's radius and anchors every coordinate is a whole number,
    // so the centre is exact (for example −5 − 9000 = −9005).
    let radius = frame.options.wall_radius;
    let centre = anchor - radius * facing;
    return Sphere(centre, radius, anchor, facing, colour, 0.1, 0.8, 128.0, reflectiveness);
}

/// The heights of the four bouncing spheres' centres at time `time`, in
/// scene order.
fn bounce_heights(time: f32) -> vec4<f32> {
    return vec4<f32>(bounce_height(time, 3.0, 1.0), bounce_height(time, 1.0, 0.3),
                     bounce_height(time, 2.0, 0.4), bounce_height(time, 1.5, 0.7));
}

/// The scene: of its ten spheres only the four bouncing ones' heights change
/// from frame to frame, so the scene is those heights, and `scene_sphere`
/// builds sphere `index` from constants. GPUs keep a function-local array
/// that is indexed by a variable (as the hit sphere is) in slow local
/// memory; a switch over constants stays in registers, and where the index
/// is a loop counter the unrolled loop folds it away.
struct Scene {
    heights: vec4<f32>,
}

fn build_scene(heights: vec4<f32>) -> Scene {
    return Scene(heights);
}

/// Room sphere 4 + 2·`pair` + `positive`: of the pair on one axis (0: floor
/// and ceiling, y; 1: left and right wall, x; 2: front and back wall, z),
/// the one facing a ray that heads towards positive coordinates, or the
/// other. The choice is a select, so making it per ray costs no branch.
fn room_wall(pair: u32, positive: bool) -> IndexedSphere {
    let white = vec3<f32>(0.9, 0.9, 0.9);
    let index = 4u + 2u * pair + u32(positive);
    switch pair {
        // Floor (surface at y = 0) or ceiling (y = 5).
        case 0u: {
            return IndexedSphere(index, wall_sphere(select(vec3<f32>(0.0, 0.0, 0.0), vec3<f32>(0.0, 5.0, 0.0), positive),
                select(vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, -1.0, 0.0), positive), white, 0.1));
        }
        // Left wall, red (x = −5), or right wall, blue (x = 5).
        case 1u: {
            return IndexedSphere(index, wall_sphere(select(vec3<f32>(-5.0, 0.0, 0.0), vec3<f32>(5.0, 0.0, 0.0), positive),
                select(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(-1.0, 0.0, 0.0), positive),
                select(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 0.0, 1.0), positive), 0.3));
        }
        // Front wall (z = −5) or back wall (z = 15).
        default: {
            return IndexedSphere(index, wall_sphere(select(vec3<f32>(0.0, 0.0, -5.0), vec3<f32>(0.0, 0.0, 15.0), positive),
                select(vec3<f32>(0.0, 0.0, 1.0), vec3<f32>(0.0, 0.0, -1.0), positive), white,
                select(0.3, 0.5, positive)));
        }
    }
}

struct IndexedSphere {
    index: u32,
    sphere: Sphere,
}

/// Sphere `index` of the scene: the four bouncing ones first, then the six
/// huge spheres whose surfaces form the room's floor, ceiling and walls.
fn scene_sphere(scene: Scene, index: u32) -> Sphere {
    switch index {
        // Big, blue, slightly matt.
        case 0u: { return bouncing_sphere(vec3<f32>(-1.0, scene.heights.x, 0.0), 1.0, vec3<f32>(0.1, 0.3, 0.7), 0.1, 128.0, 0.3); }
        // Small, purple.
        case 1u: { return bouncing_sphere(vec3<f32>(1.0, scene.heights.y, 0.0), 0.3, vec3<f32>(0.5, 0.1, 0.4), 0.1, 32.0, 0.3); }
        // Medium-small, green.
        case 2u: { return bouncing_sphere(vec3<f32>(-4.0, scene.heights.z, 2.0), 0.4, vec3<f32>(0.2, 0.8, 0.2), 0.2, 32.0, 0.3); }
        // Medium-big, an almost perfect mirror.
        case 3u: { return bouncing_sphere(vec3<f32>(0.5, scene.heights.w, 4.3), 0.7, vec3<f32>(0.1, 0.1, 0.1), 0.5, 32.0, 1.0); }
        // The room: floor, ceiling, left, right, front and back wall.
        default: { return room_wall((index - 4u) / 2u, (index & 1u) == 1u).sphere; }
    }
}

// ---------------------------------------------------------------------------
// The camera (chapter 3).
// ---------------------------------------------------------------------------

struct Camera {
    position: vec3<f32>,
    /// Rotates a point of the projection plane into the world, applied as
    /// `point * rotation` (a row vector from the left, as the original does).
    rotation: mat3x3<f32>,
    /// Distance from the camera to the projection plane (Formel 3).
    distance_to_plane: f32,
}

/// The rotation of Formeln 5–7. Each matrix is listed column by column exactly
/// as the original writes it, which makes it the transpose of the document's;
/// multiplying the row vector from the left undoes the transposition, so the
/// result is the document's Rz(roll) · Ry(yaw) · Rx(pitch) · p.
fn rotation_matrix(pitch: f32, yaw: f32, roll: f32) -> mat3x3<f32> {
    let around_x = mat3x3<f32>(
        vec3<f32>(1.0, 0.0, 0.0),
        vec3<f32>(0.0, portable_cos(pitch), -portable_sin(pitch)),
        vec3<f32>(0.0, portable_sin(pitch), portable_cos(pitch)),
    );
    let around_y = mat3x3<f32>(
        vec3<f32>(portable_cos(yaw), 0.0, portable_sin(yaw)),
        vec3<f32>(0.0, 1.0, 0.0),
        vec3<f32>(-portable_sin(yaw), 0.0, portable_cos(yaw)),
    );
    let around_z = mat3x3<f32>(
        vec3<f32>(portable_cos(roll), -portable_sin(roll), 0.0),
        vec3<f32>(portable_sin(roll), portable_cos(roll), 0.0),
        vec3<f32>(0.0, 0.0, 1.0),
    );
    return around_x * around_y * around_z;
}

/// The orbiting, swaying camera of chapter 3.5 with its breathing field of
/// view. Only the mouse's x steers: it shifts the orbit angle.
fn build_camera(time: f32, mouse_x: f32, resolution: vec2<f32>) -> Camera {
    let mouse_input = mouse_x / 100.0;
    let angle = time - mouse_input;
    let fov = frame.options.start_fov + portable_sin(angle) * frame.options.variance_fov;
    // The original's "window ratio" is height / width (the document's
    // Formel 4); the plane's width is its inverse, its height 1. Formel 3:
    // half the width over the tangent of half the field of view.
    let window_ratio = resolution.y / resolution.x;
    let plane_width = 1.0 / window_ratio;
    let distance = abs((plane_width / 2.0) / portable_tan(radians(fov / 2.0)));
    let position = vec3<f32>(
        portable_sin(angle) * frame.options.radius_of_camera_orbit,
        frame.options.camera_height + 0.01 * portable_cos(time),
        portable_cos(angle) * frame.options.radius_of_camera_orbit,
    );
    let rotation = rotation_matrix(0.1 * portable_sin(angle), angle, 0.2 * portable_sin(angle));
    return Camera(position, rotation, distance);
}

/// Unit direction of the primary ray through `frag_coord` (GL convention:
/// origin bottom-left, pixel centres at +0.5): Formeln 1 and 2.
fn primary_ray_direction(frag_coord: vec2<f32>, resolution: vec2<f32>, camera: Camera) -> vec3<f32> {
    let point_on_plane = vec3<f32>(
        ((frag_coord.x / resolution.x) - 0.5) * resolution.x / resolution.y,
        (frag_coord.y / resolution.y) - 0.5,
        -camera.distance_to_plane,
    );
    return normalize(point_on_plane * camera.rotation);
}

// ---------------------------------------------------------------------------
// Intersection (chapters 4 and 5).
// ---------------------------------------------------------------------------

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
        // taken once, for that sphere, instead of once for each: the grid
        // frame 8 % faster on lavapipe, frames bit for bit. (The room's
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

// ---------------------------------------------------------------------------
// Light, shadow and reflection (chapters 6, 7 and 8).
// ---------------------------------------------------------------------------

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
/// its square root and division, four times a bounce: the grid frame took
/// 11 to 13 % less time on lavapipe.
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
/// wall. Below radius 1000 the host has the walls tested after all
/// (SHADOW_RAYS_TEST_WALLS).
fn occluder_count() -> u32 {
    return select(BOUNCING_SPHERE_COUNT, SPHERE_COUNT, SHADOW_RAYS_TEST_WALLS);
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
    // products instead of building R and normalising it: the grid frame
    // 5 to 8 % faster on lavapipe, a level's change in a few pixels.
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
    // `pixel_colour`: the grid frame another 4 % faster on lavapipe, bit
    // for bit).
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

// ---------------------------------------------------------------------------
// Adaptive antialiasing: where can a pixel's nine samples differ?
// ---------------------------------------------------------------------------
//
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

/// The cone's radius at the screen, in pixels: the samples lie 0.3 px from
/// the centre in x and y, √(0.3² + 0.3²) = 0.4243 px on the diagonal. Up to
/// the first curved bounce this holds them exactly: the primary rays and
/// their mirror images in the flat-enough walls stay within it.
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

// ---------------------------------------------------------------------------
// Entry points.
// ---------------------------------------------------------------------------

/// What every pixel of a frame shares and only time, mouse and resolution
/// change: the camera and the bouncing spheres' heights. Computing it takes
/// about 15 sines and cosines; per pixel that was 18 % of a frame without
/// antialiasing on lavapipe, so the vertex stage computes it (three times a
/// frame) and hands it to every fragment unchanged.
struct FrameConstants {
    camera: Camera,
    bounce_heights: vec4<f32>,
}

fn frame_constants() -> FrameConstants {
    return FrameConstants(build_camera(frame.time, frame.mouse.x, frame.resolution), bounce_heights(frame.time));
}

/// A corner of the full-screen triangle with the frame's constants. Flat
/// interpolation passes the provoking vertex's values through as they are;
/// all three vertices compute the same ones.
struct FullScreenVertex {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat) camera_position: vec3<f32>,
    @location(1) @interpolate(flat) rotation_x: vec3<f32>,
    @location(2) @interpolate(flat) rotation_y: vec3<f32>,
    @location(3) @interpolate(flat) rotation_z: vec3<f32>,
    @location(4) @interpolate(flat) distance_to_plane: f32,
    @location(5) @interpolate(flat) bounce_heights: vec4<f32>,
}

/// One triangle that covers the whole target, generated from the vertex
/// index: no vertex buffer.
@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32) -> FullScreenVertex {
    let corner = vec2<f32>(f32((vertex_index << 1u) & 2u), f32(vertex_index & 2u));
    let constants = frame_constants();
    let camera = constants.camera;
    return FullScreenVertex(
        vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0),
        camera.position,
        camera.rotation[0],
        camera.rotation[1],
        camera.rotation[2],
        camera.distance_to_plane,
        constants.bounce_heights,
    );
}

/// Offset in pixels of the seed's antialiasing sample `index` (0 to 8) from
/// the pixel's centre: a 3 × 3 grid 0.3 px apart, x in the outer order
/// (−1, 0, 1) and y in the inner, as the original loops; 4 is the centre.
fn grid_sample_offset(index: u32) -> vec2<f32> {
    return vec2<f32>(f32(i32(index / 3u) - 1) * 0.3, f32(i32(index % 3u) - 1) * 0.3);
}

/// Colour of the pixel whose centre is at `frag_coord` (Shadertoy's
/// convention: origin bottom-left), shared by both entry points.
fn pixel_colour(pixel_centre: vec2<f32>, constants: FrameConstants) -> vec3<f32> {
    let resolution = frame.resolution;
    let frag_coord = pixel_centre + frame.jitter;
    let scene = build_scene(constants.bounce_heights);
    let camera = constants.camera;
    var colour = vec3<f32>(0.0);
    if SAMPLE_GRID > 0u {
        // n × n samples at the centres of an n × n split of the pixel.
        // One loop over the n² samples, testing for its end last (below).
        // (n is at least 1 here; the max keeps the division valid where the
        // pipeline constant makes it 0 and this code dead.)
        let n = max(SAMPLE_GRID, 1u);
        let cells = f32(n);
        var sample = 0u;
        loop {
            let cell = vec2<u32>(sample / n, sample % n);
            let offset = (vec2<f32>(cell) + 0.5) / cells - 0.5;
            let direction = primary_ray_direction(frag_coord + offset, resolution, camera);
            colour += trace(scene, camera.position, direction);
            sample++;
            if sample >= n * n {
                break;
            }
        }
        colour /= cells * cells;
    } else if ANTIALIASING_ENABLED {
        // Chapter 9: nine samples 0.3 px apart, averaged with equal weight.
        // The loop tests for its end last: lavapipe runs a loop's body until
        // its end before it looks whether any lane is left, so a loop that
        // tests first runs its body once more with none, here a trace's
        // first bounce (the grid frame 4 % faster, bit for bit).
        var index = 0u;
        loop {
            let direction = primary_ray_direction(frag_coord + grid_sample_offset(index), resolution, camera);
            colour += trace(scene, camera.position, direction);
            index++;
            if index >= 9u {
                break;
            }
        }
        colour /= 9.0;
    } else {
        let direction = primary_ray_direction(frag_coord, resolution, camera);
        colour = trace(scene, camera.position, direction);
    }
    return colour;
}

/// The product's pass: one fragment per pixel of the full-screen triangle.
@fragment
fn fs_main(vertex: FullScreenVertex) -> @location(0) vec4<f32> {
    // WGSL's position has its origin top-left; Shadertoy's fragCoord bottom-left.
    let frag_coord = vec2<f32>(vertex.position.x, frame.resolution.y - vertex.position.y);
    // Linear values straight into the 8-bit target, as the original does.
    return vec4<f32>(pixel_colour(frag_coord, vertex_constants(vertex)), 1.0);
}

/// The target of the compute entry point (unused by the fragment pass).
@group(0) @binding(1) var compute_target: texture_storage_2d<rgba8unorm, write>;

/// The same tracing from a compute entry point, one invocation per pixel in
/// 8×8 tiles: offered by `spheres bench --entry compute` because fragment
/// shaders were seen running far slower than compute on some GPUs.
@compute @workgroup_size(8, 8)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(frame.resolution);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let frag_coord = vec2<f32>(f32(id.x) + 0.5, frame.resolution.y - (f32(id.y) + 0.5));
    // Without a vertex stage, each invocation computes the frame's constants.
    textureStore(compute_target, id.xy, vec4<f32>(pixel_colour(frag_coord, frame_constants()), 1.0));
}

// ---------------------------------------------------------------------------
// Adaptive antialiasing's two passes (ANTIALIASING_MODE = "adaptive").
// ---------------------------------------------------------------------------

/// A probe as pass 1 leaves it: the colour's bits in xyz, and in w those
/// of its path word carried as a float (`carried_path_word`). The cheap
/// half takes the probes around a pixel as four floats each in [1, 2]
/// (`carried`), which the fine derivatives pass on to the bit
/// (`quad_partner_carried_x`), and the pixel's own colour as it is.
///
/// The path word, 22 bits of the path's hash and the flag bit that the
/// cone may meet an edge, is carried as 1 + word · 2⁻²³, exactly: two paths
/// whose hashes agree in 22 bits pass for one with a chance of one in four
/// million.
fn carried_path_word(path: u32, near_edge: bool) -> f32 {
    let word = (path & (NEAR_EDGE_BIT - 1u)) | select(0u, NEAR_EDGE_BIT, near_edge);
    return 1.0 + f32(word) * PATH_WORD_STEP;
}

const NEAR_EDGE_BIT: u32 = 0x400000u;
const PATH_WORD_STEP: f32 = 1.0 / 8388608.0;
/// The carried word from which on the flag is set.
const CARRIED_NEAR_EDGE: f32 = 1.0 + f32(NEAR_EDGE_BIT) * PATH_WORD_STEP;

/// The colour is carried as 1 + c / CARRIED_COLOUR_SPAN, to within 2⁻²⁰ (a
/// millionth of a level), for the neighbours' range and curvature; colours
/// stay below 6 (BRIGHTEST_HIT a bounce, weighted by reflectiveness of
/// at most 0.5 but the mirror's, whose own colour is dark), and one beyond
/// the span would be carried as the span.
const CARRIED_COLOUR_SPAN: f32 = 8.0;

/// The probe `probe` as the cheap half carries it.
fn carried(probe: vec4<u32>) -> vec4<f32> {
    let colour = clamp(bitcast<vec3<f32>>(probe.xyz), vec3<f32>(0.0), vec3<f32>(CARRIED_COLOUR_SPAN));
    return vec4<f32>(1.0 + colour / CARRIED_COLOUR_SPAN, bitcast<f32>(probe.w));
}

/// The colour that `carried` carries (both steps back are exact).
fn carried_colour(carried: vec4<f32>) -> vec3<f32> {
    return (carried.xyz - 1.0) * CARRIED_COLOUR_SPAN;
}

/// Whether the probe's cone may meet an edge.
fn carried_near_edge(carried: vec4<f32>) -> bool {
    return carried.w >= CARRIED_NEAR_EDGE;
}

/// The carried path word without the flag: equal for equal hashes (the
/// subtraction is exact in [1, 2]).
fn carried_path(carried: vec4<f32>) -> f32 {
    return select(carried.w, carried.w - (CARRIED_NEAR_EDGE - 1.0), carried_near_edge(carried));
}

/// The 3 × 3 probes around a pixel (WGSL's rows, origin top-left), row by
/// row, carried, and the pixel's own colour.
struct Neighbourhood {
    carried: array<vec4<f32>, 9>,
    colour: vec3<f32>,
}

/// The frame's constants as the vertex stage hands them over.
fn vertex_constants(vertex: FullScreenVertex) -> FrameConstants {
    let camera = Camera(vertex.camera_position, mat3x3<f32>(vertex.rotation_x, vertex.rotation_y, vertex.rotation_z),
                        vertex.distance_to_plane);
    return FrameConstants(camera, vertex.bounce_heights);
}

/// Shadertoy's fragCoord of the fragment at WGSL's `position` (origin
/// top-left; Shadertoy's is bottom-left), with the frame's jitter.
fn shadertoy_coord(position: vec4<f32>) -> vec2<f32> {
    return vec2<f32>(position.x, frame.resolution.y - position.y) + frame.jitter;
}

/// Pass 1 of either form: the centre sample of the pixel at `frag_coord`
/// (Shadertoy's convention, jitter included), as the axis of its samples'
/// cone (see `carried_path_word`).
fn probe_pixel(frag_coord: vec2<f32>, constants: FrameConstants) -> vec4<u32> {
    let scene = build_scene(constants.bounce_heights);
    let camera = constants.camera;
    let direction = primary_ray_direction(frag_coord, frame.resolution, camera);
    // One pixel spans 1 / (distance · height) radians at the screen's centre
    // (the plane is 1 high) and less away from it.
    let pixel_angle = 1.0 / (camera.distance_to_plane * frame.resolution.y);
    let traced = trace_ray(scene, camera.position, direction, true, Cone(0.0, CONE_PIXELS * pixel_angle));
    return bitcast<vec4<u32>>(vec4<f32>(traced.colour, carried_path_word(traced.path, traced.near_edge)));
}

/// Pass 1 as a fragment pass.
@fragment
fn fs_probe(vertex: FullScreenVertex) -> @location(0) vec4<u32> {
    return probe_pixel(shadertoy_coord(vertex.position), vertex_constants(vertex));
}

/// Pass 1's results, read by pass 2 at the same pixels: as a read-only
/// storage texture, whose loads lavapipe makes with 4 % fewer instructions
/// of the adaptive frame than a sampled texture's (the time a load takes
/// is much the same).
@group(0) @binding(2) var probes: texture_storage_2d<rgba32uint, read>;

/// The probe at `pixel`, or at the frame's nearest pixel.
fn load_probe(pixel: vec2<i32>) -> vec4<u32> {
    let last = vec2<i32>(textureDimensions(probes)) - 1;
    return textureLoad(probes, clamp(pixel, vec2<i32>(0), last));
}

/// The neighbourhood of `pixel` by nine loads (the compute form).
fn probes_around(pixel: vec2<i32>) -> Neighbourhood {
    var probed: array<vec4<f32>, 9>;
    var colour = vec3<f32>(0.0);
    for (var row = 0; row < 3; row++) {
        for (var column = 0; column < 3; column++) {
            let probe = load_probe(pixel + vec2<i32>(column - 1, row - 1));
            probed[3 * row + column] = carried(probe);
            if row == 1 && column == 1 {
                colour = bitcast<vec3<f32>>(probe.xyz);
            }
        }
    }
    return Neighbourhood(probed, colour);
}

/// `probes_around` in a fragment shader, by four loads instead of nine. The
/// four pixels of a 2 × 2 quad need the 4 × 4 probes around it; each loads
/// the 2 × 2 of them on its own side of the quad (all in its own 3 × 3) and
/// takes the five more it needs from the other three, through the fine
/// derivatives, which subtract one pixel's value from its neighbour's in
/// the quad, exactly for the carried probes (`quad_partner_carried_x`). On
/// lavapipe a load costs a little more than passing one probe on: the
/// cheap half took 1 % less of the adaptive frame.
fn probes_around_in_quad(pixel: vec2<i32>) -> Neighbourhood {
    let place = quad_place(pixel);
    let right = place.right;
    let lower = place.lower;
    // The loaded 2 × 2 starts one pixel up and left of the quad, or one
    // pixel into it, and its row and column towards the quad's middle
    // (`inner`) are what the partners across the middle need.
    let corner = pixel - vec2<i32>(select(1, 0, right), select(1, 0, lower));
    let top_left_probe = load_probe(corner);
    let top_right_probe = load_probe(corner + vec2<i32>(1, 0));
    let bottom_left_probe = load_probe(corner + vec2<i32>(0, 1));
    let bottom_right_probe = load_probe(corner + vec2<i32>(1, 1));
    // The pixel's own is the loaded 2 × 2's corner nearest the quad's middle.
    let own = select(select(bottom_right_probe, bottom_left_probe, right), select(top_right_probe, top_left_probe, right),
                     lower);
    let top_left = carried(top_left_probe);
    let top_right = carried(top_right_probe);
    let bottom_left = carried(bottom_left_probe);
    let bottom_right = carried(bottom_right_probe);
    let inner_of_top = select(top_right, top_left, right);
    let inner_of_bottom = select(bottom_right, bottom_left, right);
    let inner_of_left = select(bottom_left, top_left, lower);
    let inner_of_right = select(bottom_right, top_right, lower);
    // From the partner across the quad's middle column: its inner column;
    // across the middle row: its inner row; and from the diagonal one its
    // inner corner, which the row partner got from it in the first step.
    let across_top = quad_partner_carried_x(inner_of_top, right);
    let across_bottom = quad_partner_carried_x(inner_of_bottom, right);
    let across_left = quad_partner_carried_y(inner_of_left, lower);
    let across_right = quad_partner_carried_y(inner_of_right, lower);
    let across_corner = quad_partner_carried_y(select(across_bottom, across_top, lower), lower);
    // The 3 × 3: the loaded 2 × 2 and the partners' row and column, placed
    // on the side of the pixel that they lie on.
    let own_top = in_row_order(top_left, top_right, across_top, right);
    let own_bottom = in_row_order(bottom_left, bottom_right, across_bottom, right);
    let partners = in_row_order(across_left, across_right, across_corner, right);
    var probed: array<vec4<f32>, 9>;
    for (var column = 0u; column < 3u; column++) {
        probed[column] = select(own_top[column], partners[column], lower);
        probed[3u + column] = select(own_bottom[column], own_top[column], lower);
        probed[6u + column] = select(partners[column], own_bottom[column], lower);
    }
    return Neighbourhood(probed, bitcast<vec3<f32>>(own.xyz));
}

/// The three probes of a row of `probes_around_in_quad` from left to
/// right: the pixel's own two (`left`, `right`) and the partner's (`across`),
/// which lies to the right of them, or, where the pixel is the quad's
/// right one, to the left.
fn in_row_order(left: vec4<f32>, right: vec4<f32>, across: vec4<f32>, pixel_is_right: bool) -> array<vec4<f32>, 3> {
    return array<vec4<f32>, 3>(select(left, across, pixel_is_right), select(right, left, pixel_is_right),
                               select(across, right, pixel_is_right));
}

// Exchanges within a 2 × 2 quad of fragments. The fine derivative of a
// value is the difference b − a between the two pixels of the row (or of
// the column), the same in both, so each gets the other's value back as
// a + (b − a) or b − (b − a). That is exact for two floats in [1, 2),
// whose difference is exact: so 32-bit words travel as two such floats
// with 16 of their bits in the mantissa.

/// Where a pixel sits in its 2 × 2 quad: `position` 0 top-left, 1
/// top-right, 2 bottom-left, 3 bottom-right (bit 0 `right`, bit 1
/// `lower`). The quad's pixels share the full path's samples
/// (`fs_resolve_full`): the one at position p traces the samples p and
/// p + 4 of the eight others (`traced_pair`) of every pixel of the quad
/// that needs them.
struct QuadPlace {
    position: u32,
    right: bool,
    lower: bool,
}

/// The place in its quad of `pixel` (WGSL's rows).
fn quad_place(pixel: vec2<i32>) -> QuadPlace {
    let right = (pixel.x & 1) == 1;
    let lower = (pixel.y & 1) == 1;
    return QuadPlace(u32(right) | (u32(lower) << 1u), right, lower);
}

/// A vector of 32-bit words as two vectors of floats in [1, 2).
struct CarriedWords {
    high: vec4<f32>,
    low: vec4<f32>,
}

/// `words` split into their carried halves.
fn carried_words(words: vec4<u32>) -> CarriedWords {
    let one = vec4<u32>(0x3f800000u);
    return CarriedWords(bitcast<vec4<f32>>(one | ((words >> vec4<u32>(16u)) << vec4<u32>(7u))),
                        bitcast<vec4<f32>>(one | ((words & vec4<u32>(0xffffu)) << vec4<u32>(7u))));
}

/// The words whose carried halves are `high` and `low`.
fn words_carried(high: vec4<f32>, low: vec4<f32>) -> vec4<u32> {
    let mask = vec4<u32>(0xffffu);
    return (((bitcast<vec4<u32>>(high) >> vec4<u32>(7u)) & mask) << vec4<u32>(16u))
         | ((bitcast<vec4<u32>>(low) >> vec4<u32>(7u)) & mask);
}

/// The partner's values from this pixel's `own` and their derivatives
/// `difference` (second pixel's value less the first's); `is_second`: this
/// pixel is the right one of its row, or the lower one of its column.
fn partner_values(own: vec4<f32>, difference: vec4<f32>, is_second: bool) -> vec4<f32> {
    return select(own + difference, own - difference, is_second);
}

/// The values `own` of the other pixel in this pixel's row of its quad, to
/// the bit where all lie in [1, 2] (as `carried`'s do).
fn quad_partner_carried_x(own: vec4<f32>, is_right: bool) -> vec4<f32> {
    return partner_values(own, dpdxFine(own), is_right);
}

/// The same in this pixel's column.
fn quad_partner_carried_y(own: vec4<f32>, is_lower: bool) -> vec4<f32> {
    return partner_values(own, dpdyFine(own), is_lower);
}

/// The words `own` of the other pixel in this pixel's row of its quad.
fn quad_partner_x(own: vec4<u32>, is_right: bool) -> vec4<u32> {
    let carried = carried_words(own);
    return words_carried(partner_values(carried.high, dpdxFine(carried.high), is_right),
                         partner_values(carried.low, dpdxFine(carried.low), is_right));
}

/// The words `own` of the other pixel in this pixel's column of its quad.
fn quad_partner_y(own: vec4<u32>, is_lower: bool) -> vec4<u32> {
    let carried = carried_words(own);
    return words_carried(partner_values(carried.high, dpdyFine(carried.high), is_lower),
                         partner_values(carried.low, dpdyFine(carried.low), is_lower));
}

/// The row partner's two colours `first` and `second`, to the bit.
fn quad_partner_colours_x(first: vec3<f32>, second: vec3<f32>, is_right: bool) -> array<vec3<f32>, 2> {
    let words = quad_partner_x(vec4<u32>(bitcast<vec3<u32>>(first), bitcast<u32>(second.x)), is_right);
    let rest = quad_partner_x(vec4<u32>(bitcast<vec2<u32>>(second.yz), 0u, 0u), is_right);
    return array<vec3<f32>, 2>(bitcast<vec3<f32>>(words.xyz), bitcast<vec3<f32>>(vec3<u32>(words.w, rest.xy)));
}

/// The column partner's colour `own`, to the bit.
fn quad_partner_colour_y(own: vec3<f32>, is_lower: bool) -> vec3<f32> {
    return bitcast<vec3<f32>>(quad_partner_y(vec4<u32>(bitcast<vec3<u32>>(own), 0u), is_lower).xyz);
}

/// Pass 2's cheap half at `pixel` (WGSL's rows, origin top-left): whether
/// the centre sample stands for all nine, and then the pixel's colour.
struct EasyPixel {
    agrees: bool,
    colour: vec3<f32>,
}

/// A pixel whose cone met no edge sees one path in all nine samples (the
/// cone's tests are conservative), so its samples' colours change smoothly,
/// and the nine samples' mean is the centre plus 0.03 times the Laplacian
/// (the samples lie 0.3 px apart, so their squared offsets average 0.06 in
/// x and in y; exact for colours that change quadratically, whatever their
/// slope), each direction's second difference taken only where both
/// neighbours share the path. It stands for the grid where the centres of
/// the neighbours of the same path stay within ANTIALIASING_THRESHOLD
/// levels, or within twice that where, with all eight on the path, the
/// colour is nearly quadratic: its second differences and their change
/// from row to row and column to column, scaled by the correction's 0.03,
/// stay under a third of the threshold (smooth shading across a near
/// sphere changes by many levels, but not in that way). Steeper change
/// than that is left to the grid: in frames of a few dozen pixels the
/// estimate of a steep slope came out a level off in one pixel of a hundred.
/// Every other pixel needs the full grid.
fn resolve_easy(neighbourhood: Neighbourhood) -> EasyPixel {
    let threshold = frame.options.antialiasing_threshold;
    let probed = neighbourhood.carried;
    let centre = probed[4];
    let colour = carried_colour(centre);
    let path = carried_path(centre);
    var lowest = clamp(colour, vec3<f32>(0.0), vec3<f32>(1.0));
    var highest = lowest;
    // The 3×3 centres row by row (WGSL's rows, top first), and which of
    // them share the path (bit 3·row + column).
    var around: array<vec3<f32>, 9>;
    var sharing = 0u;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let index = u32(3 * (dy + 1) + dx + 1);
            let neighbour = probed[index];
            let value = carried_colour(neighbour);
            let stored = clamp(value, vec3<f32>(0.0), vec3<f32>(1.0));
            let same_path = carried_path(neighbour) == path;
            lowest = select(lowest, min(lowest, stored), same_path);
            highest = select(highest, max(highest, stored), same_path);
            around[index] = value;
            sharing |= u32(same_path) << index;
        }
    }
    let along_x = around[3] + around[5] - 2.0 * colour;
    let along_y = around[1] + around[7] - 2.0 * colour;
    let range = (highest - lowest) * 255.0;
    let within_range = all(range <= vec3<f32>(threshold));
    let bend = abs(along_x) + abs(along_y)
             + abs(around[0] + around[2] - 2.0 * around[1] - along_x)
             + abs(around[6] + around[8] - 2.0 * around[7] - along_x)
             + abs(around[0] + around[6] - 2.0 * around[3] - along_y)
             + abs(around[2] + around[8] - 2.0 * around[5] - along_y);
    let nearly_quadratic = sharing == 0x1ffu && all(range <= vec3<f32>(2.0 * threshold))
                         && all(0.03 * 255.0 * bend <= vec3<f32>(threshold / 3.0));
    let agrees = !carried_near_edge(centre) && (within_range || nearly_quadratic);
    let row_shares = (sharing & 0x28u) == 0x28u;
    let column_shares = (sharing & 0x82u) == 0x82u;
    let correction = select(vec3<f32>(0.0), along_x, row_shares) + select(vec3<f32>(0.0), along_y, column_shares);
    // The curvature from the carried colours (0 where they agree, as they
    // do in a flat patch), added to the pixel's own colour as it is.
    return EasyPixel(agrees, neighbourhood.colour + 0.03 * correction);
}

/// The two of the eight other samples of the pixel at `frag_coord` that
/// quad position `position` traces: the grid's samples `position` and
/// `position` + 5 (the centre, 4, is the probe's), summed.
fn traced_pair(frag_coord: vec2<f32>, position: u32, scene: Scene, camera: Camera) -> vec3<f32> {
    let first = primary_ray_direction(frag_coord + grid_sample_offset(position), frame.resolution, camera);
    let second = primary_ray_direction(frag_coord + grid_sample_offset(position + 5u), frame.resolution, camera);
    return trace(scene, camera.position, first) + trace(scene, camera.position, second);
}

/// The sum of the eight other samples of the pixel at quad position `own`
/// from their four pairs, `pairs[p]` traced by quad position p. Every form
/// adds in this one order, so their pixels agree to the bit: the pixel's own
/// pair and its row partner's, then its column partner's and the diagonal
/// one's. (Picked by selects: an array indexed by a value that varies across
/// lavapipe's lanes goes through memory.)
fn others_total(pairs: array<vec3<f32>, 4>, own: u32) -> vec3<f32> {
    return (picked(pairs, own) + picked(pairs, own ^ 1u)) + (picked(pairs, own ^ 2u) + picked(pairs, own ^ 3u));
}

/// The full path's pixel: the mean of the nine samples, the centre from the
/// probe (tinted for ANTIALIASING_DEBUG).
fn full_path_colour(others: vec3<f32>, centre: vec3<f32>) -> vec3<f32> {
    return tinted_for_debug((others + centre) / 9.0);
}

/// `colour`, or with ANTIALIASING_DEBUG tinted magenta: it took the full path.
fn tinted_for_debug(colour: vec3<f32>) -> vec3<f32> {
    if ANTIALIASING_DEBUG {
        return mix(clamp(colour, vec3<f32>(0.0), vec3<f32>(1.0)), vec3<f32>(1.0, 0.0, 1.0), 0.5);
    }
    return colour;
}

/// Pass 2's full path in the compute form, for the pixel at `frag_coord`
/// (Shadertoy's convention) at quad position `own`: all four pairs traced
/// here, so that the sum is the fragment form's.
fn resolve_full(frag_coord: vec2<f32>, own: u32, centre: vec3<f32>, constants: FrameConstants) -> vec3<f32> {
    let scene = build_scene(constants.bounce_heights);
    var pairs: array<vec3<f32>, 4>;
    for (var position = 0u; position < 4u; position++) {
        pairs[position] = traced_pair(frag_coord, position, scene, constants.camera);
    }
    return full_path_colour(others_total(pairs, own), centre);
}

/// Pass 2 as two passes of one draw each, so that lavapipe's 8-wide SIMD
/// shades the full path only in blocks that need it: code a fragment
/// shader holds costs there even where no lane takes it, but blocks that
/// fail the early depth test are skipped whole. The first settles every
/// pixel it can and marks each 2 × 2 quad with depth 0 where all four are
/// settled, else with which of them are not (`MARK_STEPS`); the second,
/// tested "less than" at depth 0, runs only on the marked quads, whole.
struct EasyFragment {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

/// A quad's mark: the bits of its pixels that need the full path (1 <<
/// their `QuadPlace::position`) as a depth of that many fifteenths, exact in 16 bits
/// (65535 = 15 · 4369); 0 where none does.
const MARK_STEPS: f32 = 15.0;

/// The bits of the pixels of `pixel`'s quad that need the full path, from
/// each pixel's own (`needs_full`): its row's, then its column's.
fn quad_needs_full(pixel: vec2<i32>, needs_full: bool) -> u32 {
    let place = quad_place(pixel);
    let own = vec4<u32>(select(0u, 1u << place.position, needs_full));
    let row = own | quad_partner_x(own, place.right);
    return (row | quad_partner_y(row, place.lower)).x;
}

@fragment
fn fs_resolve_easy(vertex: FullScreenVertex) -> EasyFragment {
    let pixel = vec2<i32>(vertex.position.xy);
    let easy = resolve_easy(probes_around_in_quad(pixel));
    let marks = quad_needs_full(pixel, !easy.agrees);
    return EasyFragment(vec4<f32>(easy.colour, 1.0), f32(marks) / MARK_STEPS);
}

/// `values[index]` by selects.
fn picked(values: array<vec3<f32>, 4>, index: u32) -> vec3<f32> {
    return select(select(values[0], values[1], index == 1u), select(values[2], values[3], index == 3u), index >= 2u);
}

/// Pass 2's marks, read by its full path where they pass its depth test.
@group(0) @binding(6) var marks: texture_depth_2d;

/// The bits of the pixels of `pixel`'s quad that need the full path
/// (`quad_needs_full`): a quad's pixels share its mark, and one beyond the
/// frame's last column or row (a helper, where the size is odd) reads its
/// partner's.
fn quad_mark(pixel: vec2<i32>) -> u32 {
    let inside = min(pixel, vec2<i32>(textureDimensions(marks)) - 1);
    return u32(round(textureLoad(marks, inside, 0) * MARK_STEPS));
}

/// The full path in a fragment shader, for a quad of which at least one
/// pixel needs it. The quad's four pixels share the work: each traces two
/// of the eight other samples (`traced_pair`) of every pixel of the quad
/// that needs them, and the pairs travel to their pixel through the
/// derivatives. A quad whose pixels all need the full path traces eight
/// samples in each as before; one with a single such pixel two. On
/// lavapipe, whose 8-wide vectors hold two quads and run as long as their
/// longest lane, 0.77 of the full path's samples are left at 640×360 (and
/// there the whole vector shares them instead: `full_path_vector.wgsl`). The
/// pixels of the quad that the cheap half settled keep its colour.
@fragment
fn fs_resolve_full(vertex: FullScreenVertex) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(vertex.position.xy);
    let place = quad_place(pixel);
    let own = place.position;
    let needing = quad_mark(pixel);
    let constants = vertex_constants(vertex);
    let scene = build_scene(constants.bounce_heights);
    // This pixel's pair of samples for each pixel of the quad (zero for
    // those that do not need them), one loop turn for each that does.
    let quad_corner = vertex.position - vec4<f32>(f32(own & 1u), f32(own >> 1u), 0.0, 0.0);
    // (A marked quad has at least one such pixel; the test comes last, see
    // `pixel_colour`.)
    var mine = array<vec3<f32>, 4>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    var left_to_trace = needing;
    loop {
        let position = firstTrailingBit(left_to_trace);
        left_to_trace &= left_to_trace - 1u;
        let at = quad_corner + vec4<f32>(f32(position & 1u), f32(position >> 1u), 0.0, 0.0);
        let pair = traced_pair(shadertoy_coord(at), own, scene, constants.camera);
        for (var slot = 0u; slot < 4u; slot++) {
            mine[slot] = select(mine[slot], pair, slot == position);
        }
        if left_to_trace == 0u {
            break;
        }
    }
    // The partners' pairs for this pixel: the row partner's directly; the
    // column partner's added to the diagonal one's, which the column
    // partner got from its own row partner in the same step. (Picked by
    // selects: an array indexed by a value that varies across lavapipe's
    // lanes goes through memory.)
    let row_partners = quad_partner_colours_x(picked(mine, own ^ 1u), picked(mine, own ^ 3u), place.right);
    let column_partners = quad_partner_colour_y(picked(mine, own ^ 2u) + row_partners[1], place.lower);
    // As `others_total` adds them, so that both forms agree to the bit.
    let others = (picked(mine, own) + row_partners[0]) + column_partners;
    let colour = full_path_colour(others, bitcast<vec3<f32>>(load_probe(pixel).xyz));
    if ((needing >> own) & 1u) == 0u {
        discard;
    }
    return vec4<f32>(colour, 1.0);
}

// The compute form (PASS = "compute"): the probe into a storage texture, the
// cheap half of pass 2 for every pixel, writing the pixels it settles and
// listing the others, then the full path over that list alone, dispatched
// indirectly, so that every invocation of a warp traces eight samples.

/// Pass 1's target in the compute form.
@group(0) @binding(3) var probe_target: texture_storage_2d<rgba32uint, write>;

/// The pixels that need the full path, and the indirect dispatch over them:
/// (x, y, z) workgroups for `cs_resolve_full`, in rows of x workgroups (no
/// dispatch may have more than 65535 in one direction) that the listing
/// adds as the list grows; the host sets x and resets the rest to (0, 1, 0)
/// before every frame. The listing writes it; the
/// full path reads it through `listed`, the same buffer bound read-only,
/// since wgpu lets a dispatch read its indirect arguments only from a buffer
/// it does not also write.
struct FullPathList {
    groups_x: u32,
    groups_y: atomic<u32>,
    groups_z: u32,
    count: atomic<u32>,
    pixels: array<u32>,
}
@group(0) @binding(4) var<storage, read_write> full_path: FullPathList;

struct ListedPixels {
    groups_x: u32,
    groups_y: u32,
    groups_z: u32,
    count: u32,
    pixels: array<u32>,
}
@group(0) @binding(5) var<storage, read> listed: ListedPixels;

/// Invocations per workgroup of `cs_resolve_full`.
const FULL_PATH_GROUP: u32 = 64u;

/// The compute pixel `id` (WGSL's rows) in Shadertoy's convention, jitter
/// included.
fn compute_coord(id: vec2<u32>) -> vec2<f32> {
    return vec2<f32>(f32(id.x) + 0.5, frame.resolution.y - (f32(id.y) + 0.5)) + frame.jitter;
}

@compute @workgroup_size(8, 8)
fn cs_probe(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(frame.resolution);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    textureStore(probe_target, id.xy, probe_pixel(compute_coord(id.xy), frame_constants()));
}

@compute @workgroup_size(8, 8)
fn cs_resolve_easy(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(frame.resolution);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let easy = resolve_easy(probes_around(vec2<i32>(id.xy)));
    if easy.agrees {
        textureStore(compute_target, id.xy, vec4<f32>(easy.colour, 1.0));
        return;
    }
    let slot = atomicAdd(&full_path.count, 1u);
    if slot < arrayLength(&full_path.pixels) {
        full_path.pixels[slot] = (id.y << 16u) | id.x;
        atomicMax(&full_path.groups_y, slot / (FULL_PATH_GROUP * full_path.groups_x) + 1u);
    } else {
        // A list too long for the device's largest buffer: traced here.
        store_full_pixel(id.xy);
    }
}

@compute @workgroup_size(64)
fn cs_resolve_full(@builtin(global_invocation_id) id: vec3<u32>) {
    let index = id.y * FULL_PATH_GROUP * listed.groups_x + id.x;
    if index >= min(listed.count, arrayLength(&listed.pixels)) {
        return;
    }
    let packed = listed.pixels[index];
    store_full_pixel(vec2<u32>(packed & 0xffffu, packed >> 16u));
}

/// The full path of the compute pixel `pixel`, into the target.
fn store_full_pixel(pixel: vec2<u32>) {
    let centre = bitcast<vec3<f32>>(load_probe(vec2<i32>(pixel)).xyz);
    let own = quad_place(vec2<i32>(pixel)).position;
    textureStore(compute_target, pixel, vec4<f32>(resolve_full(compute_coord(pixel), own, centre, frame_constants()), 1.0));
}
