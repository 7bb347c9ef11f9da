// Tessellated follow strands rasterized as lines (`tess-lines`), shaded like every technique;
// the evaluation shader puts the line's coverage into color.a in the transparency modes.
#include "hair_write.glsl"

layout(location = 0) in vec3 world_pos;
layout(location = 1) in vec3 tangent;
layout(location = 2) in vec4 color;
layout(location = 3) flat in uint seed;
layout(location = 4) in float past_end;

void main() {
    if (past_end > 0.0 || color.a <= 0.0) {
        discard;
    }
    write_shaded_hair(world_pos, tangent, color.rgb, seed, color.a);
}
