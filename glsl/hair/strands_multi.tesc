#version 450
// Multi-strand patches: 4 control points of each of a growth-mesh triangle's 3 guides.
layout(vertices = 12) out;
#include "tess_control.glsl"
