#version 450
// vkhair: keep-interface
// The deep-opacity pass of the ribbons (`camera_ribbons/expand.geom`): declares every output of those stages as an input,
// unread, and build.rs keeps the unread inputs in the SPIR-V (it compiles files with the
// `keep-interface` marker unoptimized), so no output goes unconsumed: on devices without
// maintenance4 (Vulkan 1.1/1.2) an unconsumed output is a validation warning.
#include "opacity.glsl"

layout(location = 0) in vec3 world_pos;
layout(location = 1) in vec3 tangent;
layout(location = 3) in vec4 color;
layout(location = 4) flat in uint seed;
layout(location = 5) noperspective in vec3 coverage_px;

void main() {
    write_opacity();
}
