#version 450
// One 60 Hz step of the guide strands (TressFX model, Han & Harada 2012), one invocation per
// guide: the strand's constraints run root to tip (Gauss-Seidel), so a strand needs no
// barriers, and on a CPU driver the SIMD lanes are guides doing the same work. Mirrored
// line by line by `src/hair/sim/strand.rs` (the CPU reference the tests compare against).
#include "quat.glsl"
#include "sim.glsl"

layout(local_size_x = 64) in;

// Specialization constants (`render::sim_pass`): with the point count and the attached
// vertices known when the pipeline is made, every loop along the strand has a constant trip
// count, so the driver unrolls it and keeps the strand in registers instead of indexed memory
// (on lavapipe several times faster).
layout(constant_id = 0) const uint POINTS = 16u;
layout(constant_id = 1) const uint PINNED = 2u;
const float TAU = 6.28318530718;

struct Pose {
    vec4 rotation;
    vec3 translation;
};

vec3 apply(Pose p, vec3 v) {
    return quat_rotate(p.rotation, v) + p.translation;
}

Pose pose_at(float f) {
    vec4 a = step.from_rotation;
    vec4 b = step.to_rotation;
    if (dot(a, b) < 0.0) {
        b = -b;
    }
    Pose p;
    p.rotation = normalize(a + (b - a) * f);
    p.translation = step.from_translation.xyz + (step.to_translation.xyz - step.from_translation.xyz) * f;
    return p;
}

vec3 push_out(vec3 p, vec4 s, float margin) {
    vec3 d = p - s.xyz;
    float r = s.w + margin;
    float len2 = dot(d, d);
    if (len2 < r * r && len2 > 1e-20) {
        return s.xyz + d * (r / sqrt(len2));
    }
    return p;
}

// The strand, its previous positions and rest pose, in private memory for the whole step
// (one load and one store of the storage buffers per vertex).
vec3 P[POINTS];
vec3 Q[POINTS];
vec3 R[POINTS];
float L[POINTS];
// As `collide` in strand.rs: out of every sphere (two passes), keeping the distance to a when
// it can. In the head's rest frame, where the spheres are (a rotation keeps distances): two
// rotations per vertex instead of one per sphere, and the spheres read straight from the
// uniforms (an indexed private array costs far more on lavapipe).
vec3 collide(vec3 a_world, vec3 b_world, float len, Pose pose) {
    vec4 inv = vec4(-pose.rotation.xyz, pose.rotation.w);
    vec3 a = quat_rotate(inv, a_world - pose.translation);
    vec3 b = quat_rotate(inv, b_world - pose.translation);
    bool moved = false;
    uint count = sim.iterations.z;
    float margin = sim.stiffness.w;
    for (uint k = 0u; k < 2u * count; ++k) {
        vec4 s = sim.spheres[k < count ? k : k - count];
        float r = s.w + margin;
        if (dot(b - s.xyz, b - s.xyz) >= r * r) {
            continue;
        }
        moved = true;
        vec3 ac = s.xyz - a;
        float d = length(ac);
        float h = (d * d + len * len - r * r) / (2.0 * max(d, 1e-20));
        float rho2 = len * len - h * h;
        if (d <= 1e-20 || rho2 <= 0.0) {
            b = push_out(b, s, margin);
            continue;
        }
        vec3 u = ac / d;
        vec3 ab = b - a;
        vec3 perp = safe_normalize(ab - u * dot(u, ab));
        if (perp == vec3(0.0)) {
            perp = safe_normalize(cross(u, abs(u.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
        }
        b = a + u * h + perp * sqrt(rho2);
    }
    return moved ? apply(pose, b) : b_world;
}

void main() {
    uint g = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
    if (g >= sim.counts.x) {
        return;
    }
    // Constants once specialized; PINNED is in 1..=POINTS (clamped by the host).
    uint n = POINTS;
    uint base = g * n;
    uint pinned = PINNED;
    float dt = sim.gravity.w;
    float time = step.wind.w;
    float phase = fract(0.7 * time + fract(float(g) * 0.618034));
    vec3 wind = step.wind.xyz * (1.0 + 0.5 * sin(TAU * phase));
    for (uint i = 0u; i < n; ++i) {
        P[i] = positions[base + i].xyz;
        Q[i] = previous[base + i].xyz;
        R[i] = rest[base + i].xyz;
        L[i] = rest[base + i].w;
    }
    uint substeps = max(sim.counts.z, 1u);
    for (uint sub = 0u; sub < substeps; ++sub) {
        Pose pose = pose_at(float(sub + 1u) / float(substeps));
        // Verlet integration; attached vertices follow the head.
        for (uint i = 0u; i < n; ++i) {
            vec3 cur = P[i];
            vec3 next;
            if (i < pinned) {
                next = apply(pose, R[i]);
            } else {
                vec3 t = safe_normalize(cur - P[i - 1u]);
                vec3 a = sim.gravity.xyz + (wind - t * dot(t, wind));
                next = cur + (cur - Q[i]) * (1.0 - sim.stiffness.z) + a * (dt * dt);
            }
            Q[i] = cur;
            P[i] = next;
        }
        // Global shape.
        for (uint i = pinned; i < n; ++i) {
            vec3 target = apply(pose, R[i]);
            P[i] = P[i] + (target - P[i]) * sim.stiffness.x;
        }
        // Local shape.
        for (uint it = 0u; it < sim.iterations.x; ++it) {
            vec4 frame = pose.rotation;
            for (uint i = 0u; i + 1u < n; ++i) {
                vec3 e = quat_rotate(frame, R[i + 1u] - R[i]);
                vec3 a = P[i];
                vec3 b = P[i + 1u];
                if (i + 1u >= pinned) {
                    vec3 d = (a + e - b) * sim.stiffness.y;
                    if (i >= pinned) {
                        P[i] = a - d * 0.5;
                        P[i + 1u] = b + d * 0.5;
                    } else {
                        P[i + 1u] = b + d;
                    }
                }
                frame = normalize(quat_mul(rotation_between(e, P[i + 1u] - P[i]), frame));
            }
        }
        // Edge lengths.
        for (uint it = 0u; it < sim.iterations.y; ++it) {
            for (uint i = pinned - 1u; i + 1u < n; ++i) {
                vec3 a = P[i];
                vec3 b = P[i + 1u];
                vec3 d = b - a;
                float len = length(d);
                if (len <= 1e-20) {
                    continue;
                }
                vec3 c = d * (1.0 - L[i] / len);
                if (i >= pinned) {
                    P[i] = a + c * 0.5;
                    P[i + 1u] = b - c * 0.5;
                } else {
                    P[i + 1u] = b - c;
                }
            }
        }
        // Exact lengths from the root, out of the head.
        for (uint i = pinned; i < n; ++i) {
            vec3 a = P[i - 1u];
            vec3 b = a + safe_normalize(P[i] - a) * L[i - 1u];
            P[i] = collide(a, b, L[i - 1u], pose);
        }
    }
    for (uint i = 0u; i < n; ++i) {
        positions[base + i].xyz = P[i];
        previous[base + i] = vec4(Q[i], 0.0);
    }

    // The hair passes' control points: the interpolating B-spline through the new positions
    // (Thomas algorithm, as `interpolating_control_points` in src/hair/bspline.rs).
    Pose pose = pose_at(1.0);
    uint out_base = g * (n + 2u);
    vec3 c[POINTS];
    c[0] = P[0];
    c[n - 1u] = P[n - 1u];
    if (n >= 3u) {
        uint m = n - 2u;
        float diag[POINTS];
        vec3 rhs[POINTS];
        for (uint i = 0u; i < m; ++i) {
            rhs[i] = 6.0 * P[i + 1u];
            diag[i] = 4.0;
        }
        rhs[0] -= P[0];
        rhs[m - 1u] -= P[n - 1u];
        for (uint i = 1u; i < m; ++i) {
            float w = 1.0 / diag[i - 1u];
            diag[i] -= w;
            rhs[i] -= w * rhs[i - 1u];
        }
        c[m] = rhs[m - 1u] / diag[m - 1u];
        for (uint i = m - 1u; i > 0u; --i) {
            c[i] = (rhs[i - 1u] - c[i + 1u]) / diag[i - 1u];
        }
    }
    for (uint i = 0u; i < n; ++i) {
        control_points[out_base + i + 1u] = vec4(c[i], positions[base + i].w);
    }
    control_points[out_base] = vec4(2.0 * c[0] - c[1], positions[base].w);
    control_points[out_base + n + 1u] = vec4(2.0 * c[n - 1u] - c[n - 2u], positions[base + n - 1u].w);
    // Per control point, the rotation its follow strands' offsets turn by.
    vec4 frame = pose.rotation;
    frames[out_base] = frame;
    frames[out_base + 1u] = frame;
    for (uint i = 0u; i + 1u < n; ++i) {
        vec3 e = quat_rotate(frame, R[i + 1u] - R[i]);
        vec3 edge = P[i + 1u] - P[i];
        frame = normalize(quat_mul(rotation_between(e, edge), frame));
        frames[out_base + i + 2u] = frame;
    }
    frames[out_base + n + 1u] = frame;
}
