#version 450
// The raster technique's main pass: the strands' nearest depth and point per pixel
// (raster/rasterize.glsl), shaded by raster/shade.comp and resolved by raster/resolve.frag.
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "rasterize.glsl"

void main() {
    rasterize_strands();
}
