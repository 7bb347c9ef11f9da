// Deep opacity map pass (Yuksel & Keyser 2008): every hair fragment adds its opacity to each
// layer that ends at or behind it, so channel k holds the opacity from the first hair depth to
// the end of layer k. Additive blending, no depth test.
#include "shadows.glsl"

layout(location = 0) out vec4 opacity;

void write_opacity() {
    float z0 = light_linear(texelFetch(shadow_hair_depth, ivec2(gl_FragCoord.xy), 0).r);
    float rel = light_linear(gl_FragCoord.z) - z0;
    opacity = frame.dom_params.x * vec4(greaterThanEqual(frame.dom_layers, vec4(rel)));
}
