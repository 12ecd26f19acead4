//! A CPU reference renderer in f64: the yardstick the GPU frames are held to.
//!
//! Written from the seed document and `SCENE.md`, not translated from the
//! WGSL: the camera is the document's column-vector product
//! Rz(roll) · Ry(yaw) · Rx(pitch) · p, the intersection uses the
//! cancellation-free form of the quadratic's roots, and the arithmetic is
//! f64 throughout. Where the two renderers agree, a transcription slip in
//! either would have to be made twice in two different forms.
//!
//! Rows are shared out over all cores.

use glam::{DMat3, DVec2, DVec3};

use crate::config::Options;
use crate::render::linear_to_rgba8;

/// Light and background of the seed scene (chapter 2).
pub const LIGHT_POSITION: DVec3 = DVec3::new(3.0, 3.0, 3.0);
pub const LIGHT_COLOUR: DVec3 = DVec3::ONE;
pub const BACKGROUND: DVec3 = DVec3::splat(0.2);

/// A sphere and its Phong material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub centre: DVec3,
    pub radius: f64,
    pub colour: DVec3,
    pub ambient: f64,
    pub specular: f64,
    pub shininess: f64,
    pub reflectiveness: f64,
}

/// Everything fixed for one frame: spheres, camera and projection.
#[derive(Debug, Clone)]
pub struct Frame {
    pub spheres: Vec<Sphere>,
    pub camera_position: DVec3,
    /// Maps a point of the projection plane (camera space) to a world direction.
    pub camera_rotation: DMat3,
    pub distance_to_plane: f64,
    pub size: (u32, u32),
    pub depth: u32,
    pub antialiasing: bool,
    /// 0: the seed's sampling; n ≥ 1: n × n samples over the pixel.
    pub sample_grid: u32,
}

/// The document's rotation matrices (Formeln 5–7), as column-vector maps.
fn rotation_x(angle: f64) -> DMat3 {
    let (s, c) = angle.sin_cos();
    DMat3::from_cols(DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, c, s), DVec3::new(0.0, -s, c))
}

fn rotation_y(angle: f64) -> DMat3 {
    let (s, c) = angle.sin_cos();
    DMat3::from_cols(DVec3::new(c, 0.0, -s), DVec3::new(0.0, 1.0, 0.0), DVec3::new(s, 0.0, c))
}

fn rotation_z(angle: f64) -> DMat3 {
    let (s, c) = angle.sin_cos();
    DMat3::from_cols(DVec3::new(c, s, 0.0), DVec3::new(-s, c, 0.0), DVec3::new(0.0, 0.0, 1.0))
}

impl Frame {
    /// The scene at `time` seen with `mouse_x` (Shadertoy pixels) on a
    /// `size` target, per SCENE.md.
    pub fn new(options: &Options, time: f64, mouse_x: f64, size: (u32, u32)) -> Self {
        let bounce = |frequency: f64, radius: f64| (options.jump_height * (time * frequency).sin()).abs() + radius;
        let small = |centre: DVec3, radius: f64, colour: DVec3, ambient: f64, shininess: f64, reflectiveness: f64| {
            Sphere { centre, radius, colour, ambient, specular: 0.7, shininess, reflectiveness }
        };
        // A room sphere whose surface passes through `anchor` with normal
        // `facing`: its centre lies the wall radius behind the surface.
        let r = options.wall_radius;
        let wall = |anchor: DVec3, facing: DVec3, colour: DVec3, reflectiveness: f64| Sphere {
            centre: anchor - r * facing,
            radius: r,
            colour,
            ambient: 0.1,
            specular: 0.8,
            shininess: 128.0,
            reflectiveness,
        };
        let white = DVec3::splat(0.9);
        let spheres = vec![
            small(DVec3::new(-1.0, bounce(3.0, 1.0), 0.0), 1.0, DVec3::new(0.1, 0.3, 0.7), 0.1, 128.0, 0.3),
            small(DVec3::new(1.0, bounce(1.0, 0.3), 0.0), 0.3, DVec3::new(0.5, 0.1, 0.4), 0.1, 32.0, 0.3),
            small(DVec3::new(-4.0, bounce(2.0, 0.4), 2.0), 0.4, DVec3::new(0.2, 0.8, 0.2), 0.2, 32.0, 0.3),
            small(DVec3::new(0.5, bounce(1.5, 0.7), 4.3), 0.7, DVec3::splat(0.1), 0.5, 32.0, 1.0),
            wall(DVec3::ZERO, DVec3::Y, white, 0.1),
            wall(DVec3::new(0.0, 5.0, 0.0), DVec3::NEG_Y, white, 0.1),
            wall(DVec3::new(-5.0, 0.0, 0.0), DVec3::X, DVec3::new(1.0, 0.0, 0.0), 0.3),
            wall(DVec3::new(5.0, 0.0, 0.0), DVec3::NEG_X, DVec3::new(0.0, 0.0, 1.0), 0.3),
            wall(DVec3::new(0.0, 0.0, -5.0), DVec3::Z, white, 0.3),
            wall(DVec3::new(0.0, 0.0, 15.0), DVec3::NEG_Z, white, 0.5),
        ];
        let angle = time - mouse_x / 100.0;
        let fov = (options.start_fov + angle.sin() * options.variance_fov).to_radians();
        let ratio = f64::from(size.0) / f64::from(size.1);
        let camera_position = DVec3::new(
            options.radius_of_camera_orbit * angle.sin(),
            options.camera_height + 0.01 * time.cos(),
            options.radius_of_camera_orbit * angle.cos(),
        );
        let camera_rotation = rotation_z(0.2 * angle.sin()) * rotation_y(angle) * rotation_x(0.1 * angle.sin());
        Self {
            spheres,
            camera_position,
            camera_rotation,
            distance_to_plane: (ratio / (2.0 * (fov / 2.0).tan())).abs(),
            size,
            depth: options.depth,
            antialiasing: options.antialiasing_enabled,
            sample_grid: options.sample_grid,
        }
    }

    /// Primary ray direction through `frag_coord` (origin bottom-left).
    pub fn primary_direction(&self, frag_coord: DVec2) -> DVec3 {
        let (width, height) = (f64::from(self.size.0), f64::from(self.size.1));
        let ratio = width / height;
        let on_plane =
            DVec3::new((frag_coord.x / width - 0.5) * ratio, frag_coord.y / height - 0.5, -self.distance_to_plane);
        (self.camera_rotation * on_plane).normalize()
    }

    /// Nearest hit along a ray with unit `direction`: sphere index and distance.
    pub fn closest_hit(&self, origin: DVec3, direction: DVec3) -> Option<(usize, f64)> {
        self.spheres
            .iter()
            .enumerate()
            .filter_map(|(index, sphere)| nearer_root(sphere, origin, direction).map(|t| (index, t)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// Chapter 7: the ray towards the light meets a sphere before the light.
    pub fn in_shadow(&self, point: DVec3) -> bool {
        let to_light = LIGHT_POSITION - point;
        let distance = to_light.length();
        self.closest_hit(point, to_light / distance).is_some_and(|(_, t)| t < distance)
    }

    /// Phong colour of a hit (Formeln 13–19); in shadow, ambient only.
    pub fn shade(&self, sphere: &Sphere, point: DVec3, normal: DVec3) -> DVec3 {
        let mut intensity = sphere.ambient;
        if !self.in_shadow(point) {
            let to_light = (LIGHT_POSITION - point).normalize();
            let to_camera = (self.camera_position - point).normalize();
            // Formel 16: the light ray mirrored at the surface.
            let incoming = -to_light;
            let mirrored = (incoming - 2.0 * normal.dot(incoming) * normal).normalize();
            let theta = mirrored.dot(to_camera);
            let specular = if theta > 0.0 { theta.powf(sphere.shininess) } else { 0.0 };
            intensity += normal.dot(to_light).max(0.0) + sphere.specular * specular;
        }
        sphere.colour * LIGHT_COLOUR * intensity
    }

    /// Colour along one primary ray with up to `depth` rays (Formel 22).
    pub fn trace(&self, direction: DVec3) -> DVec3 {
        let mut origin = self.camera_position;
        let mut direction = direction;
        let mut colour = DVec3::ZERO;
        let mut weight = 1.0;
        for bounce in 0..self.depth {
            let Some((index, t)) = self.closest_hit(origin, direction) else {
                // A primary ray that misses shows the background; a
                // reflected one that misses adds nothing.
                return if bounce == 0 { BACKGROUND } else { colour };
            };
            let sphere = &self.spheres[index];
            let point = origin + direction * t;
            let normal = (point - sphere.centre).normalize();
            colour += weight * self.shade(sphere, point, normal);
            weight *= sphere.reflectiveness;
            origin = point;
            direction = direction - 2.0 * direction.dot(normal) * normal;
        }
        colour
    }

    /// Linear colour of the pixel whose centre is at `frag_coord`.
    pub fn pixel(&self, frag_coord: DVec2) -> DVec3 {
        if self.sample_grid > 0 {
            let cells = f64::from(self.sample_grid);
            let mut sum = DVec3::ZERO;
            for i in 0..self.sample_grid {
                for j in 0..self.sample_grid {
                    let offset = (DVec2::new(f64::from(i), f64::from(j)) + 0.5) / cells - 0.5;
                    sum += self.trace(self.primary_direction(frag_coord + offset));
                }
            }
            return sum / (cells * cells);
        }
        if !self.antialiasing {
            return self.trace(self.primary_direction(frag_coord));
        }
        let mut sum = DVec3::ZERO;
        for i in -1..=1 {
            for j in -1..=1 {
                let offset = DVec2::new(f64::from(i), f64::from(j)) * 0.3;
                sum += self.trace(self.primary_direction(frag_coord + offset));
            }
        }
        sum / 9.0
    }

    /// Renders the frame into linear colours, top row first, on all cores.
    pub fn render_linear(&self) -> Vec<DVec3> {
        let (width, height) = (self.size.0 as usize, self.size.1 as usize);
        let mut pixels = vec![DVec3::ZERO; width * height];
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let rows_per_chunk = height.div_ceil(threads * 4).max(1);
        let next_chunk = std::sync::atomic::AtomicUsize::new(0);
        let chunks: Vec<(usize, &mut [DVec3])> = pixels.chunks_mut(rows_per_chunk * width).enumerate().collect();
        let chunks = std::sync::Mutex::new(chunks.into_iter().map(Some).collect::<Vec<_>>());
        std::thread::scope(|scope| {
            for _ in 0..threads {
                scope.spawn(|| loop {
                    let index = next_chunk.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let taken = chunks.lock().ok().and_then(|mut list| list.get_mut(index).and_then(Option::take));
                    let Some((chunk_index, rows)) = taken else { break };
                    for (offset, colour) in rows.iter_mut().enumerate() {
                        let row = chunk_index * rows_per_chunk + offset / width;
                        let column = offset % width;
                        // Top row first in memory; fragCoord's y counts from the bottom.
                        let frag_coord = DVec2::new(column as f64 + 0.5, (height - 1 - row) as f64 + 0.5);
                        *colour = self.pixel(frag_coord);
                    }
                });
            }
        });
        pixels
    }

    /// Renders the frame into 8-bit RGBA the way a UNORM target stores it:
    /// clamped to [0, 1], scaled to 255 and rounded to nearest.
    pub fn render_rgba8(&self) -> image::RgbaImage {
        linear_to_rgba8(self.size, self.render_linear().iter().map(DVec3::to_array))
    }
}

/// Chapter 4's nearer root t₁ for a unit `direction`, when it lies ahead.
/// Written as t₁ = c / (−b' + √(b'² − c)) when the sphere is ahead (b' < 0),
/// so that no two nearly equal numbers are subtracted.
pub fn nearer_root(sphere: &Sphere, origin: DVec3, direction: DVec3) -> Option<f64> {
    let to_origin = origin - sphere.centre;
    let half_b = direction.dot(to_origin);
    let distance = to_origin.length();
    // |K − A|² − r² factored, exact for huge spheres.
    let c = (distance - sphere.radius) * (distance + sphere.radius);
    let discriminant = half_b * half_b - c;
    if discriminant <= 0.0 {
        return None;
    }
    let root = discriminant.sqrt();
    let nearer = if half_b < 0.0 { c / (-half_b + root) } else { -half_b - root };
    (nearer > 0.0).then_some(nearer)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_sphere_at(centre: DVec3) -> Sphere {
        Sphere {
            centre,
            radius: 1.0,
            colour: DVec3::ONE,
            ambient: 0.1,
            specular: 0.7,
            shininess: 32.0,
            reflectiveness: 0.3,
        }
    }

    #[test]
    fn a_ray_at_the_centre_hits_at_distance_minus_radius() {
        let sphere = unit_sphere_at(DVec3::new(0.0, 0.0, -10.0));
        let t = nearer_root(&sphere, DVec3::ZERO, DVec3::NEG_Z).expect("a hit");
        assert!((t - 9.0).abs() < 1e-12, "t = {t}");
    }

    #[test]
    fn a_sphere_behind_the_ray_is_missed() {
        let sphere = unit_sphere_at(DVec3::new(0.0, 0.0, 10.0));
        assert_eq!(nearer_root(&sphere, DVec3::ZERO, DVec3::NEG_Z), None);
    }

    #[test]
    fn a_tangent_ray_misses_and_a_slightly_inner_one_hits() {
        let sphere = unit_sphere_at(DVec3::new(1.0, 0.0, -10.0));
        // Discriminant exactly 0: the document's "touching" case, no collision.
        assert_eq!(nearer_root(&sphere, DVec3::ZERO, DVec3::NEG_Z), None);
        let inner = nearer_root(&sphere, DVec3::new(1e-6, 0.0, 0.0), DVec3::NEG_Z).expect("a hit");
        assert!((inner - 10.0).abs() < 2e-3, "t = {inner}");
    }

    #[test]
    fn a_ray_leaving_a_surface_does_not_hit_its_own_sphere() {
        let sphere = unit_sphere_at(DVec3::ZERO);
        assert_eq!(nearer_root(&sphere, DVec3::new(0.0, 1.0, 0.0), DVec3::Y), None);
    }

    #[test]
    fn huge_walls_put_their_surfaces_where_the_seed_says() {
        let frame = Frame::new(&Options::default(), 0.0, 0.0, (16, 9));
        let (index, t) = frame.closest_hit(DVec3::new(0.0, 2.0, 0.0), DVec3::NEG_Y).expect("the floor");
        assert_eq!(index, 4, "the floor sphere");
        assert!((t - 2.0).abs() < 1e-9, "floor at y = 0, t = {t}");
        let (index, t) = frame.closest_hit(DVec3::new(0.0, 2.0, 0.0), DVec3::X).expect("the right wall");
        assert_eq!(index, 7);
        assert!((t - 5.0).abs() < 1e-3, "right wall near x = 5, t = {t}");
    }

    #[test]
    fn the_floor_under_a_resting_sphere_is_in_shadow_and_beside_it_is_lit() {
        // At time 0 every sphere rests on the floor; the light is at (3, 3, 3).
        let frame = Frame::new(&Options::default(), 0.0, 0.0, (16, 9));
        // The big sphere touches the floor at (−1, 0, 0): the point on the
        // floor just away from the light, behind it, is shadowed.
        let behind =
            DVec3::new(-1.0, 0.0, 0.0) + (DVec3::new(-1.0, 0.0, 0.0) - DVec3::new(3.0, 0.0, 3.0)).normalize() * 0.5;
        assert!(frame.in_shadow(behind));
        assert!(!frame.in_shadow(DVec3::new(3.0, 0.0, -3.0)));
        // A shadowed point gets ambient light only (Formel 19).
        let floor = frame.spheres[4];
        let colour = frame.shade(&floor, behind, DVec3::Y);
        assert!((colour - floor.colour * floor.ambient).length() < 1e-12);
    }

    #[test]
    fn the_camera_looks_at_the_room_centre_at_time_zero() {
        // Time 0, mouse 0: camera at (0, 2.01, 5), yaw 0, no pitch or roll,
        // so the central ray points straight down −z.
        let frame = Frame::new(&Options::default(), 0.0, 0.0, (2, 2));
        assert!((frame.camera_position - DVec3::new(0.0, 2.01, 5.0)).length() < 1e-12);
        let centre = frame.primary_direction(DVec2::new(1.0, 1.0));
        assert!((centre - DVec3::NEG_Z).length() < 1e-12, "{centre}");
        // fov 90° with a 1:1 target: the plane is 1/2 away, the right edge at 45°.
        let right_edge = frame.primary_direction(DVec2::new(2.0, 1.0));
        assert!((right_edge.x - right_edge.z.abs()).abs() < 1e-12, "{right_edge}");
    }

    #[test]
    fn yaw_turns_the_view_with_the_orbit() {
        // A quarter orbit: the camera stands at x = 5 and looks towards −x.
        let time = std::f64::consts::FRAC_PI_2;
        let frame = Frame::new(&Options::default(), time, 0.0, (2, 2));
        assert!((frame.camera_position.x - 5.0).abs() < 1e-12);
        let centre = frame.primary_direction(DVec2::new(1.0, 1.0));
        assert!(centre.x < -0.9, "{centre}");
    }
}
