#version 450
// The ribbons of camera_ribbons/expand.geom without fragment data, for depth-only passes (the light's shadow
// map): camera_ribbons/expand.glsl.
#define RIBBON_DEPTH_ONLY
#include "expand.glsl"
