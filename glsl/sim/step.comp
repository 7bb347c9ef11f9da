#version 450
// One 60 Hz step of the guide strands (TressFX model, Han & Harada 2012), one invocation per
// guide: the strand's constraints run root to tip (Gauss-Seidel), so a strand needs no
// barriers, and on a CPU driver the SIMD lanes are guides doing the same work. Mirrored
// line by line by `src/hair/sim/strand.rs` (the CPU reference the tests compare against).
#include "quat.glsl"
#include "sim.glsl"

layout(local_size_x = 64) in;

const uint MAX_POINTS = 64u;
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

// As `collide` in strand.rs: out of every sphere, keeping the distance to a when it can.
vec3 collide(vec3 a, vec3 b, float len, Pose pose) {
    for (uint k = 0u; k < 2u * sim.iterations.z; ++k) {
        uint j = k % sim.iterations.z;
        vec4 s = vec4(apply(pose, sim.spheres[j].xyz), sim.spheres[j].w);
        float r = s.w + sim.stiffness.w;
        if (dot(b - s.xyz, b - s.xyz) >= r * r) {
            continue;
        }
        vec3 ac = s.xyz - a;
        float d = length(ac);
        float h = (d * d + len * len - r * r) / (2.0 * max(d, 1e-20));
        float rho2 = len * len - h * h;
        if (d <= 1e-20 || rho2 <= 0.0) {
            b = push_out(b, s, sim.stiffness.w);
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
    return b;
}

void main() {
    uint g = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
    if (g >= sim.counts.x) {
        return;
    }
    uint n = sim.counts.y;
    uint base = g * n;
    uint pinned = clamp(sim.counts.w, 1u, n);
    float dt = sim.gravity.w;
    float time = step.wind.w;
    float phase = fract(0.7 * time + fract(float(g) * 0.618034));
    vec3 wind = step.wind.xyz * (1.0 + 0.5 * sin(TAU * phase));
    uint substeps = max(sim.counts.z, 1u);
    for (uint sub = 0u; sub < substeps; ++sub) {
        Pose pose = pose_at(float(sub + 1u) / float(substeps));
        // Verlet integration; attached vertices follow the head.
        for (uint i = 0u; i < n; ++i) {
            vec3 cur = positions[base + i].xyz;
            vec3 next;
            if (i < pinned) {
                next = apply(pose, rest[base + i].xyz);
            } else {
                vec3 t = safe_normalize(cur - positions[base + i - 1u].xyz);
                vec3 a = sim.gravity.xyz + (wind - t * dot(t, wind));
                next = cur + (cur - previous[base + i].xyz) * (1.0 - sim.stiffness.z) + a * (dt * dt);
            }
            previous[base + i] = vec4(cur, 0.0);
            positions[base + i].xyz = next;
        }
        // Global shape.
        for (uint i = pinned; i < n; ++i) {
            vec3 target = apply(pose, rest[base + i].xyz);
            vec3 cur = positions[base + i].xyz;
            positions[base + i].xyz = cur + (target - cur) * sim.stiffness.x;
        }
        // Local shape.
        for (uint it = 0u; it < sim.iterations.x; ++it) {
            vec4 frame = pose.rotation;
            for (uint i = 0u; i + 1u < n; ++i) {
                vec3 e = quat_rotate(frame, rest[base + i + 1u].xyz - rest[base + i].xyz);
                vec3 a = positions[base + i].xyz;
                vec3 b = positions[base + i + 1u].xyz;
                if (i + 1u >= pinned) {
                    vec3 d = (a + e - b) * sim.stiffness.y;
                    if (i >= pinned) {
                        positions[base + i].xyz = a - d * 0.5;
                        positions[base + i + 1u].xyz = b + d * 0.5;
                    } else {
                        positions[base + i + 1u].xyz = b + d;
                    }
                }
                vec3 edge = positions[base + i + 1u].xyz - positions[base + i].xyz;
                frame = normalize(quat_mul(rotation_between(e, edge), frame));
            }
        }
        // Edge lengths.
        for (uint it = 0u; it < sim.iterations.y; ++it) {
            for (uint i = 0u; i + 1u < n; ++i) {
                if (i + 1u < pinned) {
                    continue;
                }
                vec3 a = positions[base + i].xyz;
                vec3 b = positions[base + i + 1u].xyz;
                vec3 d = b - a;
                float len = length(d);
                if (len <= 1e-20) {
                    continue;
                }
                vec3 c = d * (1.0 - rest[base + i].w / len);
                if (i >= pinned) {
                    positions[base + i].xyz = a + c * 0.5;
                    positions[base + i + 1u].xyz = b - c * 0.5;
                } else {
                    positions[base + i + 1u].xyz = b - c;
                }
            }
        }
        // Exact lengths from the root, out of the head.
        for (uint i = pinned; i < n; ++i) {
            vec3 a = positions[base + i - 1u].xyz;
            float len = rest[base + i - 1u].w;
            vec3 b = a + safe_normalize(positions[base + i].xyz - a) * len;
            positions[base + i].xyz = collide(a, b, len, pose);
        }
    }

    // The hair passes' control points: the interpolating B-spline through the new positions
    // (Thomas algorithm, as `interpolating_control_points` in src/hair/bspline.rs).
    Pose pose = pose_at(1.0);
    uint out_base = g * (n + 2u);
    vec3 c[MAX_POINTS];
    c[0] = positions[base].xyz;
    c[n - 1u] = positions[base + n - 1u].xyz;
    if (n >= 3u) {
        uint m = n - 2u;
        float diag[MAX_POINTS];
        vec3 rhs[MAX_POINTS];
        for (uint i = 0u; i < m; ++i) {
            rhs[i] = 6.0 * positions[base + i + 1u].xyz;
            diag[i] = 4.0;
        }
        rhs[0] -= positions[base].xyz;
        rhs[m - 1u] -= positions[base + n - 1u].xyz;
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
        vec3 e = quat_rotate(frame, rest[base + i + 1u].xyz - rest[base + i].xyz);
        vec3 edge = positions[base + i + 1u].xyz - positions[base + i].xyz;
        frame = normalize(quat_mul(rotation_between(e, edge), frame));
        frames[out_base + i + 2u] = frame;
    }
    frames[out_base + n + 1u] = frame;
}
