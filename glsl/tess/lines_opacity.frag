#version 450
// vkhair: keep-interface
// The deep-opacity pass of the tessellated lines (`tess/lines.tese`): declares every
// output of that stage as an input, unread, and build.rs keeps the unread inputs in the SPIR-V
// (it compiles files with the `keep-interface` marker unoptimized), so no output goes
// unconsumed: on devices without maintenance4 (Vulkan 1.1/1.2) that is a validation warning.
#include "opacity.glsl"

layout(location = 0) in vec3 world_pos;
layout(location = 1) in vec3 tangent;
layout(location = 2) in vec4 color;
layout(location = 3) flat in uint seed;
layout(location = 4) in float past_end;

void main() {
    write_opacity();
}
