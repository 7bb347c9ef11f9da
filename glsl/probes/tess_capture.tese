#version 450
// Capture variant of tess/ribbons.tese for the tests: evaluates exactly the same follow-strand
// vertex and stores it, so GPU output can be compared with the CPU reference in
// `src/hair/follow.rs`. Slot: (patch * 64 + line in patch) * (segments + 1) + vertex.
#include "frame.glsl"
#include "../tess/eval.glsl"

layout(set = 2, binding = 0, std430) writeonly buffer Capture { vec4 captured[]; };

void main() {
    StrandVertex v = evaluate_strand_vertex();
    uvec4 p = patch_at(patch_index);
    uint line_in_patch = uint(round(gl_TessCoord.y * gl_TessLevelOuter[0]));
    uint vertex = uint(round(gl_TessCoord.x * gl_TessLevelOuter[1]));
    uint slot = (patch_index * 64u + line_in_patch) * (hair.counts.y + 1u) + vertex;
    captured[2u * slot] = vec4(v.position, v.s);
    captured[2u * slot + 1u] = vec4(uintBitsToFloat(v.line), v.keep, v.thickness, 1.0);
    gl_Position = frame.view_proj * vec4(v.position, 1.0);
}
