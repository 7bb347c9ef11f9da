// Bindings of the hair passes (descriptor set 1), mirrored by `render::hair_data`.
#ifndef HAIR_GLSL
#define HAIR_GLSL

layout(set = 1, binding = 0, std140) uniform Hair {
    vec4 follow;    // x: disc radius (scene units; < 0: each guide's own), y: tip spread, z: length jitter, w: width scale
    vec4 ribbon;    // x: minimum ribbon width (pixels), y: color jitter, z: opacity, w: taper (0..1)
    uvec4 counts;   // x: points per guide, y: isoline segments of a full patch, z: FOLLOW_* kind of the patch table,
                    // w: guide segments per patch (render::patch_shape::PatchShape; compute_strands/strands.comp: 1)
    vec4 lod;       // x: 1 = distance LOD, y: full-detail distance, z: minimum fraction, w: 1 = frustum culling
    vec4 coverage;  // x: least opacity of a ribbon widened to the minimum width
} hair;

// Padded guide control points: points_per_guide + 2 per guide; xyz position, w fiber diameter.
layout(set = 1, binding = 1, std430) readonly buffer ControlPoints { vec4 control_points[]; };
// One entry per patch: x owner (guide or triangle), y first guide segment, z first line id,
// w line count.
layout(set = 1, binding = 2, std430) readonly buffer Patches { uvec4 patches[]; };
// Per guide: [2g] growth-mesh normal and (w) culling margin, [2g + 1] linear RGB color and (w)
// single-strand disc radius, scene units.
layout(set = 1, binding = 3, std430) readonly buffer Guides { vec4 guide_data[]; };
// Growth-mesh triangles: xyz guide indices.
layout(set = 1, binding = 4, std430) readonly buffer Triangles { uvec4 triangles[]; };
// Per guide, two uvec4: up to 7 triangles around its root, the count in the 8th slot.
layout(set = 1, binding = 5, std430) readonly buffer Fans { uvec4 fans[]; };
// The groom interpolation's strands: per strand, points per guide + 2 control points, each the
// half-float offset (x, y), (z, fiber diameter) from its guide's control point.
layout(set = 1, binding = 6, std430) readonly buffer FollowOffsets { uvec2 follow_offsets[]; };
// Per strand: packUnorm4x8 of its linear RGB and opacity.
layout(set = 1, binding = 7, std430) readonly buffer FollowColors { uint follow_colors[]; };
// Per guide control point: the rotation (quaternion xyzw) from the rest pose that its follow
// strands' offsets turn by; identity unless the guides are simulated (`glsl/simulation/step.comp`).
layout(set = 1, binding = 8, std430) readonly buffer GuideFrames { vec4 guide_frames[]; };

// Texel views of the buffers read per vertex (render::hair_data::HairBindings; see
// texel_reads.glsl), read through them where HairBindings::texel_constant says so.
#include "texel_reads.glsl"
layout(set = 1, binding = 9) uniform samplerBuffer control_point_texels;
layout(set = 1, binding = 10) uniform usamplerBuffer patch_texels;
layout(set = 1, binding = 11) uniform usamplerBuffer follow_offset_texels;
layout(set = 1, binding = 12) uniform samplerBuffer guide_frame_texels;
layout(set = 1, binding = 13) uniform usamplerBuffer follow_color_texels;
layout(set = 1, binding = 14) uniform samplerBuffer guide_data_texels;
layout(set = 1, binding = 15) uniform usamplerBuffer triangle_texels;
layout(set = 1, binding = 16) uniform usamplerBuffer fan_texels;
layout(constant_id = 14) const bool SPEC_HAIR_TEXELS = false;

TEXEL_READ(vec4, control_point_at, SPEC_HAIR_TEXELS, control_point_texels, control_points, xyzw)
TEXEL_READ(uvec4, patch_at, SPEC_HAIR_TEXELS, patch_texels, patches, xyzw)
TEXEL_READ(uvec2, follow_offset_at, SPEC_HAIR_TEXELS, follow_offset_texels, follow_offsets, xy)
TEXEL_READ(vec4, guide_frame_at, SPEC_HAIR_TEXELS, guide_frame_texels, guide_frames, xyzw)
TEXEL_READ(vec4, guide_data_at, SPEC_HAIR_TEXELS, guide_data_texels, guide_data, xyzw)
TEXEL_READ(uvec4, triangle_at, SPEC_HAIR_TEXELS, triangle_texels, triangles, xyzw)
TEXEL_READ(uvec4, fan_at, SPEC_HAIR_TEXELS, fan_texels, fans, xyzw)
TEXEL_READ(uint, follow_color_at, SPEC_HAIR_TEXELS, follow_color_texels, follow_colors, x)

// Hair::counts.z, mirrored by `render::tess_pass::FollowKind`.
const uint FOLLOW_SINGLE = 0u;
const uint FOLLOW_MULTI = 1u;
const uint FOLLOW_GROOM = 2u;

#endif
