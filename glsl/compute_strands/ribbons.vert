#version 450
// Generated follow strands as camera-facing ribbons expanded in the vertex shader (the
// `ribbons` technique; vertex pulling as TressFX does, no geometry shader). Index 2j + side is
// the left (0) or right (1) edge at strand vertex j; triangle strips, one per strand. The width
// rule is camera_ribbons/expand.geom's: the fiber diameter, at least `hair.ribbon.x` pixels, a narrower
// ribbon fading to no less than `hair.coverage.x` opacity. Colors shaded per vertex when `lit`.
// With analytic coverage on, the width rule is coverage.glsl's (true width plus a pixel's
// footprint, the coverage computed per fragment).
#include "frame.glsl"
#include "vertex_reads.glsl"
#include "coverage.glsl"

layout(location = 0) out vec3 world_pos;
layout(location = 1) out vec3 tangent;
layout(location = 3) out vec4 color;
layout(location = 4) flat out uint seed;
layout(location = 5) noperspective out vec3 coverage_px;

void main() {
    uint index = uint(gl_VertexIndex);
    float side = float(index & 1u);
    GeneratedVertex v = generated_vertex(index >> 1u);
    vec3 rgb = strand_layout.lit != 0u ? lit_color(index >> 1u) : v.color;
    vec3 across = cross(v.tangent, frame.camera_pos.xyz - v.position);
    float len = length(across);
    // Viewing straight along the strand: any vector perpendicular to it will do.
    across = len > 1e-8 ? across / len : normalize(cross(v.tangent, abs(v.tangent.y) < 0.9 ? vec3(0, 1, 0) : vec3(1, 0, 0)));
    float pixel = pixel_world_size((frame.view_proj * vec4(v.position, 1.0)).w);
    float width = v.diameter * hair.follow.w * strand_layout.width_scale * (1.0 - hair.ribbon.w * v.s);
    float alpha = hair.ribbon.z * v.opacity;
    coverage_px = vec3(0.0, 2.0, 1.0);
    if (coverage_on()) {
        float w_px = width / pixel;
        float f = pixel_footprint(screen_direction(v.position, across));
        coverage_px = vec3((2.0 * side - 1.0) * 0.5 * (w_px + f), w_px, f);
        width = (w_px + f) * pixel;
    } else {
        float min_width = hair.ribbon.x * pixel;
        alpha *= clamp(width / max(min_width, 1e-12), hair.coverage.x, 1.0);
        width = max(width, min_width);
    }
    vec3 q = v.position + across * (side - 0.5) * width;
    world_pos = q;
    tangent = v.tangent;
    color = vec4(rgb, alpha);
    seed = v.seed;
    gl_Position = frame.view_proj * vec4(q, 1.0);
}
