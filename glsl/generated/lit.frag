#version 450
// vkhair: keep-interface
// Hair shaded per vertex, straight alpha: generated/lit_frag.glsl.
#include "lit_frag.glsl"
