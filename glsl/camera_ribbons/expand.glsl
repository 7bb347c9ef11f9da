// Camera-facing ribbons (thesis chapter 5): each strand segment becomes a 4-vertex triangle
// strip whose width is the fiber diameter, at least `hair.ribbon.x` pixels wide. Ribbons
// narrower than that are widened and made proportionally transparent, keeping the covered area,
// down to the opacity `hair.coverage.x` (1: pixel-wide opaque lines, as brute force draws).
// With analytic coverage on (the transparency modes), ribbons are their true width plus a
// pixel's footprint wide and the fragment shader turns the distance across into coverage
// (common/coverage.glsl). Body of camera_ribbons/expand.geom, camera_ribbons/expand_depth.geom
// (RIBBON_DEPTH_ONLY: the same ribbons with no fragment data, for the light's depth pass; every
// output slot costs) and camera_ribbons/expand_fiber.geom (RIBBON_FIBER: per-pixel shading's
// fiber data only, common/fiber.glsl).
#include "frame.glsl"
#include "hair.glsl"
#include "coverage.glsl"

layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;

#define RIBBON_POINTS_IN
#include "points.glsl"

#if defined(RIBBON_FIBER)
#include "fiber.glsl"
// x: the segment's tangent (octahedral, common/fiber.glsl), y: the strand's seed.
layout(location = 0) flat out uvec2 out_fiber;
layout(location = 1) out vec4 out_color;
#elif !defined(RIBBON_DEPTH_ONLY)
layout(location = 0) out vec3 out_world_pos;
layout(location = 1) out vec3 out_tangent;
layout(location = 3) out vec4 out_color;
layout(location = 4) flat out uint out_seed;
// Across distance from the centerline, true width, pixel footprint (pixels; coverage only).
layout(location = 5) noperspective out vec3 out_coverage;
#endif

void emit_pair(vec3 p, float diameter, float s, vec3 tangent, vec3 rgb) {
    vec3 to_eye = frame.camera_pos.xyz - p;
    vec3 side = cross(tangent, to_eye);
    float len = length(side);
    // Viewing straight along the strand: any side vector perpendicular to it will do.
    side = len > 1e-8 ? side / len : normalize(cross(tangent, abs(tangent.y) < 0.9 ? vec3(0, 1, 0) : vec3(1, 0, 0)));
    // World size of one pixel at this depth.
    float pixel = pixel_world_size((frame.view_proj * vec4(p, 1.0)).w);
    // Root-to-tip taper on top of the fiber's own diameter: s = 0 keeps it, s = 1 narrows it by
    // the taper fraction.
    float width = diameter * hair.follow.w * (1.0 - hair.ribbon.w * clamp(s, 0.0, 1.0));
    float alpha = hair.ribbon.z;
    vec3 coverage = vec3(0.0, 2.0, 1.0);  // full coverage for a fragment shader that reads it
    if (coverage_on()) {
        float w_px = width / pixel;
        float f = pixel_footprint(screen_direction(p, side));
        coverage = vec3(0.5 * (w_px + f), w_px, f);
        width = (w_px + f) * pixel;
    } else {
        float min_width = hair.ribbon.x * pixel;
        alpha *= clamp(width / max(min_width, 1e-12), hair.coverage.x, 1.0);
        width = max(width, min_width);
    }
    for (int k = 0; k < 2; ++k) {
        float across = k == 0 ? -0.5 : 0.5;
        vec3 q = p + side * across * width;
#if defined(RIBBON_FIBER)
        out_fiber = uvec2(packSnorm2x16(oct_encode(tangent)), ribbon_strand[0].x);
        out_color = vec4(rgb, alpha);
#elif !defined(RIBBON_DEPTH_ONLY)
        out_world_pos = q;
        out_tangent = tangent;
        out_color = vec4(rgb, alpha);
        out_seed = ribbon_strand[0].x;
        out_coverage = vec3(2.0 * across * coverage.x, coverage.yz);
#endif
        gl_Position = frame.view_proj * vec4(q, 1.0);
        EmitVertex();
    }
}

void main() {
    float s0 = ribbon_point[0].a;
    float s1 = ribbon_point[1].a;
    float end = uintBitsToFloat(ribbon_strand[0].y);
    if (s0 >= end) {
        return;  // past this strand's (jittered) length
    }
    vec3 p0 = gl_in[0].gl_Position.xyz;
    vec3 p1 = gl_in[1].gl_Position.xyz;
    float d0 = gl_in[0].gl_Position.w;
    float d1 = gl_in[1].gl_Position.w;
    if (s1 > end) {
        float f = (end - s0) / max(s1 - s0, 1e-12);
        p1 = mix(p0, p1, f);
        d1 = mix(d0, d1, f);
        s1 = end;
    }
    vec3 seg = p1 - p0;
    float len = length(seg);
    if (len < 1e-12) {
        return;
    }
    vec3 tangent = seg / len;
    emit_pair(p0, d0, s0, tangent, ribbon_point[0].rgb);
    emit_pair(p1, d1, s1, tangent, ribbon_point[1].rgb);
    EndPrimitive();
}
