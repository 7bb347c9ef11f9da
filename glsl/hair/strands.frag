#version 450
// Hair ribbons (and generated strands shaded per fragment), straight alpha: strands_frag.glsl.
#include "strands_frag.glsl"
