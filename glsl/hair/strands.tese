#version 450
// Follow strands generated on the fly (thesis chapter 6), passed to the ribbon geometry shader.
#include "frame.glsl"
#include "strand_eval.glsl"

layout(location = 0) out vec3 world_pos;
layout(location = 1) out float thickness;
layout(location = 2) out float strand_s;
layout(location = 3) out float keep;
layout(location = 4) out vec3 color;
layout(location = 5) flat out uint seed;

void main() {
    StrandVertex v = evaluate_strand_vertex();
    world_pos = v.position;
    thickness = v.thickness;
    strand_s = v.s;
    keep = v.keep;
    color = v.color;
    seed = v.seed;
    gl_Position = frame.view_proj * vec4(v.position, 1.0);
}
