#version 450
// Camera-facing ribbons of the guide and tessellated strands: hair/ribbons_geom.glsl.
#include "ribbons_geom.glsl"
