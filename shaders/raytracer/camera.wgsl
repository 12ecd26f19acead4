//! The camera (chapter 3): its orbit, field of view and primary rays.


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
/// view. Only the mouse's x steers: it shifts the orbit angle. `aspect` is
/// the picture's width over its height.
fn build_camera(time: f32, mouse_x: f32, aspect: f32) -> Camera {
    let mouse_input = mouse_x / 100.0;
    let angle = time - mouse_input;
    let fov = frame.options.start_fov + portable_sin(angle) * frame.options.variance_fov;
    // The original's "window ratio" is height / width (the document's
    // Formel 4); the plane's width is its inverse, the aspect, its height 1.
    // Formel 3: half the width over the tangent of half the field of view.
    let plane_width = aspect;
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
/// origin bottom-left, pixel centres at +0.5) of a frame of `resolution`
/// pixels: Formeln 1 and 2. The plane is the picture's aspect wide (not
/// the pixels', which a frame traced at RENDER_SCALE may round) and 1 high.
fn primary_ray_direction(frag_coord: vec2<f32>, resolution: vec2<f32>, camera: Camera) -> vec3<f32> {
    let point_on_plane = vec3<f32>(
        ((frag_coord.x / resolution.x) - 0.5) * frame.aspect,
        (frag_coord.y / resolution.y) - 0.5,
        -camera.distance_to_plane,
    );
    return normalize(point_on_plane * camera.rotation);
}
