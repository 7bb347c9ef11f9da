//! The usda reader: no panic, bounded allocation, one-line errors (see `vkhair_fuzz::check`).
#![no_main]

use vkhair::hair::import::GroomFormat;

#[global_allocator]
static ALLOC: vkhair_fuzz::Counting = vkhair_fuzz::Counting;

libfuzzer_sys::fuzz_target!(|data: &[u8]| vkhair_fuzz::groom(data, GroomFormat::Usda));
