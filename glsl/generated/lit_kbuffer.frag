#version 450
// vkhair: keep-interface
// Hair shaded per vertex into the k-buffer (per-pixel lists): generated/lit_frag.glsl.
#define HAIR_KBUFFER
#include "lit_frag.glsl"
