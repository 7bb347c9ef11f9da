#version 450
// Lists the pixels the hair's fibers cover (pixel_shading/pixels.glsl). Each invocation takes
// a run of PIXELS_RUN pixels of one row (a workgroup's invocations the runs of its row, side by
// side): it counts the run's covered pixels, reserves their slots with one atomic, lists them,
// widens the rectangle and adds the shading dispatch's workgroups that begin in its slots. No
// workgroup barriers, and one atomic per run rather than per pixel: both cost a CPU driver
// more than the texel reads.
#include "frame.glsl"
#include "pixels.glsl"

layout(local_size_x = PIXELS_GROUP) in;

void main() {
    uint width = uint(frame.viewport.x);
    uint y = gl_GlobalInvocationID.y;
    uint x0 = gl_GlobalInvocationID.x * PIXELS_RUN;
    if (x0 >= width || y >= uint(frame.viewport.y)) {
        return;
    }
    uint x1 = min(x0 + PIXELS_RUN, width);
    uint n = 0u;
    uint lo = ~0u;
    uint hi = 0u;
    for (uint x = x0; x < x1; ++x) {
        if (fiber_covers(ivec2(x, y))) {
            n += 1u;
            lo = min(lo, x);
            hi = x;
        }
    }
    if (n == 0u) {
        return;
    }
    uint base = atomicAdd(covered_count, n);
    uint slot = base;
    for (uint x = lo; x <= hi; ++x) {
        if (fiber_covers(ivec2(x, y))) {
            covered_pixels[slot] = y << 16 | x;
            slot += 1u;
        }
    }
    // Workgroups of the shading that begin in [base, base + n).
    uint first = (base + PIXELS_GROUP - 1u) / PIXELS_GROUP;
    uint end = min((base + n + PIXELS_GROUP - 1u) / PIXELS_GROUP, PIXELS_MAX_GROUPS);
    if (end > first) {
        atomicAdd(shade_groups_x, end - first);
    }
    atomicMin(covered_min.x, lo);
    atomicMin(covered_min.y, y);
    atomicMax(covered_max.x, hi);
    atomicMax(covered_max.y, y);
}
