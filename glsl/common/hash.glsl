// Deterministic hashing, bit-identical to `src/hair/rng.rs`.
#ifndef HASH_GLSL
#define HASH_GLSL

// PCG-RXS-M-XS 32-bit hash (Jarzynski & Olano 2020).
uint pcg_hash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// Top 24 bits as a float in [0, 1) (exact in f32).
float unit_float(uint bits) {
    return float(bits >> 8u) * (1.0 / 16777216.0);
}

#endif
