//! The scene's spheres: the four bouncing ones and the six huge spheres of
//! the room, built from constants and the frame's bounce heights.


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
    let centre = anchor - WALL_RADIUS * facing;
    return Sphere(centre, WALL_RADIUS, anchor, facing, colour, 0.1, 0.8, 128.0, reflectiveness);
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
