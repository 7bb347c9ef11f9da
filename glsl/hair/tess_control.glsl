// Shared body of strands.tesc and strands_multi.tesc: pass the control points through, and set
// the isoline counts: outer[0] = follow strands in this patch, outer[1] = segments per patch.
#include "hair.glsl"

layout(location = 0) in vec4 control[];
layout(location = 1) flat in uint patch_id[];
layout(location = 0) out vec4 control_out[];
layout(location = 1) patch out uint patch_index;

void main() {
    control_out[gl_InvocationID] = control[gl_InvocationID];
    if (gl_InvocationID == 0) {
        patch_index = patch_id[0];
        gl_TessLevelOuter[0] = float(patches[patch_id[0]].w);
        gl_TessLevelOuter[1] = float(hair.counts.y);
    }
}
