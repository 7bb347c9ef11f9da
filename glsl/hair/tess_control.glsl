// Shared body of strands.tesc and strands_multi.tesc: pass the control points through, and set
// the isoline counts: outer[0] = follow strands in this patch, outer[1] = segments per patch.
// Dynamic LOD (thesis chapter 9) thins strands and segments with the distance of the patch's
// owner root, so every patch of a strand agrees; frustum culling drops patches whose control
// points (grown by the follow-strand spread) lie outside one clip plane. Mirrored on the CPU by
// `render::tess_pass::lod_levels`.
#include "frame.glsl"
#include "hair.glsl"

layout(location = 0) in vec4 control[];
layout(location = 1) flat in uint patch_id[];
layout(location = 0) out vec4 control_out[];
layout(location = 1) patch out uint patch_index;

// True when every control point lies more than `margin` outside one frustum plane
// (planes from the rows of view_proj, Gribb & Hartmann 2001; Vulkan depth in [0, w]).
bool outside_frustum(float margin) {
    mat4 m = transpose(frame.view_proj);
    vec4 planes[6] = vec4[6](m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[2], m[3] - m[2]);
    for (int k = 0; k < 6; ++k) {
        vec4 plane = planes[k] / length(planes[k].xyz);
        bool all_out = true;
        for (int i = 0; i < gl_PatchVerticesIn; ++i) {
            all_out = all_out && dot(plane.xyz, control[i].xyz) + plane.w < -margin;
        }
        if (all_out) {
            return true;
        }
    }
    return false;
}

void main() {
    control_out[gl_InvocationID] = control[gl_InvocationID];
    if (gl_InvocationID == 0) {
        patch_index = patch_id[0];
        uvec4 p = patch_at(patch_id[0]);
        float lines = float(p.w);
        float segments = float(hair.counts.y);
        // The patch's owner: its guide, or the first corner of its growth-mesh triangle.
        uvec4 tri = gl_PatchVerticesIn == 4 ? uvec4(p.x) : triangle_at(p.x);
        uint owner_guide = tri.x;
        if (hair.lod.x > 0.5) {
            vec3 root = control_point_at(owner_guide * (hair.counts.x + 2u) + 1u).xyz;
            float f = clamp(hair.lod.y / max(distance(frame.camera_pos.xyz, root), 1e-6), hair.lod.z, 1.0);
            lines = max(1.0, ceil(lines * f));
            segments = max(1.0, round(segments * f));
        }
        // How far this owner's follow strands and ribbons reach beyond its guide (computed on
        // the CPU from the stored offsets or the disc and tip spread).
        float margin = guide_data_at(2u * owner_guide).w;
        if (gl_PatchVerticesIn != 4) {
            margin = max(margin, max(guide_data_at(2u * tri.y).w, guide_data_at(2u * tri.z).w));
        }
        if (hair.lod.w > 0.5 && outside_frustum(margin)) {
            lines = 0.0;  // an outer level of 0 discards the patch
        }
        gl_TessLevelOuter[0] = lines;
        gl_TessLevelOuter[1] = segments;
    }
}
