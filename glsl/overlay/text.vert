#version 450
// Text overlay: one instanced quad per glyph or panel background, positioned in pixels (origin
// top-left, y down, which is also Vulkan's NDC y direction). Layout: `Quad` in
// src/render/overlay_pass.rs (std430, 32 bytes).

struct Quad {
    vec2 pos;    // top-left corner, pixels
    vec2 size;   // pixels
    uint glyph;  // index into the font (character - 32), or 0xffffffff for a solid box
    uint color;  // RGBA8 (r in the low byte), linear
    uint pad0;
    uint pad1;
};

layout(std430, set = 0, binding = 1) readonly buffer Quads {
    Quad quads[];
};

layout(push_constant) uniform Push {
    vec2 inv_viewport;  // 1 / width, 1 / height of the target, 1/pixels
} pc;

layout(location = 0) out vec2 uv;            // 0..1 across the quad
layout(location = 1) flat out uint glyph;
layout(location = 2) flat out vec4 color;

// Two triangles covering the unit square.
const vec2 CORNERS[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(0, 1), vec2(1, 0), vec2(1, 1));

void main() {
    Quad q = quads[gl_InstanceIndex];
    vec2 corner = CORNERS[gl_VertexIndex];
    vec2 pixel = q.pos + corner * q.size;
    gl_Position = vec4(pixel * pc.inv_viewport * 2.0 - 1.0, 0.0, 1.0);
    uv = corner;
    glyph = q.glyph;
    color = unpackUnorm4x8(q.color);
}
