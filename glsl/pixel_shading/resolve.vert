#version 450
// Per-pixel shading's resolve covers only the rectangle of the covered pixels
// (pixel_shading/collect.comp gathers it): two triangles over its pixel squares, none when no
// hair was drawn (it stays inverted). No outputs: the fragment shader addresses pixels by
// gl_FragCoord.
#include "frame.glsl"
#define PIXELS_READONLY
#include "pixels.glsl"

void main() {
    // Corners 0-1-2 and 2-1-3 of the rectangle, as (x, y) in {0, 1}.
    const uint corner_of[6] = uint[6](0u, 1u, 2u, 2u, 1u, 3u);
    uint corner = corner_of[gl_VertexIndex];
    if (covered_min.x > covered_max.x) {
        gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    // Pixel edges: the far ones one past the rectangle's last pixel.
    vec2 lo = vec2(covered_min);
    vec2 hi = vec2(covered_max + 1u);
    vec2 edge = vec2((corner & 1u) != 0u ? hi.x : lo.x, (corner & 2u) != 0u ? hi.y : lo.y);
    gl_Position = vec4(edge * frame.viewport.zw * 2.0 - 1.0, 0.0, 1.0);
}
