//! What every fuzz target checks besides "no panic": the reader's peak heap use stays within a
//! bound tied to the input size, and an error is one line (the CLI prints it as is).

use std::alloc::{GlobalAlloc, Layout, System};
use std::fmt::Display;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use vkhair::hair::import::{self, GroomFormat, ImportOptions};

/// Peak heap bytes a reader may hold for an input of `len` bytes. A groom keeps 32 bytes per
/// point (position, thickness, transparency, color) against at least 4 bytes per point in any
/// binary format and about 2 per point in the shortest `.usda` text, vectors grow by doubling,
/// and curve evaluation adds polyline points per control point; 1 MiB covers fixed costs.
pub const BYTES_PER_INPUT_BYTE: usize = 256;
pub const FIXED_BYTES: usize = 1 << 20;

pub fn allocation_bound(len: usize) -> usize {
    BYTES_PER_INPUT_BYTE * len + FIXED_BYTES
}

/// The system allocator, counting live bytes and their peak (the targets are single-threaded).
pub struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded unchanged to the system allocator; the counters only observe.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
            let live = LIVE.fetch_add(new_size, Ordering::Relaxed) + new_size;
            PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }
}

/// Runs `read` on `data` and checks the allocation bound and, on error, the one-line message.
pub fn check<T, E: Display>(data: &[u8], read: impl FnOnce(&[u8]) -> Result<T, E>) {
    let before = LIVE.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let result = read(data);
    let peak = PEAK.load(Ordering::Relaxed) - before;
    assert!(
        peak <= allocation_bound(data.len()),
        "reading {} bytes allocated up to {peak} bytes (bound {})",
        data.len(),
        allocation_bound(data.len())
    );
    if let Err(e) = result {
        let message = e.to_string();
        assert!(!message.is_empty(), "empty error message");
        assert!(!message.contains('\n'), "multi-line error: {message:?}");
    }
}

/// Fuzzes one groom format: its decoder forced, then detection plus decoding as the CLI does.
pub fn groom(data: &[u8], format: GroomFormat) {
    let path = Path::new("fuzz").with_extension(format.extension());
    let options = ImportOptions::default();
    check(data, |d| import::decode(d, &path, format, &options));
    check(data, |d| {
        import::detect_format(&path, d).and_then(|f| import::decode(d, &path, f, &options))
    });
}
