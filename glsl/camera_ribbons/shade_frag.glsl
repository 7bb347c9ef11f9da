// Hair ribbons and generated strands shaded per fragment: the shaded strand color with the
// ribbon's opacity, times its analytic coverage in the transparency modes (common/coverage.glsl).
// Included by camera_ribbons/shade.frag and camera_ribbons/shade_wboit.frag (HAIR_WBOIT: the OIT outputs).
#include "coverage.glsl"
#include "hair_write.glsl"

layout(location = 0) in vec3 world_pos;
layout(location = 1) in vec3 tangent;
layout(location = 3) in vec4 color;
layout(location = 4) flat in uint seed;
// Across distance from the centerline, true width and pixel footprint, pixels.
layout(location = 5) noperspective in vec3 coverage_px;

void main() {
    float alpha = ribbon_alpha(color.a, coverage_px);
    write_shaded_hair(world_pos, tangent, color.rgb, seed, alpha);
}
