#version 450
// One 60 Hz step of the guide strands (TressFX model, Han & Harada 2012), one invocation per
// guide: the strand's constraints run root to tip (Gauss-Seidel), so a strand needs no
// barriers, and on a CPU driver the SIMD lanes are guides doing the same work. Mirrored
// line by line by `src/hair/sim/strand.rs` (the CPU reference the tests compare against).
#extension GL_EXT_control_flow_attributes : require
#include "quat.glsl"
#include "sim.glsl"

// Guides per workgroup (`render::sim_pass`): small, so a few hundred guides still spread
// evenly over a CPU driver's threads.
layout(local_size_x = 32) in;

// Specialization constants (`render::sim_pass`): with the point count, the attached vertices
// and the collision spheres known when the pipeline is made, every loop along the strand has a
// constant trip count and is unrolled (`[[unroll]]`: NIR's own heuristic leaves the larger
// bodies rolled), so every access to the private arrays below has a constant index and they
// live in registers. On lavapipe an indexed private array costs a per-lane gather or scatter.
layout(constant_id = 0) const uint POINTS = 16u;
layout(constant_id = 1) const uint PINNED = 2u;
// At least 1: a shape without spheres gets one of radius 0, which holds nothing.
layout(constant_id = 2) const uint SPHERES = 8u;
// Read the guide state through the texel views (false: through the storage buffers, where
// the device's views cannot cover it).
layout(constant_id = 3) const bool TEXEL_LOADS = true;
TEXEL_READ(vec4, position_at, TEXEL_LOADS, position_texels, positions, xyzw)
TEXEL_READ(vec4, previous_at, TEXEL_LOADS, previous_texels, previous, xyzw)
TEXEL_READ(vec4, rest_at, TEXEL_LOADS, rest_texels, rest, xyzw)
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

// The strand, its previous positions and rest pose, in private memory for the whole step
// (one load and one store of the storage buffers per vertex). Every loop over them is
// unrolled (`[[unroll]]`, constant trip counts), so each access has a constant index and
// the arrays live in registers: an indexed private array costs far more on lavapipe.
vec3 P[POINTS];
vec3 Q[POINTS];
vec3 R[POINTS];
float L[POINTS];
// Fiber diameters (positions' w), carried into the control points.
float W[POINTS];
// The collision spheres in the substep's pose: xyz centre, w radius grown by the margin
// (as `Substep::spheres` and `collide` in strand.rs).
vec4 S[SPHERES];

// Bit j set: `b` is inside sphere j (a padding sphere, radius 0, holds nothing).
uint inside(vec3 b) {
    uint m = 0u;
    [[unroll]] for (uint j = 0u; j < SPHERES; ++j) {
        vec3 d = b - S[j].xyz;
        m |= uint(dot(d, d) < S[j].w * S[j].w) << j;
    }
    return m;
}

// The next of the two passes' sphere slots (slot k: sphere k mod SPHERES) from slot `from`
// on whose sphere holds `b`; -1 when none. Slots between are the ones `collide` in
// strand.rs skips (b is outside them and does not move meanwhile).
int next_slot(vec3 b, uint from) {
    uint m = inside(b);
    return findLSB((m | (m << SPHERES)) & (~0u << from));
}

// As `collide` in strand.rs: `b` out of every sphere, two passes, keeping its distance to
// `a` when it can. The loop visits only the slots whose sphere holds the vertex: a SIMD CPU
// driver runs a loop while any lane needs it and a branch always, so this costs one pass
// where no lane touches the head instead of every sphere twice.
vec3 collide(vec3 a, vec3 b, float len) {
    int k = next_slot(b, 0u);
    while (k >= 0) {
        uint j = uint(k) % SPHERES;
        vec4 s = S[0];
        [[unroll]] for (uint i = 1u; i < SPHERES; ++i) {
            s = j == i ? S[i] : s;
        }
        float r = s.w;
        vec3 ac = s.xyz - a;
        float d = length(ac);
        float h = (d * d + len * len - r * r) / (2.0 * max(d, 1e-20));
        float rho2 = len * len - h * h;
        if (d <= 1e-20 || rho2 <= 0.0) {
            // The plain radial push (`push_out`).
            vec3 e = b - s.xyz;
            float len2 = dot(e, e);
            if (len2 < r * r && len2 > 1e-20) {
                b = s.xyz + e * (r / sqrt(len2));
            }
        } else {
            vec3 u = ac / d;
            vec3 ab = b - a;
            vec3 perp = safe_normalize(ab - u * dot(u, ab));
            if (perp == vec3(0.0)) {
                perp = safe_normalize(cross(u, abs(u.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
            }
            b = a + u * h + perp * sqrt(rho2);
        }
        k = next_slot(b, uint(k) + 1u);
    }
    return b;
}

void main() {
    uint g = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 32u;
    if (g >= sim.counts.x) {
        return;
    }
    // Constants once specialized; PINNED is in 1..=POINTS (clamped by the host).
    uint n = POINTS;
    uint base = g * n;
    uint pinned = PINNED;
    // The uniforms once, before the loops (a load inside an unrolled loop may be repeated per
    // copy, and lavapipe may gather it per lane).
    float dt = sim.gravity.w;
    vec3 gravity = sim.gravity.xyz;
    float global_stiffness = sim.stiffness.x;
    float local_stiffness = sim.stiffness.y;
    float keep = 1.0 - sim.stiffness.z;
    float margin = sim.stiffness.w;
    uint local_iterations = sim.iterations.x;
    uint length_iterations = sim.iterations.y;
    float time = step.wind.w;
    float phase = fract(0.7 * time + fract(float(g) * 0.618034));
    vec3 wind = step.wind.xyz * (1.0 + 0.5 * sin(TAU * phase));
    [[unroll]] for (uint i = 0u; i < n; ++i) {
        vec4 p = position_at(base + i);
        vec4 q = previous_at(base + i);
        vec4 r = rest_at(base + i);
        P[i] = p.xyz;
        W[i] = p.w;
        Q[i] = q.xyz;
        R[i] = r.xyz;
        L[i] = r.w;
    }
    uint substeps = max(sim.counts.z, 1u);
    for (uint sub = 0u; sub < substeps; ++sub) {
        Pose pose = pose_at(float(sub + 1u) / float(substeps));
        [[unroll]] for (uint j = 0u; j < SPHERES; ++j) {
            vec4 s = sim.spheres[j];
            S[j] = vec4(apply(pose, s.xyz), s.w > 0.0 ? s.w + margin : 0.0);
        }
        // Verlet integration; attached vertices follow the head.
        [[unroll]] for (uint i = 0u; i < n; ++i) {
            vec3 cur = P[i];
            vec3 next;
            if (i < pinned) {
                next = apply(pose, R[i]);
            } else {
                vec3 t = safe_normalize(cur - P[i - 1u]);
                vec3 a = gravity + (wind - t * dot(t, wind));
                next = cur + (cur - Q[i]) * keep + a * (dt * dt);
            }
            Q[i] = cur;
            P[i] = next;
        }
        // Global shape.
        [[unroll]] for (uint i = pinned; i < n; ++i) {
            vec3 target = apply(pose, R[i]);
            P[i] = P[i] + (target - P[i]) * global_stiffness;
        }
        // Local shape.
        for (uint it = 0u; it < local_iterations; ++it) {
            vec4 frame = pose.rotation;
            [[unroll]] for (uint i = 0u; i < n - 1u; ++i) {
                vec3 e = quat_rotate(frame, R[i + 1u] - R[i]);
                vec3 a = P[i];
                vec3 b = P[i + 1u];
                if (i + 1u >= pinned) {
                    vec3 d = (a + e - b) * local_stiffness;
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
        for (uint it = 0u; it < length_iterations; ++it) {
            [[unroll]] for (uint i = pinned - 1u; i < n - 1u; ++i) {
                vec3 a = P[i];
                vec3 b = P[i + 1u];
                vec3 d = b - a;
                float len = length(d);
                vec3 c = len > 1e-20 ? d * (1.0 - L[i] / len) : vec3(0.0);
                if (i >= pinned) {
                    P[i] = a + c * 0.5;
                    P[i + 1u] = b - c * 0.5;
                } else {
                    P[i + 1u] = b - c;
                }
            }
        }
        // Exact lengths from the root, out of the head. NIR does not unroll a loop that holds
        // another (the collision's), and one indexed access moves a whole private array out of
        // registers (every access to it a per-lane gather or scatter: ~3x the step's cost on
        // lavapipe). So the indices stay constant by running the free vertices through a queue:
        // each pass collides the vertex at the front with its edge length, shifts the rest
        // forward and appends the result; after n - pinned passes the order is back.
        // n >= 2 (GuideSet resamples to at least 2 points); with every vertex attached the
        // loop does not run and `front` only keeps the indices in range.
        uint front = min(pinned, n - 1u);
        vec3 a = P[front - 1u];
        for (uint i = pinned; i < n; ++i) {
            float len = L[front - 1u];
            vec3 b = collide(a, a + safe_normalize(P[front] - a) * len, len);
            [[unroll]] for (uint j = front; j < n - 1u; ++j) {
                P[j] = P[j + 1u];
            }
            P[n - 1u] = b;
            [[unroll]] for (uint j = front - 1u; j < n - 2u; ++j) {
                L[j] = L[j + 1u];
            }
            L[n - 2u] = len;
            a = b;
        }
    }
    [[unroll]] for (uint i = 0u; i < n; ++i) {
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
        [[unroll]] for (uint i = 0u; i < m; ++i) {
            rhs[i] = 6.0 * P[i + 1u];
            diag[i] = 4.0;
        }
        rhs[0] -= P[0];
        rhs[m - 1u] -= P[n - 1u];
        [[unroll]] for (uint i = 1u; i < m; ++i) {
            float w = 1.0 / diag[i - 1u];
            diag[i] -= w;
            rhs[i] -= w * rhs[i - 1u];
        }
        c[m] = rhs[m - 1u] / diag[m - 1u];
        [[unroll]] for (uint k = 1u; k < m; ++k) {
            uint i = m - k;
            c[i] = (rhs[i - 1u] - c[i + 1u]) / diag[i - 1u];
        }
    }
    [[unroll]] for (uint i = 0u; i < n; ++i) {
        control_points[out_base + i + 1u] = vec4(c[i], W[i]);
    }
    control_points[out_base] = vec4(2.0 * c[0] - c[1], W[0]);
    control_points[out_base + n + 1u] = vec4(2.0 * c[n - 1u] - c[n - 2u], W[n - 1u]);
    // Per control point, the rotation its follow strands' offsets turn by.
    vec4 frame = pose.rotation;
    frames[out_base] = frame;
    frames[out_base + 1u] = frame;
    [[unroll]] for (uint i = 0u; i < n - 1u; ++i) {
        vec3 e = quat_rotate(frame, R[i + 1u] - R[i]);
        vec3 edge = P[i + 1u] - P[i];
        frame = normalize(quat_mul(rotation_between(e, edge), frame));
        frames[out_base + i + 2u] = frame;
    }
    frames[out_base + n + 1u] = frame;
}
