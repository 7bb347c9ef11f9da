// Per-frame uniforms, mirrored by `render::frame::FrameUniforms` (std140; sizes tested in Rust).
#ifndef FRAME_GLSL
#define FRAME_GLSL

layout(set = 0, binding = 0, std140) uniform Frame {
    mat4 view;
    mat4 proj;
    mat4 view_proj;
    vec4 camera_pos;   // xyz: world-space eye
    vec4 light_pos;    // xyz: world-space point light, w: intensity
    vec4 light_color;  // rgb: light color, a: ambient fraction
    vec4 viewport;     // width, height, 1/width, 1/height (pixels)
    vec4 time;         // x: seconds
} frame;

#endif
