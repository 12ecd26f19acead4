// The original Shadertoy shader's algorithm, restated in GLSL from
// ../shared/SCENE.md for the side-by-side benchmark (`spheres bench --entry
// glsl`). It is not the product: it is the yardstick the port is measured
// against, so it keeps the original's plain structure on purpose. The scene
// is rebuilt for every pixel, the camera for every sample, every ray (shadow
// rays too) asks for the nearest of all ten spheres with the textbook
// quadratic, the bounce loop always runs DEPTH times unless a ray escapes,
// and a shadowed point keeps the previous bounce's diffuse term, as the
// original's comma expression does.
//
// Shadertoy's interface: mainImage(out fragColor, in fragCoord) with
// iResolution, iTime and iMouse; the host (src/render/shadertoy.rs) adds the
// uniform block and main(). It may #define ANTIALIASING_ENABLED and DEPTH;
// the other options stay at the seed's values.

#ifndef ANTIALIASING_ENABLED
#define ANTIALIASING_ENABLED 1
#endif
#ifndef DEPTH
#define DEPTH 3
#endif
#define START_FOV 90.0
#define VARIANCE_FOV 20.0
#define CAMERA_HEIGHT 2.0
#define RADIUS_OF_CAMERA_ORBIT 5.0
#define JUMP_HEIGHT 2.0

#define SPHERE_COUNT 10
#define BACKGROUND_COLOUR vec3(0.2, 0.2, 0.2)
#define LIGHT_POSITION vec3(3.0, 3.0, 3.0)
#define LIGHT_COLOUR vec3(1.0, 1.0, 1.0)

struct Sphere {
    vec3 centre;
    float radius;
    vec3 colour;
    float ambient;
    float specular;
    float shininess;
    float reflectiveness;
};

Sphere spheres[SPHERE_COUNT];

float bounceHeight(float speed, float radius) {
    return abs(JUMP_HEIGHT * sin(iTime * speed)) + radius;
}

void buildScene() {
    spheres[0] = Sphere(vec3(-1.0, bounceHeight(3.0, 1.0), 0.0), 1.0, vec3(0.1, 0.3, 0.7), 0.1, 0.7, 128.0, 0.3);
    spheres[1] = Sphere(vec3(1.0, bounceHeight(1.0, 0.3), 0.0), 0.3, vec3(0.5, 0.1, 0.4), 0.1, 0.7, 32.0, 0.3);
    spheres[2] = Sphere(vec3(-4.0, bounceHeight(2.0, 0.4), 2.0), 0.4, vec3(0.2, 0.8, 0.2), 0.2, 0.7, 32.0, 0.3);
    spheres[3] = Sphere(vec3(0.5, bounceHeight(1.5, 0.7), 4.3), 0.7, vec3(0.1, 0.1, 0.1), 0.5, 0.7, 32.0, 1.0);
    spheres[4] = Sphere(vec3(0.0, -9000.0, 0.0), 9000.0, vec3(0.9, 0.9, 0.9), 0.1, 0.8, 128.0, 0.1);
    spheres[5] = Sphere(vec3(0.0, 9005.0, 0.0), 9000.0, vec3(0.9, 0.9, 0.9), 0.1, 0.8, 128.0, 0.1);
    spheres[6] = Sphere(vec3(-9005.0, 0.0, 0.0), 9000.0, vec3(1.0, 0.0, 0.0), 0.1, 0.8, 128.0, 0.3);
    spheres[7] = Sphere(vec3(9005.0, 0.0, 0.0), 9000.0, vec3(0.0, 0.0, 1.0), 0.1, 0.8, 128.0, 0.3);
    spheres[8] = Sphere(vec3(0.0, 0.0, -9005.0), 9000.0, vec3(0.9, 0.9, 0.9), 0.1, 0.8, 128.0, 0.3);
    spheres[9] = Sphere(vec3(0.0, 0.0, 9015.0), 9000.0, vec3(0.9, 0.9, 0.9), 0.1, 0.8, 128.0, 0.5);
}

// The textbook quadratic (chapter 4); the nearer root if it is positive,
// else -1.
float intersectSphere(Sphere sphere, vec3 origin, vec3 direction) {
    vec3 toOrigin = origin - sphere.centre;
    float a = dot(direction, direction);
    float b = 2.0 * dot(direction, toOrigin);
    float distanceToCentre = length(toOrigin);
    float c = distanceToCentre * distanceToCentre - sphere.radius * sphere.radius;
    float discriminant = b * b - 4.0 * a * c;
    if (discriminant > 0.0) {
        float t = (-b - sqrt(discriminant)) / (2.0 * a);
        if (t > 0.0) {
            return t;
        }
    }
    return -1.0;
}

// The nearest sphere along the ray; its index, or -1, and its distance.
int closestSphere(vec3 origin, vec3 direction, out float distanceToHit) {
    int nearest = -1;
    distanceToHit = 1e30;
    for (int i = 0; i < SPHERE_COUNT; i++) {
        float t = intersectSphere(spheres[i], origin, direction);
        if (t > 0.0 && t < distanceToHit) {
            distanceToHit = t;
            nearest = i;
        }
    }
    return nearest;
}

vec3 cameraPosition() {
    float angle = iTime - iMouse.x / 100.0;
    return vec3(RADIUS_OF_CAMERA_ORBIT * sin(angle), CAMERA_HEIGHT + 0.01 * cos(iTime),
                RADIUS_OF_CAMERA_ORBIT * cos(angle));
}

// The primary ray through fragment coordinate `coord` (origin bottom-left).
vec3 primaryDirection(vec2 coord) {
    float angle = iTime - iMouse.x / 100.0;
    float fov = radians(START_FOV + sin(angle) * VARIANCE_FOV);
    float ratio = iResolution.x / iResolution.y;
    float planeDistance = abs(ratio / (2.0 * tan(fov / 2.0)));
    vec3 onPlane = vec3((coord.x / iResolution.x - 0.5) * ratio, coord.y / iResolution.y - 0.5, -planeDistance);

    float pitch = 0.1 * sin(angle);
    float yaw = angle;
    float roll = 0.2 * sin(angle);
    // Transposed rotations, built column by column, applied to the row
    // vector from the left: the same as Rz * Ry * Rx * p with column vectors.
    mat3 rotateX = mat3(1.0, 0.0, 0.0, 0.0, cos(pitch), -sin(pitch), 0.0, sin(pitch), cos(pitch));
    mat3 rotateY = mat3(cos(yaw), 0.0, sin(yaw), 0.0, 1.0, 0.0, -sin(yaw), 0.0, cos(yaw));
    mat3 rotateZ = mat3(cos(roll), -sin(roll), 0.0, sin(roll), cos(roll), 0.0, 0.0, 0.0, 1.0);
    return normalize(onPlane * rotateX * rotateY * rotateZ);
}

vec3 traceRay(vec3 direction) {
    vec3 camera = cameraPosition();
    vec3 origin = camera;
    vec3 colour = BACKGROUND_COLOUR;
    float weight = 1.0;
    // Outside the loop, as in the original: a shadowed bounce resets only
    // the specular term and so keeps the previous bounce's diffuse one.
    float diffuse = 0.0;
    float specular = 0.0;
    for (int bounce = 0; bounce < DEPTH; bounce++) {
        float distanceToHit;
        int index = closestSphere(origin, direction, distanceToHit);
        if (index < 0) {
            break;
        }
        Sphere sphere = spheres[index];
        vec3 point = origin + direction * distanceToHit;
        vec3 normal = normalize(point - sphere.centre);
        vec3 toLight = normalize(LIGHT_POSITION - point);

        float distanceToOccluder;
        int occluder = closestSphere(point, toLight, distanceToOccluder);
        bool shadowed = occluder >= 0 && distanceToOccluder < length(LIGHT_POSITION - point);
        if (shadowed) {
            specular = 0.0;
        } else {
            diffuse = max(0.0, dot(normal, toLight));
            vec3 reflected = normalize(reflect(-toLight, normal));
            specular = pow(max(0.0, dot(reflected, normalize(camera - point))), sphere.shininess);
        }
        vec3 hitColour = sphere.colour * LIGHT_COLOUR * (sphere.ambient + diffuse + sphere.specular * specular);

        if (bounce == 0) {
            colour = hitColour;
            weight = sphere.reflectiveness;
        } else {
            colour += weight * hitColour;
            weight *= sphere.reflectiveness;
        }
        origin = point;
        direction = reflect(direction, normal);
    }
    return colour;
}

void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    buildScene();
    vec3 colour = vec3(0.0);
#if ANTIALIASING_ENABLED
    for (int i = -1; i <= 1; i++) {
        for (int j = -1; j <= 1; j++) {
            colour += traceRay(primaryDirection(fragCoord + vec2(float(i), float(j)) * 0.3));
        }
    }
    colour /= 9.0;
#else
    colour = traceRay(primaryDirection(fragCoord));
#endif
    fragColor = vec4(colour, 1.0);
}
