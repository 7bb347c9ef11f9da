#version 450
// Hair ribbons (and generated strands shaded per fragment) into the k-buffer (per-pixel lists).
#define HAIR_KBUFFER
#include "shade_frag.glsl"
