#version 450
// Text overlay: an 8x8 bitmap glyph (or a solid box), alpha-blended over the frame.

// Two words per glyph: rows 0-3 then rows 4-7, row r in byte (r % 4); bit 7 is the leftmost
// pixel. Filled from `FONT` in src/render/overlay_pass.rs.
layout(std430, set = 0, binding = 0) readonly buffer Font {
    uint rows[];
};

layout(location = 0) in vec2 uv;
layout(location = 1) flat in uint glyph;
layout(location = 2) flat in vec4 color;

layout(location = 0) out vec4 out_color;

const uint SOLID = 0xffffffffu;

void main() {
    if (glyph != SOLID) {
        uvec2 cell = min(uvec2(uv * 8.0), uvec2(7u));
        uint word = rows[glyph * 2u + cell.y / 4u];
        uint bits = (word >> ((cell.y % 4u) * 8u)) & 0xffu;
        if (((bits >> (7u - cell.x)) & 1u) == 0u) {
            discard;
        }
    }
    out_color = color;
}
