//! The binary USD reader as the `vkhair` binary runs it: decoded by a bounded child process
//! (`UsdSandbox`; this target is its own decoder), so openusd's aborts and runaway allocations
//! on malformed files end the child, and the target checks they come back as one-line errors
//! within the allocation bound (see `vkhair_fuzz::check`).
#![no_main]

use vkhair::hair::import::{GroomFormat, UsdSandbox};

#[global_allocator]
static ALLOC: vkhair_fuzz::Counting = vkhair_fuzz::Counting;

libfuzzer_sys::fuzz_target!(
    init: {
        UsdSandbox::serve_if_child();
        UsdSandbox::this_program()
            .expect("the target's own path")
            .install();
    },
    |data: &[u8]| vkhair_fuzz::groom(data, GroomFormat::Usdz)
);
