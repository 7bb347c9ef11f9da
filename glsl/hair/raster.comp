#version 450
// The raster technique's main pass: the strands' nearest depth and point per pixel
// (raster.glsl), shaded by raster_shade.comp and resolved by raster_resolve.frag.
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "raster.glsl"

void main() {
    rasterize_strands();
}
