//! Test probes: what the GPU computes, read back for checking against the CPU references.

pub mod shadow_probe;
pub mod tess_capture;
