// Shared body of tess/ribbons.tese, tess/lines.tese and the capture variant in glsl/tests:
// evaluates one follow-strand vertex from the 4 guide control points around it, read from the
// hair set (a patch spans several guide segments, tess/patch_span.glsl): the groom's strand `line`
// (its stored offsets added to the guide's control points), single-strand (offset in a disc
// around the guide) or multi-strand (barycentric blend of a growth-mesh triangle's 3 guides).
#include "hair.glsl"
#include "strand.glsl"
#include "patch_span.glsl"

layout(isolines, equal_spacing) in;

layout(location = 0) patch in uint patch_index;

vec3 guide_root(uint g) {
    return control_point_at(g * (hair.counts.x + 2u) + 1u).xyz;
}

// `point + λ·normal` on triangle t, as `project_on_triangle` in src/hair/follow.rs.
bool project_on_triangle(vec3 point, vec3 normal, uint t, out vec3 q) {
    uvec4 tri = triangle_at(t);
    vec3 a = guide_root(tri.x), b = guide_root(tri.y), c = guide_root(tri.z);
    vec3 n = cross(b - a, c - a);
    float denom = dot(n, normal);
    if (abs(denom) < 1e-12) {
        return false;
    }
    q = point + normal * (dot(a - point, n) / denom);
    float eps = -1e-5 * dot(n, n);
    return dot(cross(b - a, q - a), n) >= eps && dot(cross(c - b, q - b), n) >= eps && dot(cross(a - c, q - c), n) >= eps;
}

// The disc offset projected onto the guide's fan of growth-mesh triangles (halved while it
// falls off the mesh), as `offset_on_mesh` in src/hair/follow.rs.
vec3 offset_on_mesh(uint g, vec3 normal, vec3 offset) {
    uvec4 f0 = fan_at(2u * g), f1 = fan_at(2u * g + 1u);
    uint count = f1.w;
    if (count == 0u) {
        return offset;
    }
    vec3 root = guide_root(g);
    vec3 o = offset;
    for (int attempt = 0; attempt < 4; ++attempt) {
        for (uint k = 0u; k < count; ++k) {
            vec3 q;
            // Selects rather than an indexed array (a per-lane gather on a CPU driver).
            uint t = f0.x;
            t = k == 1u ? f0.y : t;
            t = k == 2u ? f0.z : t;
            t = k == 3u ? f0.w : t;
            t = k == 4u ? f1.x : t;
            t = k == 5u ? f1.y : t;
            t = k == 6u ? f1.z : t;
            if (project_on_triangle(root + o, normal, t, q)) {
                return q - root;
            }
        }
        o *= 0.5;
    }
    return vec3(0.0);
}

struct StrandVertex {
    vec3 position;
    vec3 tangent;   // d position / dt (not normalized)
    float thickness;
    float s;        // 0 at the root, 1 at the full guide length
    float keep;     // the strand ends at s = keep (length jitter)
    vec3 color;
    uint seed;
    uint line;
};

// The follow-strand vertex at `along` (0..1) along this patch's isolines.
StrandVertex evaluate_strand_vertex_at(float along) {
    uvec4 p = patch_at(patch_index);
    // The patch's own line count: the table's, or fewer under distance LOD.
    float lines = gl_TessLevelOuter[0];
    uint line = p.z + uint(round(gl_TessCoord.y * lines));
    // Position along the patch in guide segments: segment `first + seg`, parameter t in it.
    uint span = patch_span(p.y);
    float u = along * float(span);
    uint seg = min(uint(u), span - 1u);
    float t = u - float(seg);
    uint first = p.y + seg;
    uint stride = hair.counts.x + 2u;
    StrandVertex v;
    v.s = (float(p.y) + u) / float(hair.counts.x - 1u);
    v.line = line;
    if (hair.counts.z == FOLLOW_GROOM) {
        // `line` is the global strand id; its control points are the guide's plus its offsets.
        uint base = line * stride + first;
        uint frame = p.x * stride + first;
        vec4 c[4];
        for (uint k = 0u; k < 4u; ++k) {
            c[k] = follow_control_point(control_point_at(frame + k), guide_frame_at(frame + k), follow_offset_at(base + k));
        }
        v.seed = pcg_hash(line);
        v.position = bspline(c[0].xyz, c[1].xyz, c[2].xyz, c[3].xyz, t);
        v.tangent = bspline_tangent(c[0].xyz, c[1].xyz, c[2].xyz, c[3].xyz, t);
        v.thickness = mix(c[1].w, c[2].w, t);
        v.color = unpackUnorm4x8(follow_color_at(line)).rgb;
    } else if (hair.counts.z == FOLLOW_SINGLE) {
        uint g = p.x;
        vec4 control[4];
        for (uint k = 0u; k < 4u; ++k) {
            control[k] = control_point_at(g * stride + first + k);
        }
        v.seed = strand_seed(g, line);
        vec3 normal = guide_data_at(2u * g).xyz;
        float radius = hair.follow.x >= 0.0 ? hair.follow.x : guide_data_at(2u * g + 1u).w;
        vec3 offset = offset_on_mesh(g, normal, disc_offset(v.seed, normal, radius));
        float spread = 1.0 + (hair.follow.y - 1.0) * v.s;
        v.position = bspline(control[0].xyz, control[1].xyz, control[2].xyz, control[3].xyz, t) + offset * spread;
        // ds/dt = 1 / (points - 1): the spread's growth along the strand.
        float dspread = (hair.follow.y - 1.0) / float(hair.counts.x - 1u);
        v.tangent = bspline_tangent(control[0].xyz, control[1].xyz, control[2].xyz, control[3].xyz, t) + offset * dspread;
        v.thickness = mix(control[1].w, control[2].w, t);
        v.color = guide_data_at(2u * g + 1u).rgb;
    } else {
        uvec4 tri = triangle_at(p.x);
        v.seed = strand_seed(p.x | MULTI_SALT, line);
        vec3 w = barycentric(v.seed);
        v.position = vec3(0.0);
        v.tangent = vec3(0.0);
        v.thickness = 0.0;
        v.color = vec3(0.0);
        for (int k = 0; k < 3; ++k) {
            uint base = tri[k] * stride + first;
            vec4 c0 = control_point_at(base), c1 = control_point_at(base + 1u);
            vec4 c2 = control_point_at(base + 2u), c3 = control_point_at(base + 3u);
            v.position += w[k] * bspline(c0.xyz, c1.xyz, c2.xyz, c3.xyz, t);
            v.tangent += w[k] * bspline_tangent(c0.xyz, c1.xyz, c2.xyz, c3.xyz, t);
            v.thickness += w[k] * mix(c1.w, c2.w, t);
            v.color += w[k] * guide_data_at(2u * tri[k] + 1u).rgb;
        }
    }
    v.keep = hair.counts.z == FOLLOW_GROOM ? 1.0 : length_fraction(v.seed, hair.follow.z);
    // Fewer strands under LOD: widen them so the hair keeps its coverage.
    v.thickness *= float(p.w) / max(lines, 1.0);
    // Per-strand brightness variation so neighbouring strands read as separate fibers.
    v.color *= 1.0 + hair.ribbon.y * (strand_random(v.seed, 3u) - 0.5);
    return v;
}

StrandVertex evaluate_strand_vertex() {
    return evaluate_strand_vertex_at(gl_TessCoord.x);
}

// The vertex at gl_TessCoord, or, past the strand's (jittered) end, at its end: for passes with
// no fragment shader to discard what lies past it (the light's depth lines).
StrandVertex evaluate_strand_vertex_to_end() {
    StrandVertex v = evaluate_strand_vertex();
    if (v.s > v.keep) {
        uvec4 p = patch_at(patch_index);
        float end = (v.keep * float(hair.counts.x - 1u) - float(p.y)) / float(patch_span(p.y));
        v = evaluate_strand_vertex_at(clamp(end, 0.0, 1.0));
    }
    return v;
}
