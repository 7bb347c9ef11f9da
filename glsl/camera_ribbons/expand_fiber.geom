#version 450
// The ribbons of camera_ribbons/expand.geom with per-pixel shading's fiber data only (the
// segment's tangent and seed, the color and opacity; camera_ribbons/fiber.frag): two output
// slots instead of five, as llvmpipe copies every slot of every vertex. camera_ribbons/expand.glsl.
#define RIBBON_FIBER
#include "expand.glsl"
