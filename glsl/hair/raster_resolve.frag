#version 450
// The `raster` technique's resolve (issue 13): the nearest hair fragment hair/raster.comp
// kept for this pixel, as raster_shade.comp shaded it, drawn over the head with its depth, so the main pass's depth test
// against the head decides as it does for drawn lines; pixels no segment covered are
// discarded. The color was stored sRGB encoded in 8 bits (the target's own precision) and is
// decoded to the linear value the sRGB target encodes again.
#include "frame.glsl"

// The words (uint64_t: depth bits high, packed color low), read as (low, high) texels where
// the view covers them (TEXEL_READS, as raster.glsl's): a CPU driver loads a storage-buffer
// word lane by lane, a texel with one gather (this draw runs for every pixel of the frame).
layout(set = 1, binding = 0, std430) readonly buffer Visibility { uvec2 visibility[]; };
layout(set = 1, binding = 1) uniform usamplerBuffer visibility_texels;
layout(constant_id = 0) const bool TEXEL_READS = true;
layout(location = 0) out vec4 out_color;

vec3 srgb_decode(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
}

void main() {
    uvec2 px = uvec2(gl_FragCoord.xy);
    uint index = px.y * uint(frame.viewport.x) + px.x;
    uvec2 word = TEXEL_READS ? texelFetch(visibility_texels, int(index)).rg : visibility[index];
    if (word == uvec2(0xffffffffu)) {
        discard;
    }
    vec4 rgba = unpackUnorm4x8(word.x);
    gl_FragDepth = uintBitsToFloat(word.y);
    out_color = vec4(srgb_decode(rgba.rgb), rgba.a);
}
