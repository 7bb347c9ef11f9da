#version 450
// Guide strands as they are (thesis chapter 5), fed to the same ribbon geometry shader as the
// tessellated strands.
#include "frame.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in float in_thickness;
layout(location = 2) in float in_s;
layout(location = 3) in vec4 in_color;

layout(location = 0) out vec3 world_pos;
layout(location = 1) out float thickness;
layout(location = 2) out float strand_s;
layout(location = 3) out float keep;
layout(location = 4) out vec3 color;
layout(location = 5) flat out uint seed;

void main() {
    world_pos = in_position;
    thickness = in_thickness;
    strand_s = in_s;
    keep = 2.0;  // never cut
    color = in_color.rgb;
    seed = uint(gl_VertexIndex);
    gl_Position = frame.view_proj * vec4(in_position, 1.0);
}
