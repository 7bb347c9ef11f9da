// Hair already shaded per vertex (hair/shade.comp): the interpolated color, its opacity times
// the analytic coverage in the transparency modes. Declares every output of the lines and
// ribbons vertex shaders (strands.geom's interface), unread but kept (the including files carry
// the keep-interface marker, see build.rs), so none goes unconsumed on devices without
// maintenance4.
#include "coverage.glsl"
#include "hair_output.glsl"

layout(location = 0) in vec3 world_pos;
layout(location = 1) in vec3 tangent;
layout(location = 3) in vec4 color;
layout(location = 4) flat in uint seed;
layout(location = 5) noperspective in vec3 coverage_px;

void main() {
    float alpha = color.a;
#ifdef HAIR_WBOIT
    // Only the coverage modes discard (the straight-alpha variant keeps no discard, so its
    // depth test stays early).
    if (coverage_on()) {
        alpha *= ribbon_coverage(coverage_px);
        if (alpha <= 0.0) {
            discard;
        }
    }
#endif
    write_hair(color.rgb, alpha);
}
