#version 450
// Per-pixel shading's resolve (render::pixel_shading): the color pixel_shading/shade.comp gave
// each covered pixel, blended over the head with the fiber's opacity (the hair's draw was
// depth tested against the head); pixels without hair are discarded. The color was stored
// sRGB encoded in 8 bits and is decoded to the linear value the sRGB target encodes again.
#include "frame.glsl"
#include "srgb.glsl"
#define PIXELS_READONLY
#include "pixels.glsl"

layout(location = 0) out vec4 out_color;

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    if (!fiber_covers(px)) {
        discard;
    }
    vec4 rgba = unpackUnorm4x8(shaded[uint(px.y) * uint(frame.viewport.x) + uint(px.x)]);
    out_color = vec4(srgb_decode(rgba.rgb), rgba.a);
}
