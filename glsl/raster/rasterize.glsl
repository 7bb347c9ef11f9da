// The `raster` technique's rasterizer: the follow strands generated this frame,
// rasterized in compute as one-pixel lines, one invocation per strand. Every pixel a segment
// covers takes an atomic minimum of one 64-bit word per pixel: the window depth's bits in the
// high half (non-negative floats order as their bits) and, in the low half, which point of
// which segment it is (the segment's first vertex index above `param_bits` bits of the
// position along it), so the nearest strand's point survives: a visibility buffer (as
// Schuetz et al. 2021 rasterize point clouds). `raster/resolve.frag` then shades each
// surviving point once per pixel and writes it into the main pass, depth tested against the
// head. On a CPU driver this runs on every core; fixed-function lines go through one thread's
// draw module.
//
// Line rule (as Vulkan's Bresenham lines, one pixel per step of the major axis): the segment
// is clipped to 0 <= z <= w, then every pixel centre column (x major) or row (y major) in
// [min, max) of the projected segment's major coordinate takes the pixel under the line
// there; the half-open range puts a vertex shared by two segments running the same way in
// one of them (where a strand turns back on the major axis, the atomic minimum makes a pixel
// plotted twice harmless).
//
// Included by raster/rasterize.comp (the main pass: 64-bit words of depth and point) and
// raster/rasterize_depth.comp (RASTER_DEPTH_ONLY: the light's hair depth map, 32-bit words of depth
// that render::raster_depth_pass copies into the D32 map). Strands are taken at the draw's detail:
// every strand_step-th strand, every vertex_step-th vertex and the tip (the light's pass's
// lower detail, generate_pass::Detail; the main pass draws every vertex, so a segment starting
// at vertex i ends at i + 1).
#ifndef RASTER_GLSL
#define RASTER_GLSL
#include "layout.glsl"
#include "frame.glsl"
#include "../compute_strands/vertex_reads.glsl"

// raster/rasterize.comp enables GL_EXT_shader_atomic_int64 for the 64-bit atomics.
#include "words.glsl"
#ifndef RASTER_DEPTH_ONLY
// The main pass gathers the pixels its strands reach (covered_min, covered_max), which the
// resolve draws (raster/resolve.vert).
#include "points.glsl"
#endif

layout(local_size_x = 64) in;

// A clip-space end of a segment with its position along the segment as drawn (0 at its first
// vertex, 1 at its last: clipping moves the ends, not what they stand for).
struct End {
    vec4 clip;
    float param;
};

// `a` moved toward `b` to where the clip-space plane distance d (d_a at a, d_b at b) is 0.
End clip_to(End a, End b, float d_a, float d_b) {
    float t = d_a / (d_a - d_b);
    return End(mix(a.clip, b.clip, t), mix(a.param, b.param, t));
}

// Clips segment a -> b to where a clip-space plane's distance d (d_a at a, d_b at b) is
// non-negative; false when none of the segment is.
bool clip_plane(inout End a, inout End b, float d_a, float d_b) {
    if (d_a < 0.0 && d_b < 0.0) {
        return false;
    }
    if (d_a < 0.0) {
        a = clip_to(a, b, d_a, d_b);
    } else if (d_b < 0.0) {
        b = clip_to(b, a, d_b, d_a);
    }
    return true;
}

// Vertex `index` of the strands at `param` along its segment. Only the position is loaded: on
// a CPU driver every storage load is one per lane.
End vertex_end(uint index, float param) {
    vec3 position = strand_vertex_at(index).xyz;
    return End(frame.view_proj * vec4(position, 1.0), param);
}

// Plots segment a -> b, whose first vertex is `first`, into the words (see the line rule),
// and widens `reach` (pixels: min xy, max xy) to hold every pixel it plots.
void rasterize(End a, End b, uint first, inout vec4 reach) {
    // Near (z >= 0), then far (z <= w) plane, the far distances taken after the near clip;
    // x and y are bounded by the pixel range below.
    if (!clip_plane(a, b, a.clip.z, b.clip.z)
        || !clip_plane(a, b, a.clip.w - a.clip.z, b.clip.w - b.clip.z)) {
        return;
    }
    vec2 size = frame.viewport.xy;
    // Window coordinates (pixels, y down as Vulkan's) and depth.
    vec3 wa = vec3((a.clip.xy / a.clip.w * 0.5 + 0.5) * size, a.clip.z / a.clip.w);
    vec3 wb = vec3((b.clip.xy / b.clip.w * 0.5 + 0.5) * size, b.clip.z / b.clip.w);
    // A plotted pixel's major coordinate is within half a pixel of the ends' range and its
    // minor one the floor of a point between them: one pixel around the ends holds it.
    reach.xy = min(reach.xy, min(wa.xy, wb.xy) - 1.0);
    reach.zw = max(reach.zw, max(wa.xy, wb.xy) + 1.0);
    vec2 d = wb.xy - wa.xy;
    bool x_major = abs(d.x) >= abs(d.y);
    uint major = x_major ? 0u : 1u;
    float from = wa[major], to = wb[major];
    float len = to - from;
    if (abs(len) < 1e-6) {
        return;
    }
    // Pixel centres c + 0.5 in [min, max) of the ends' major coordinate, inside the frame.
    int lo = max(int(ceil(min(from, to) - 0.5)), 0);
    int hi = min(int(ceil(max(from, to) - 0.5)), int(size[major]));
    int other_limit = int(size[1u - major]);
    uint width = uint(size.x);
    uint words = uint(visibility.length());
#ifndef RASTER_DEPTH_ONLY
    uint bits = strand_layout.param_bits;
    float steps = float(1u << bits);
    uint point_base = first << bits;
#endif
    for (int c = lo; c < hi; ++c) {
        float t = (float(c) + 0.5 - from) / len;
        vec2 p = mix(wa.xy, wb.xy, t);
        int minor = int(floor(x_major ? p.y : p.x));
        ivec2 px = x_major ? ivec2(c, minor) : ivec2(minor, c);
        uint word = uint(px.y) * width + uint(px.x);
        if (minor < 0 || minor >= other_limit || word >= words) {
            continue;
        }
        float depth = max(mix(wa.z, wb.z, t), 0.0);
        // A plain load first: words only decrease, so a stale value is at least the current
        // one and skipping on it is safe, and behind the hair's front layers (tens of
        // strands deep) most pixels skip the atomic.
#ifdef RASTER_DEPTH_ONLY
        uint key = floatBitsToUint(depth);
        if (key < raster_word(word)) {
            atomicMin(visibility[word], key);
        }
#else
        uint64_t key = uint64_t(floatBitsToUint(depth)) << 32;
        if (key < raster_word(word)) {
            float param = clamp(mix(a.param, b.param, t), 0.0, 1.0);
            uint q = min(uint(param * steps), (1u << bits) - 1u);
            atomicMin(visibility[word], key | uint64_t(point_base | q));
        }
#endif
    }
}

// One invocation per drawn strand, root to tip: each vertex is loaded once, and the SIMD
// lanes are strands of the same vertex count.
void rasterize_strands() {
    uint id = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
    uint step = max(strand_layout.strand_step, 1u);
    uint strand = id * step;
    if (strand >= strand_layout.strand_count) {
        return;
    }
    uint per_strand = strand_layout.vertices_per_strand;
    uint first = strand * per_strand;
    uint vertex_step = max(strand_layout.vertex_step, 1u);
    uint at = first;
    End a = vertex_end(at, 0.0);
    vec4 reach = vec4(vec2(1e30), vec2(-1e30));
    for (uint k = vertex_step; k < per_strand + vertex_step - 1u; k += vertex_step) {
        uint next = first + min(k, per_strand - 1u);
        End b = vertex_end(next, 1.0);
        rasterize(a, b, at, reach);
        a = End(b.clip, 0.0);
        at = next;
    }
#ifndef RASTER_DEPTH_ONLY
    // A strand clipped away entirely leaves the rectangle alone.
    if (reach.x > reach.z) {
        return;
    }
    // Clamped to the frame: pixels outside it are never plotted.
    uvec2 lo = uvec2(clamp(floor(reach.xy), vec2(0.0), frame.viewport.xy - 1.0));
    uvec2 hi = uvec2(clamp(floor(reach.zw), vec2(0.0), frame.viewport.xy - 1.0));
    // A plain load first, as for the words: the bounds only grow, so a stale value is inside
    // the current one, and once they hold the hair few strands still take an atomic.
    if (lo.x < covered_min.x) {
        atomicMin(covered_min.x, lo.x);
    }
    if (lo.y < covered_min.y) {
        atomicMin(covered_min.y, lo.y);
    }
    if (hi.x > covered_max.x) {
        atomicMax(covered_max.x, hi.x);
    }
    if (hi.y > covered_max.y) {
        atomicMax(covered_max.y, hi.y);
    }
#endif
}

#endif
