#version 450
// vkhair: keep-interface (coverage_px is read by the WBOIT variant only)
// Hair ribbons (and generated strands shaded per fragment), straight alpha: camera_ribbons/shade_frag.glsl.
#include "shade_frag.glsl"
