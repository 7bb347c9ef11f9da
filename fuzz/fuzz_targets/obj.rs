//! The OBJ head-mesh reader: no panic, bounded allocation, one-line errors.
#![no_main]

use std::path::Path;
use vkhair::geometry::mesh::Mesh;

#[global_allocator]
static ALLOC: vkhair_fuzz::Counting = vkhair_fuzz::Counting;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    vkhair_fuzz::check(data, |d| Mesh::parse_obj(d, Path::new("fuzz.obj")));
});
