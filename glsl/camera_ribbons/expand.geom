#version 450
// Camera-facing ribbons of the guide and tessellated strands: camera_ribbons/expand.glsl.
#include "expand.glsl"
