//! The bouncing-spheres raytracer as one full-screen fragment pass.
//!
//! A port of the Shadertoy shader documented in the seed document
//! ("Springende Sphären"); the chapter and formula numbers below are the
//! document's. Everything the host changes per frame arrives in `frame`
//! (resolution, time, mouse); everything that changes rarely is a pipeline
//! constant (`override`), so the compiled shader holds only what the
//! configuration needs. The expressions follow the original shader's order of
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
/// Rays per sample: the primary ray plus up to DEPTH − 1 reflections (chapter 8).
override DEPTH: u32 = 3u;
/// Field of view in degrees, centre of its oscillation (chapter 3.3).
override START_FOV: f32 = 90.0;
/// Amplitude of the field-of-view oscillation, degrees.
override VARIANCE_FOV: f32 = 20.0;
/// Camera y.
override CAMERA_HEIGHT: f32 = 2.0;
/// Radius of the camera's orbit around the y axis (chapter 3.5).
override RADIUS_OF_CAMERA_ORBIT: f32 = 5.0;
/// Bounce amplitude of the four spheres (chapter 10).
override JUMP_HEIGHT: f32 = 2.0;
/// Radius of the six spheres that form the room. Their surfaces stay where the
/// seed puts them (y = 0 and 5, x = ±5, z = −5 and 15) at any radius: each
/// centre lies WALL_RADIUS behind its surface.
override WALL_RADIUS: f32 = 9000.0;
/// The config's INTERSECTION as its index in the list of choices:
/// 0 "robust", the cancellation-free intersection (`sphere_intersect_robust`);
/// 1 "textbook", the original's quadratic (`sphere_intersect_textbook`).
override INTERSECTION: u32 = 0u;
const INTERSECTION_ROBUST: u32 = 0u;
/// Whether shadow rays also test the six room spheres. They cannot occlude
/// the light (see `in_shadow`) once the walls are flat enough, so the host
/// leaves this off; the tests turn it on to prove the frame unchanged.
override SHADOW_RAYS_TEST_WALLS: bool = false;

// ---------------------------------------------------------------------------
// Per-frame input, laid out in 16-byte groups (see src/render/frame.rs).
// ---------------------------------------------------------------------------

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
    /// Rounds the block up to a multiple of 16 bytes.
    padding_end: vec2<f32>,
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
    return abs(JUMP_HEIGHT * portable_sin(time * frequency)) + radius;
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
    let centre = anchor - WALL_RADIUS * facing;
    return Sphere(centre, WALL_RADIUS, anchor, facing, colour, 0.1, 0.8, 128.0, reflectiveness);
}

/// The heights of the four bouncing spheres' centres at time `time`, in
/// scene order.
fn bounce_heights(time: f32) -> vec4<f32> {
    return vec4<f32>(bounce_height(time, 3.0, 1.0), bounce_height(time, 1.0, 0.3),
                     bounce_height(time, 2.0, 0.4), bounce_height(time, 1.5, 0.7));
}

/// The ten spheres, the bouncing ones at `heights`: four bouncing ones, then
/// the six huge spheres whose surfaces form the room's floor, ceiling and
/// walls.
fn build_scene(heights: vec4<f32>) -> array<Sphere, SPHERE_COUNT> {
    let white = vec3<f32>(0.9, 0.9, 0.9);
    return array<Sphere, SPHERE_COUNT>(
        // Big, blue, slightly matt.
        bouncing_sphere(vec3<f32>(-1.0, heights.x, 0.0), 1.0, vec3<f32>(0.1, 0.3, 0.7), 0.1, 128.0, 0.3),
        // Small, purple.
        bouncing_sphere(vec3<f32>(1.0, heights.y, 0.0), 0.3, vec3<f32>(0.5, 0.1, 0.4), 0.1, 32.0, 0.3),
        // Medium-small, green.
        bouncing_sphere(vec3<f32>(-4.0, heights.z, 2.0), 0.4, vec3<f32>(0.2, 0.8, 0.2), 0.2, 32.0, 0.3),
        // Medium-big, an almost perfect mirror.
        bouncing_sphere(vec3<f32>(0.5, heights.w, 4.3), 0.7, vec3<f32>(0.1, 0.1, 0.1), 0.5, 32.0, 1.0),
        // Floor (surface at y = 0) and ceiling (y = 5).
        wall_sphere(vec3<f32>(0.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), white, 0.1),
        wall_sphere(vec3<f32>(0.0, 5.0, 0.0), vec3<f32>(0.0, -1.0, 0.0), white, 0.1),
        // Left wall, red (x = −5), and right wall, blue (x = 5).
        wall_sphere(vec3<f32>(-5.0, 0.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), 0.3),
        wall_sphere(vec3<f32>(5.0, 0.0, 0.0), vec3<f32>(-1.0, 0.0, 0.0), vec3<f32>(0.0, 0.0, 1.0), 0.3),
        // Front wall (z = −5) and back wall (z = 15).
        wall_sphere(vec3<f32>(0.0, 0.0, -5.0), vec3<f32>(0.0, 0.0, 1.0), white, 0.3),
        wall_sphere(vec3<f32>(0.0, 0.0, 15.0), vec3<f32>(0.0, 0.0, -1.0), white, 0.5),
    );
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
    let fov = START_FOV + portable_sin(angle) * VARIANCE_FOV;
    // The original's "window ratio" is height / width (the document's
    // Formel 4); the plane's width is its inverse, its height 1. Formel 3:
    // half the width over the tangent of half the field of view.
    let window_ratio = resolution.y / resolution.x;
    let plane_width = 1.0 / window_ratio;
    let distance = abs((plane_width / 2.0) / portable_tan(radians(fov / 2.0)));
    let position = vec3<f32>(
        portable_sin(angle) * RADIUS_OF_CAMERA_ORBIT,
        CAMERA_HEIGHT + 0.01 * portable_cos(time),
        portable_cos(angle) * RADIUS_OF_CAMERA_ORBIT,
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
    let from_anchor = origin - sphere.anchor;
    let half_b = dot(direction, from_anchor) + sphere.radius * dot(direction, sphere.facing);
    let c = dot(from_anchor, from_anchor) + 2.0 * sphere.radius * dot(from_anchor, sphere.facing);
    let discriminant = half_b * half_b - c;
    if half_b >= 0.0 || c <= 0.0 || discriminant <= 0.0 {
        return NO_HIT;
    }
    return c / (sqrt(discriminant) - half_b);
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
}

/// The nearest sphere along the ray (chapter 5): every sphere is tried and the
/// smallest positive distance wins.
fn closest_hit(scene: ptr<function, array<Sphere, SPHERE_COUNT>>, origin: vec3<f32>, direction: vec3<f32>) -> Hit {
    var hit = Hit(-1, NO_HIT);
    for (var index = 0u; index < SPHERE_COUNT; index++) {
        let distance = sphere_intersect((*scene)[index], origin, direction);
        if distance != NO_HIT && (distance < hit.distance || hit.distance == NO_HIT) {
            hit = Hit(i32(index), distance);
        }
    }
    return hit;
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
/// saves on 8-wide CPU SIMD).
///
/// The room spheres are skipped: the light (3, 3, 3) lies inside the room,
/// each wall sphere lies entirely behind its anchor plane, and a shaded point
/// lies on the room side of every plane or, on a curved wall, less than the
/// wall's sagitta (at most 20² / (8 · WALL_RADIUS), 0.05 at radius 1000) behind
/// one, from where its ray to the light leaves the wall. Below radius 1000
/// the walls are tested after all.
fn in_shadow(scene: ptr<function, array<Sphere, SPHERE_COUNT>>, point: vec3<f32>, to_light: vec3<f32>) -> bool {
    let light_distance = length(LIGHT_POSITION - point);
    let occluders = select(BOUNCING_SPHERE_COUNT, SPHERE_COUNT, SHADOW_RAYS_TEST_WALLS || WALL_RADIUS < 1000.0);
    var occluded = false;
    for (var index = 0u; index < occluders; index++) {
        let distance = sphere_intersect((*scene)[index], point, to_light);
        occluded = occluded | (distance != NO_HIT && distance < light_distance);
    }
    return occluded;
}

/// Colour of `point` on `sphere` under the Phong model (Formeln 12–19).
/// In shadow only the ambient term remains (Formel 19): the port follows the
/// document here, not the original's comma-expression slip that let a shadowed
/// reflection keep the previous bounce's diffuse term.
fn shade(scene: ptr<function, array<Sphere, SPHERE_COUNT>>, sphere: Sphere, point: vec3<f32>,
         normal: vec3<f32>, camera_position: vec3<f32>) -> vec3<f32> {
    let to_light = normalize(LIGHT_POSITION - point);
    var intensity = sphere.ambient_strength;
    if !in_shadow(scene, point, to_light) {
        let diffuse = max(0.0, dot(to_light, normal));
        // Formeln 15–18. The camera position serves every bounce, also for
        // reflected rays, as in the original.
        let to_camera = normalize(camera_position - point);
        let reflected_light = normalize(reflect(-to_light, normal));
        let specular = pow(max(0.0, dot(reflected_light, to_camera)), sphere.shininess);
        intensity += diffuse + sphere.specular_strength * specular;
    }
    return sphere.colour * LIGHT_COLOUR * intensity;
}

/// Colour seen along one primary ray, with up to DEPTH − 1 reflections
/// (chapter 8, Formel 22), iteratively since WGSL has no recursion: the first
/// hit gives c₀ and the weight f₀; each later hit adds weight · cₖ and then
/// scales the weight by its own reflectiveness. A ray that escapes adds nothing
/// more, so the loop ends there.
fn trace(scene: ptr<function, array<Sphere, SPHERE_COUNT>>, camera_position: vec3<f32>, primary_direction: vec3<f32>) -> vec3<f32> {
    var colour = BACKGROUND_COLOUR;
    var weight = 1.0;
    var origin = camera_position;
    var direction = primary_direction;
    for (var bounce = 0u; bounce < DEPTH; bounce++) {
        let hit = closest_hit(scene, origin, direction);
        if hit.sphere_index < 0 {
            break;
        }
        let sphere = (*scene)[hit.sphere_index];
        let point = origin + direction * hit.distance;
        let normal = surface_normal(sphere, point);
        let hit_colour = shade(scene, sphere, point, normal, camera_position);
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
    }
    return colour;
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

/// Colour of the pixel whose centre is at `frag_coord` (Shadertoy's
/// convention: origin bottom-left), shared by both entry points.
fn pixel_colour(pixel_centre: vec2<f32>, constants: FrameConstants) -> vec3<f32> {
    let resolution = frame.resolution;
    let frag_coord = pixel_centre + frame.jitter;
    var scene = build_scene(constants.bounce_heights);
    let camera = constants.camera;
    var colour = vec3<f32>(0.0);
    if SAMPLE_GRID > 0u {
        // n × n samples at the centres of an n × n split of the pixel.
        let cells = f32(SAMPLE_GRID);
        for (var i = 0u; i < SAMPLE_GRID; i++) {
            for (var j = 0u; j < SAMPLE_GRID; j++) {
                let offset = (vec2<f32>(f32(i), f32(j)) + 0.5) / cells - 0.5;
                let direction = primary_ray_direction(frag_coord + offset, resolution, camera);
                colour += trace(&scene, camera.position, direction);
            }
        }
        colour /= cells * cells;
    } else if ANTIALIASING_ENABLED {
        // Chapter 9: nine samples 0.3 px apart, averaged with equal weight.
        for (var i = -1; i <= 1; i++) {
            for (var j = -1; j <= 1; j++) {
                let offset = vec2<f32>(f32(i) * 0.3, f32(j) * 0.3);
                let direction = primary_ray_direction(frag_coord + offset, resolution, camera);
                colour += trace(&scene, camera.position, direction);
            }
        }
        colour /= 9.0;
    } else {
        let direction = primary_ray_direction(frag_coord, resolution, camera);
        colour = trace(&scene, camera.position, direction);
    }
    return colour;
}

/// The product's pass: one fragment per pixel of the full-screen triangle.
@fragment
fn fs_main(vertex: FullScreenVertex) -> @location(0) vec4<f32> {
    // WGSL's position has its origin top-left; Shadertoy's fragCoord bottom-left.
    let frag_coord = vec2<f32>(vertex.position.x, frame.resolution.y - vertex.position.y);
    let camera = Camera(vertex.camera_position, mat3x3<f32>(vertex.rotation_x, vertex.rotation_y, vertex.rotation_z),
                        vertex.distance_to_plane);
    let constants = FrameConstants(camera, vertex.bounce_heights);
    // Linear values straight into the 8-bit target, as the original does.
    return vec4<f32>(pixel_colour(frag_coord, constants), 1.0);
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
