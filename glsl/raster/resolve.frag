#version 450
// The `raster` technique's resolve: the nearest hair fragment raster/rasterize.comp
// kept for this pixel, as raster/shade.comp shaded it, drawn over the head with its depth, so
// the main pass's depth test against the head decides as it does for drawn lines; pixels no
// segment covered are discarded. The color was stored sRGB encoded in 8 bits (the target's own
// precision) and is decoded to the linear value the sRGB target encodes again.
#include "frame.glsl"
// Read through the texel view where it covers them: this draw runs for every pixel of the
// covered bounds (raster/resolve.vert).
#define RASTER_WORDS_READONLY
#include "words.glsl"
#include "srgb.glsl"

layout(location = 0) out vec4 out_color;

void main() {
    uvec2 px = uvec2(gl_FragCoord.xy);
    uint64_t word = raster_word(px.y * uint(frame.viewport.x) + px.x);
    if (word == RASTER_EMPTY_WORD) {
        discard;
    }
    vec4 rgba = unpackUnorm4x8(uint(word));
    gl_FragDepth = uintBitsToFloat(uint(word >> 32));
    out_color = vec4(srgb_decode(rgba.rgb), rgba.a);
}
