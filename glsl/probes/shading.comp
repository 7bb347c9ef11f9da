#version 450
// Test probe for hair_shading.glsl (tests/shading.rs): evaluates one shading model per case and
// writes the rgb result, so the GPU's f32 math can be compared with the f64 CPU reference.
#include "hair_scattering.glsl"

layout(local_size_x = 64) in;

struct ProbeCase {
    vec4 t;      // xyz: tangent, w: strand shift
    vec4 n;      // xyz: Kajiya-Kay shift direction, w: fibers toward the light (scattered)
    vec4 l;      // xyz: to the light, w: direct fraction of the light (scattered)
    vec4 v;      // xyz: to the eye
    vec4 color;  // rgb: fiber color
    uvec4 info;  // x: HAIR_SHADING_* model, y: index into params, z: 1 = marschner_scattered,
                 // 2 = HAIR_FIBER_COLOR of color with tables[y]
};
// render::volume_color::VolumeTable of each params entry.
struct VolumeTable {
    vec4 ln[16];
};

layout(set = 0, binding = 0, std430) readonly buffer Cases { ProbeCase cases[]; };
layout(set = 0, binding = 1, std430) readonly buffer Params { HairShadingParams params[]; };
layout(set = 0, binding = 2, std430) writeonly buffer Results { vec4 results[]; };
layout(set = 0, binding = 3, std430) readonly buffer Tables { VolumeTable tables[]; };
layout(push_constant) uniform Push { uint count; } push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) {
        return;
    }
    ProbeCase c = cases[i];
    if (c.info.z == 2u) {
        ivec3 vi = hair_volume_index(c.color.rgb);
        results[i] = vec4(HAIR_FIBER_COLOR(tables[c.info.y].ln, c.color.rgb, vi), 0.0);
        return;
    }
    vec3 r = c.info.z == 1u
        ? marschner_scattered(params[c.info.y], c.t.xyz, c.l.xyz, c.v.xyz, c.color.rgb, c.n.w, c.l.w)
        : hair_shade(int(c.info.x), params[c.info.y], c.t.xyz, c.n.xyz, c.l.xyz, c.v.xyz,
                     c.color.rgb, c.t.w);
    results[i] = vec4(r, 0.0);
}
