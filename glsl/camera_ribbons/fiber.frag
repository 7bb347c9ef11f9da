#version 450
// Per-pixel shading's fiber of a ribbon from camera_ribbons/expand_fiber.geom (common/fiber.glsl):
// the segment's tangent and seed as the geometry shader encoded them, the interpolated color and
// opacity, and the fragment's depth (a ribbon is a surface: its point is under the pixel's
// center).
#include "fiber.glsl"

layout(location = 0) flat in uvec2 fiber;  // x: the octahedral tangent, y: the seed
layout(location = 1) in vec4 color;

layout(location = 0) out uvec4 out_fiber;
layout(location = 1) out uvec2 out_fiber_point;

void main() {
    out_fiber = uvec4(fiber.x, packHalf2x16(color.rg), packHalf2x16(vec2(color.b, color.a)), fiber.y);
    out_fiber_point = fiber_point_encode(gl_FragCoord.z, vec2(0.0));
}
