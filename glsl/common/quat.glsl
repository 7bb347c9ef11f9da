// Unit quaternions (xyzw) for the guide simulation, mirrored by `src/hair/sim/motion.rs`.
#ifndef QUAT_GLSL
#define QUAT_GLSL

// q v q^-1 for a unit quaternion q.
vec3 quat_rotate(vec4 q, vec3 v) {
    vec3 t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

// Hamilton product a b (apply b, then a).
vec4 quat_mul(vec4 a, vec4 b) {
    return vec4(a.w * b.xyz + b.w * a.xyz + cross(a.xyz, b.xyz), a.w * b.w - dot(a.xyz, b.xyz));
}

// The shortest rotation taking the direction of a onto that of b; identity when either is
// degenerate or they are opposite.
vec4 rotation_between(vec3 a, vec3 b) {
    float w = sqrt(dot(a, a) * dot(b, b)) + dot(a, b);
    vec4 q = vec4(cross(a, b), w);
    float len2 = dot(q, q);
    if (w <= 1e-6 * (dot(a, a) + dot(b, b)) || len2 <= 1e-30) {
        return vec4(0.0, 0.0, 0.0, 1.0);
    }
    return q / sqrt(len2);
}

vec3 safe_normalize(vec3 v) {
    float len = length(v);
    return len > 1e-20 ? v / len : vec3(0.0);
}

#endif
