// The raster technique's per-pixel words (render::raster_words), set 3: one word per pixel of
// the frame, row-major, frame.viewport.xy pixels, cleared before each rasterization to all ones
// (empty) or, depth only, to the bits of 1.0 (the far plane).
// - RASTER_DEPTH_ONLY (the light's pass): 32-bit words of depth.
// - otherwise (the main pass): 64-bit words, depth bits high, the nearest strand point low
//   (raster/rasterize.glsl), which raster/shade.comp replaces with its packed color.
// RASTER_WORDS_READONLY: the including shader only reads them (a fragment shader).
#ifndef RASTER_WORDS_GLSL
#define RASTER_WORDS_GLSL
#ifndef RASTER_DEPTH_ONLY
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#endif

#ifdef RASTER_WORDS_READONLY
#define RASTER_WORDS_ACCESS readonly
#else
#define RASTER_WORDS_ACCESS
#endif

#ifdef RASTER_DEPTH_ONLY
#define RASTER_WORD uint
#else
#define RASTER_WORD uint64_t
const uint64_t RASTER_EMPTY_WORD = ~uint64_t(0);
#endif
layout(set = 3, binding = 0, std430) RASTER_WORDS_ACCESS buffer Visibility {
    RASTER_WORD visibility[];
};
// The same words read as texels (uint: r; uint64_t: rg, low half first): a CPU driver fetches
// a texel with a gather, a storage-buffer word lane by lane (the rasterizer's plain read before
// each atomic is one). False where the device's texel views cannot cover the words
// (render::raster::words).
layout(set = 3, binding = 1) uniform usamplerBuffer visibility_texels;
layout(constant_id = 0) const bool TEXEL_READS = true;

// Word `i`, through the texel view where it covers the words.
RASTER_WORD raster_word(uint i) {
    if (TEXEL_READS) {
#ifdef RASTER_DEPTH_ONLY
        return texelFetch(visibility_texels, int(i)).r;
#else
        uvec2 w = texelFetch(visibility_texels, int(i)).rg;
        return uint64_t(w.y) << 32 | uint64_t(w.x);
#endif
    }
    return visibility[i];
}

#endif
