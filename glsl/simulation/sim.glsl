// Bindings of the guide simulation (`glsl/simulation/step.comp`), mirrored by `render::sim_pass`.
#ifndef SIM_GLSL
#define SIM_GLSL

const uint MAX_SPHERES = 8u;

layout(set = 0, binding = 0, std140) uniform Sim {
    vec4 gravity;     // xyz: scene units / s^2, w: seconds per substep
    vec4 stiffness;   // x: global shape, y: local shape, z: damping per substep, w: collision margin (scene units)
    uvec4 counts;     // x: guides, y: points per guide, z: substeps per step, w: attached vertices
    uvec4 iterations; // x: local shape, y: edge length, z: collision spheres (simulation/step.comp: the SPHERES constant), w: unused
    vec4 spheres[MAX_SPHERES];  // rest frame: xyz centre, w radius (scene units)
} sim;

// Per step: the head's pose at the step's start and end (rotation xyzw, translation xyz0) and
// the wind (xyz acceleration, w: seconds since the start).
layout(push_constant) uniform Step {
    vec4 from_rotation;
    vec4 from_translation;
    vec4 to_rotation;
    vec4 to_translation;
    vec4 wind;
} step;

// Per guide vertex: xyz position, w fiber diameter.
layout(set = 0, binding = 1, std430) buffer Positions { vec4 positions[]; };
// Positions one substep ago.
layout(set = 0, binding = 2, std430) buffer Previous { vec4 previous[]; };
// Rest pose in the head's rest frame; w: rest length of the edge to the next vertex.
layout(set = 0, binding = 3, std430) readonly buffer Rest { vec4 rest[]; };
// Out: padded interpolating control points (points + 2 per guide, w: diameter), what the hair
// passes read as `control_points`, and per control point the rotation from the rest pose.
layout(set = 0, binding = 4, std430) writeonly buffer Controls { vec4 control_points[]; };
layout(set = 0, binding = 5, std430) writeonly buffer Frames { vec4 frames[]; };
// Read-only texel views of bindings 1-3 (`render::sim_pass`: a CPU driver fetches a texel
// with one 16-byte load per lane, a storage buffer component by component).
layout(set = 0, binding = 6) uniform samplerBuffer position_texels;
layout(set = 0, binding = 7) uniform samplerBuffer previous_texels;
layout(set = 0, binding = 8) uniform samplerBuffer rest_texels;
#include "texel_reads.glsl"

#endif
