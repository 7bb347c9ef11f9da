// Hair already shaded per vertex (compute_strands/shade.comp): the interpolated color, its opacity times
// the analytic coverage in the transparency modes. Declares every output of the lines and
// ribbons vertex shaders (camera_ribbons/expand.geom's interface), unread but kept (the including files carry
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
    float alpha = ribbon_alpha(color.a, coverage_px);
    write_hair(color.rgb, alpha);
}
