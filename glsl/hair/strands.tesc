#version 450
// Single-strand patches: 4 control points of one guide.
layout(vertices = 4) out;
#include "tess_control.glsl"
