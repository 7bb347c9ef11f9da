// Bindings of the hair passes (descriptor set 1), mirrored by `render::hair_data`.
#ifndef HAIR_GLSL
#define HAIR_GLSL

layout(set = 1, binding = 0, std140) uniform Hair {
    vec4 follow;    // x: disc radius (scene units), y: tip spread, z: length jitter, w: width scale
    vec4 ribbon;    // x: minimum ribbon width (pixels), y: color jitter, z: opacity, w: taper (0..1)
    uvec4 counts;   // x: points per guide, y: segments per patch, z, w: unused
    vec4 lod;       // x: 1 = distance LOD, y: full-detail distance, z: minimum fraction, w: 1 = frustum culling
} hair;

// Padded guide control points: points_per_guide + 2 per guide; xyz position, w fiber diameter.
layout(set = 1, binding = 1, std430) readonly buffer ControlPoints { vec4 control_points[]; };
// One entry per patch: x owner (guide or triangle), y segment, z first line id, w line count.
layout(set = 1, binding = 2, std430) readonly buffer Patches { uvec4 patches[]; };
// Per guide: [2g] growth-mesh normal, [2g + 1] linear RGB color.
layout(set = 1, binding = 3, std430) readonly buffer Guides { vec4 guide_data[]; };
// Growth-mesh triangles: xyz guide indices.
layout(set = 1, binding = 4, std430) readonly buffer Triangles { uvec4 triangles[]; };
// Per guide, two uvec4: up to 7 triangles around its root, the count in the 8th slot.
layout(set = 1, binding = 5, std430) readonly buffer Fans { uvec4 fans[]; };

#endif
