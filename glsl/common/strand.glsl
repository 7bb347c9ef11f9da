// Strand curves and follow-strand generation, mirrored by `src/hair/bspline.rs` and
// `src/hair/follow.rs` (the CPU reference the tests compare against).
#ifndef STRAND_GLSL
#define STRAND_GLSL
#include "hash.glsl"
#include "quat.glsl"

const uint MULTI_SALT = 0x80000000u;
const float TAU = 6.28318530718;

// Uniform cubic B-spline segment; control points are padded with phantoms on the CPU so the
// curve starts exactly at the root and ends at the tip.
vec3 bspline(vec3 c0, vec3 c1, vec3 c2, vec3 c3, float t) {
    float it = 1.0 - t;
    float t2 = t * t;
    float t3 = t2 * t;
    float b0 = it * it * it / 6.0;
    float b1 = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
    float b2 = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
    float b3 = t3 / 6.0;
    return c0 * b0 + c1 * b1 + c2 * b2 + c3 * b3;
}

// Derivative of `bspline` in t (the curve's direction, not normalized).
vec3 bspline_tangent(vec3 c0, vec3 c1, vec3 c2, vec3 c3, float t) {
    float it = 1.0 - t;
    float t2 = t * t;
    return 0.5 * (-it * it * c0 + (3.0 * t2 - 4.0 * t) * c1 + (-3.0 * t2 + 2.0 * t + 1.0) * c2 + t2 * c3);
}

// Identity of follow strand `line` of `owner` (a guide, or a triangle | MULTI_SALT).
uint strand_seed(uint owner, uint line) {
    return pcg_hash(pcg_hash(owner) ^ line);
}

float strand_random(uint seed, uint k) {
    return unit_float(pcg_hash(seed + k));
}

void tangent_basis(vec3 n, out vec3 b1, out vec3 b2) {
    vec3 a = abs(n.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    b1 = normalize(cross(n, a));
    b2 = cross(n, b1);
}

// Uniform point in the disc of `radius` perpendicular to `normal`.
vec3 disc_offset(uint seed, vec3 normal, float radius) {
    float r = radius * sqrt(strand_random(seed, 0u));
    float phi = TAU * strand_random(seed, 1u);
    vec3 b1, b2;
    tangent_basis(normal, b1, b2);
    return r * (cos(phi) * b1 + sin(phi) * b2);
}

// Uniform barycentric coordinates (folded unit square).
vec3 barycentric(uint seed) {
    vec2 uv = vec2(strand_random(seed, 0u), strand_random(seed, 1u));
    if (uv.x + uv.y > 1.0) {
        uv = vec2(1.0) - uv;
    }
    return vec3(1.0 - uv.x - uv.y, uv.x, uv.y);
}

// A groom follow strand's control point: its guide's control point moved by the strand's
// stored half-float offset (x, y), (z, fiber diameter), turned by the guide's frame there (the
// identity at rest, which leaves the offset exact); w is the strand's own diameter.
vec4 follow_control_point(vec4 guide_point, vec4 frame, uvec2 offset) {
    vec2 xy = unpackHalf2x16(offset.x);
    vec2 zw = unpackHalf2x16(offset.y);
    return vec4(guide_point.xyz + quat_rotate(frame, vec3(xy, zw.x)), zw.y);
}

float length_fraction(uint seed, float jitter) {
    return 1.0 - jitter * strand_random(seed, 2u);
}

#endif
