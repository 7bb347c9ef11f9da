#version 450
// Tessellation patches of every follow kind: one input vertex (the patch id), one output.
layout(vertices = 1) out;
#include "control.glsl"
