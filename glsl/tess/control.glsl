// Body of tess/patch.tesc: set the isoline counts, outer[0] = follow strands in this patch,
// outer[1] = its segments (patch_segments). Dynamic LOD (thesis chapter 9) thins strands and
// segments with the distance of the patch's owner root, so every patch of a strand agrees;
// frustum culling drops patches whose guide control points (grown by the follow-strand spread)
// lie outside one clip plane. Mirrored on the CPU by `render::tess_pass::lod_levels`.
#include "frame.glsl"
#include "hair.glsl"
#include "patch_span.glsl"

layout(location = 0) flat in uint patch_id[];
layout(location = 0) patch out uint patch_index;

// True when the patch's control points on every guide of `tri` (`guides` of them) lie more than
// `margin` outside one frustum plane (planes from the rows of view_proj, Gribb & Hartmann 2001;
// Vulkan depth in [0, w]). Each control point is read once and tested against all six planes.
bool outside_frustum(uvec4 tri, uint guides, uint first, uint span, float margin) {
    mat4 m = transpose(frame.view_proj);
    vec4 planes[6] = vec4[6](m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[2], m[3] - m[2]);
    for (int k = 0; k < 6; ++k) {
        planes[k] /= length(planes[k].xyz);
    }
    bool all_out[6] = bool[6](true, true, true, true, true, true);
    for (uint j = 0u; j < guides; ++j) {
        uint base = tri[j] * (hair.counts.x + 2u) + first;
        for (uint i = 0u; i < span + 3u; ++i) {
            vec3 c = control_point_at(base + i).xyz;
            for (int k = 0; k < 6; ++k) {
                all_out[k] = all_out[k] && dot(planes[k].xyz, c) + planes[k].w < -margin;
            }
        }
    }
    return all_out[0] || all_out[1] || all_out[2] || all_out[3] || all_out[4] || all_out[5];
}

void main() {
    patch_index = patch_id[0];
    uvec4 p = patch_at(patch_id[0]);
    float lines = float(p.w);
    float segments = float(patch_segments(p.y));
    // The patch's owner: its guide, or the first corner of its growth-mesh triangle.
    bool multi = hair.counts.z == FOLLOW_MULTI;
    uvec4 tri = multi ? triangle_at(p.x) : uvec4(p.x);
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
    if (multi) {
        margin = max(margin, max(guide_data_at(2u * tri.y).w, guide_data_at(2u * tri.z).w));
    }
    if (hair.lod.w > 0.5 && outside_frustum(tri, multi ? 3u : 1u, p.y, patch_span(p.y), margin)) {
        lines = 0.0;  // an outer level of 0 discards the patch
    }
    gl_TessLevelOuter[0] = lines;
    gl_TessLevelOuter[1] = segments;
}
