#version 450
// The raster technique's light pass: the strands' nearest depth per pixel of the hair depth
// map (raster/rasterize.glsl), copied into the map by render::raster_depth_pass.
#define RASTER_DEPTH_ONLY
#include "rasterize.glsl"

void main() {
    rasterize_strands();
}
