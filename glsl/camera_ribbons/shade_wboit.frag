#version 450
// Hair ribbons (and generated strands shaded per fragment) into the WBOIT targets.
#define HAIR_WBOIT
#include "shade_frag.glsl"
