#version 450
// Shades each pixel pixel_shading/collect.comp listed once, as every technique shades a
// fragment (common/hair_fragment.glsl): the fiber the hair's draw kept (common/fiber.glsl) at
// the fiber's point (its depth, and where it lies from the pixel's center). On full SIMD lanes: a
// fragment shader over the frame would shade every 4x4 block a strand crosses.
#include "hair_fragment.glsl"
#include "fiber.glsl"
#include "srgb.glsl"
#include "pixels.glsl"

layout(local_size_x = PIXELS_GROUP) in;

void main() {
    // Window to world: Vulkan's depth range is [0, 1], as the draws' viewport has it.
    mat4 window_to_world = inverse(frame.view_proj);
    uint stride = gl_NumWorkGroups.x * PIXELS_GROUP;
    for (uint i = gl_GlobalInvocationID.x; i < covered_count; i += stride) {
        uint packed = covered_pixels[i];
        ivec2 px = ivec2(packed & 0xffffu, packed >> 16);
        uvec2 point = texelFetch(fiber_points, px, 0).xy;
        Fiber f = fiber_decode(texelFetch(fibers, px, 0));
        vec2 window = vec2(px) + 0.5 + fiber_point_offset(point);
        vec2 ndc = window * frame.viewport.zw * 2.0 - 1.0;
        vec4 world = window_to_world * vec4(ndc, fiber_point_depth(point), 1.0);
        vec3 lit = shade_hair_fragment(world.xyz / world.w, f.tangent, f.color, f.seed);
        shaded[uint(px.y) * uint(frame.viewport.x) + uint(px.x)] =
            packUnorm4x8(vec4(srgb_encode(lit), f.alpha));
    }
}
