#version 450
// Guide strands as they are (thesis chapter 5), fed to the same ribbon geometry shader as the
// tessellated strands.
#include "../camera_ribbons/points.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in float in_thickness;
layout(location = 2) in float in_s;
layout(location = 3) in vec4 in_color;

void main() {
    gl_Position = vec4(in_position, in_thickness);
    ribbon_point = vec4(in_color.rgb, in_s);
    ribbon_strand = uvec2(uint(gl_VertexIndex), floatBitsToUint(2.0));  // keep 2: never cut
}
