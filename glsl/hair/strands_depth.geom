#version 450
// The ribbons of strands.geom without fragment data, for depth-only passes (the light's shadow
// map): hair/ribbons_geom.glsl.
#define RIBBON_DEPTH_ONLY
#include "ribbons_geom.glsl"
