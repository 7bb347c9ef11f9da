// Analytic strand coverage: how much of a pixel a strand of its true width covers,
// so that strands thinner than a pixel become translucent instead of a pixel wide (opaque mode)
// or aliased. Used when frame.oit.y = 1 (the transparency modes); every stage may include it.
//
// Ribbons are drawn w + f pixels wide, w the strand's true width in pixels and f the pixel's
// footprint across the ribbon, |n.x| + |n.y| for the unit screen direction n across it (1 for
// an axis-aligned strand, sqrt 2 diagonally: a pixel's square seen across the strand). Every
// pixel whose footprint overlaps the strand then gets a fragment, and the fragment's coverage is
// the overlap of [d - f/2, d + f/2] with [-w/2, w/2] over f, d the pixel center's distance from
// the centerline in pixels (a box filter across the strand; exact for a straight strand that
// is long against a pixel). Lines cannot be widened: one fragment per pixel along the major
// axis, so their coverage is w / max(|t.x|, |t.y|) for the unit screen tangent t, at most 1.
#ifndef COVERAGE_GLSL
#define COVERAGE_GLSL
#include "frame.glsl"

bool coverage_on() {
    return frame.oit.y > 0.5;
}

// World size of one pixel at clip-space w (the vertical field of view; the projection flips y
// for Vulkan, so proj[1][1] < 0).
float pixel_world_size(float clip_w) {
    return 2.0 * max(clip_w, 1e-6) / (abs(frame.proj[1][1]) * frame.viewport.y);
}

// Pixels per NDC unit, x and y.
vec2 ndc_to_pixels() {
    return 0.5 * frame.viewport.xy;
}

// The unit screen-space direction of world direction `dir` at world point `p`.
vec2 screen_direction(vec3 p, vec3 dir) {
    vec4 a = frame.view_proj * vec4(p, 1.0);
    vec4 b = frame.view_proj * vec4(p + dir, 1.0);
    // The derivative of the projection at p, so `dir` may be long (no clipping behind the eye).
    vec2 d = (b.xy * a.w - a.xy * b.w) / max(a.w * a.w, 1e-12) * ndc_to_pixels();
    float len = length(d);
    return len > 1e-12 ? d / len : vec2(1.0, 0.0);
}

// The footprint of a pixel across a strand whose screen direction across is `n` (unit).
float pixel_footprint(vec2 n) {
    return abs(n.x) + abs(n.y);
}

// A line's coverage of the pixels it lights: `width` world units wide at `p`, along `tangent`.
float line_coverage(vec3 p, vec3 tangent, float width) {
    float w = width / pixel_world_size((frame.view_proj * vec4(p, 1.0)).w);
    vec2 t = screen_direction(p, tangent);
    return min(w / max(max(abs(t.x), abs(t.y)), 1e-6), 1.0);
}

// A ribbon fragment's coverage from the interpolated (d, w, f), pixels (see the header).
float ribbon_coverage(vec3 c) {
    float half_w = 0.5 * c.y;
    float half_f = 0.5 * c.z;
    float lo = max(c.x - half_f, -half_w);
    float hi = min(c.x + half_f, half_w);
    return clamp((hi - lo) / max(c.z, 1e-6), 0.0, 1.0);
}

// A ribbon fragment's opacity: the strand's `opacity`, times its coverage from the interpolated
// `coverage_px` in the transparency modes, where a fragment whose pixel misses the strand is
// discarded. Only the OIT variants (HAIR_OIT: WBOIT and k-buffer) can discard, so the
// straight-alpha variants keep their early depth test.
float ribbon_alpha(float opacity, vec3 coverage_px) {
#ifdef HAIR_OIT
    if (coverage_on()) {
        opacity *= ribbon_coverage(coverage_px);
        if (opacity <= 0.0) {
            discard;
        }
    }
#endif
    return opacity;
}

#endif
