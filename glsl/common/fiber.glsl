// The fiber a hair fragment shows, as the draws of per-pixel shading write it instead of its
// shaded color (render::pixel_shading): the nearest fragment of each pixel keeps it, and
// pixel_shading/resolve.frag shades it once. 128 bits (an R32G32B32A32_UINT texel):
// - x: the unit tangent toward the tip, octahedron-encoded (Cigolle et al. 2014) as two
//   16-bit snorms, about 0.003 degrees;
// - y, z: the fiber color (linear rgb) and the fragment's opacity, half floats;
// - w: the strand's seed (common/hash.glsl), all 32 bits, as the per-fragment shading reads it.
// The position is not stored but recovered from a second target (R32G32_UINT, the fiber's
// point): x the bits of the fragment's window depth (the far plane's 1.0 where no hair is), y
// where the fiber's point lies from the pixel's center, pixels, as two 16-bit snorms over
// +-FIBER_OFFSET_RANGE. A ribbon is a surface, so its point is under the center (0, 0); a
// line's is the line's point the fragment interpolates, up to half a pixel across it.
#ifndef FIBER_GLSL
#define FIBER_GLSL

const float FIBER_OFFSET_RANGE = 2.0;

struct Fiber {
    vec3 tangent;
    vec3 color;
    float alpha;
    uint seed;
};

vec2 sign_not_zero(vec2 v) {
    return vec2(v.x >= 0.0 ? 1.0 : -1.0, v.y >= 0.0 ? 1.0 : -1.0);
}

// A unit vector as a point of the octahedron unfolded onto [-1, 1]^2.
vec2 oct_encode(vec3 n) {
    vec2 p = n.xy / (abs(n.x) + abs(n.y) + abs(n.z));
    return n.z >= 0.0 ? p : (1.0 - abs(p.yx)) * sign_not_zero(p);
}

vec3 oct_decode(vec2 p) {
    vec3 n = vec3(p, 1.0 - abs(p.x) - abs(p.y));
    if (n.z < 0.0) {
        n.xy = (1.0 - abs(n.yx)) * sign_not_zero(n.xy);
    }
    return normalize(n);
}

// `tangent` need not be unit length; a degenerate one becomes the shading's fallback (0, -1, 0).
uvec4 fiber_encode(vec3 tangent, vec3 color, float alpha, uint seed) {
    float len = length(tangent);
    vec3 t = len > 1e-20 ? tangent / len : vec3(0.0, -1.0, 0.0);
    return uvec4(
        packSnorm2x16(oct_encode(t)),
        packHalf2x16(color.rg),
        packHalf2x16(vec2(color.b, alpha)),
        seed);
}

// The fiber's point: window depth and offset from the pixel's center (pixels).
uvec2 fiber_point_encode(float depth, vec2 offset) {
    return uvec2(floatBitsToUint(depth), packSnorm2x16(offset / FIBER_OFFSET_RANGE));
}

float fiber_point_depth(uvec2 texel) {
    return uintBitsToFloat(texel.x);
}

vec2 fiber_point_offset(uvec2 texel) {
    return unpackSnorm2x16(texel.y) * FIBER_OFFSET_RANGE;
}

Fiber fiber_decode(uvec4 texel) {
    vec2 rg = unpackHalf2x16(texel.y);
    vec2 ba = unpackHalf2x16(texel.z);
    return Fiber(oct_decode(unpackSnorm2x16(texel.x)), vec3(rg, ba.x), ba.y, texel.w);
}

#endif
