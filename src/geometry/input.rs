//! Input files read whole, within bounds: a file must be a regular file (not a device, a FIFO
//! or a folder, which could be read forever or block) no larger than the process's input
//! bound. Every reader of grooms and meshes reads through [`read`].

use std::io::{self, Read};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

/// The default input bound, bytes: far above any real groom or head (a 100,000-strand groom
/// of 32 points is tens of MiB in any format), far below what would exhaust a machine.
pub const DEFAULT_MAX_BYTES: u64 = 2 << 30;

static MAX_BYTES: AtomicU64 = AtomicU64::new(DEFAULT_MAX_BYTES);

/// Sets the input bound of this process, bytes (the command line's `--max-input-mib`).
pub fn set_max_bytes(bytes: u64) {
    MAX_BYTES.store(bytes, Ordering::Relaxed);
}

/// The input bound of this process, bytes.
pub fn max_bytes() -> u64 {
    MAX_BYTES.load(Ordering::Relaxed)
}

/// The bytes of `path`, a regular file within [`max_bytes`]. The error says which rule the
/// file broke (`InvalidInput`), or is the operating system's.
pub fn read(path: &Path) -> io::Result<Vec<u8>> {
    let limit = max_bytes();
    let too_large = |len: u64| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "{} MiB, more than the input bound of {} MiB (raise it with --max-input-mib)",
                len.div_ceil(1 << 20),
                limit >> 20
            ),
        )
    };
    // Checked before opening: opening a FIFO blocks until something writes to it.
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a folder"
        } else {
            "not a regular file (a device, a FIFO or a socket)"
        };
        return Err(io::Error::new(io::ErrorKind::InvalidInput, what));
    }
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // The file may have grown since; never read past the bound.
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_regular_files_within_the_bound() {
        let dir = std::env::temp_dir().join(format!("vkhair-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("a.bin");
        std::fs::write(&file, [7u8; 100]).unwrap();
        assert_eq!(read(&file).unwrap().len(), 100);
        let e = read(&dir).unwrap_err();
        assert_eq!(e.to_string(), "a folder");
        #[cfg(unix)]
        {
            let e = read(Path::new("/dev/zero")).unwrap_err();
            assert!(e.to_string().contains("not a regular file"), "{e}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
