//! Shared geometry, below both `hair` and `scene`: triangle meshes and their OBJ files, the
//! procedural head shape (a signed distance field and its mesh), and the deterministic random
//! numbers that sample them. No Vulkan here.

pub mod head;
pub mod input;
pub mod mesh;
pub mod rng;
