// Brute-force hair lines, shaded like every other technique, with the groom's opacity (its
// transparency array) as alpha.
#include "hair_write.glsl"

layout(location = 0) in vec3 world_pos;
layout(location = 1) in vec3 tangent;
layout(location = 2) in vec4 color;
layout(location = 3) flat in uint seed;

void main() {
    write_shaded_hair(world_pos, tangent, color.rgb, seed, color.a);
}
