#version 450
// vkhair: keep-interface (coverage_px is read by the WBOIT variant only)
// Hair ribbons (and generated strands shaded per fragment), straight alpha: strands_frag.glsl.
#include "strands_frag.glsl"
