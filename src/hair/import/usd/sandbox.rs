//! Binary USD decoded in a child process with a memory and a time bound.
//!
//! The `openusd` crate trusts the counts a `.usdc` file states: a one-byte change can make it
//! allocate 10^11 bytes and abort the process (an allocation failure cannot be caught), or
//! grow for seconds into gigabytes. No check in this process can bound what the crate does, so
//! a program that reads untrusted files has it decode them in a child of itself: the child
//! limits its own address space and CPU time, decodes, and writes the curves back on its
//! stdout; the parent waits at most the time bound and turns whatever happened (an error, an
//! abort, a kill) into one line about the file.
//!
//! A program opts in with two calls at the top of `main` (the `vkhair` binary does):
//! [`UsdSandbox::serve_if_child`] makes the program the decoder when started as one, and
//! [`UsdSandbox::install`] sends every later `.usdc` and `.usdz` read through a child. Without
//! them the crate runs in-process, its panics caught and silenced, its aborts not.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use super::super::{ImportError, Imported};
use super::Container;

/// Set in the child's environment: the container of the layer on its stdin.
const CHILD_ENV: &str = "VKHAIR_USD_DECODER";
/// The child's stdout: this, then the curves ([`encode`]); or `ERR_MAGIC` and one line.
const OK_MAGIC: &[u8; 8] = b"VKUSD\x01ok";
const ERR_MAGIC: &[u8; 8] = b"VKUSD\x01no";

static INSTALLED: OnceLock<UsdSandbox> = OnceLock::new();

/// How binary USD is decoded out of process: which program, within what bounds.
#[derive(Debug, Clone)]
pub struct UsdSandbox {
    /// The program started as the decoder; it must call [`UsdSandbox::serve_if_child`] first
    /// thing in `main`.
    pub program: PathBuf,
    /// The child's address-space bound for an empty file, bytes; [`Self::bytes_per_byte`]
    /// more per byte of the file.
    pub memory: u64,
    /// Address space allowed per byte of the file on top of `memory`.
    pub bytes_per_byte: u64,
    /// Wall-clock bound for an empty file; one more second per MiB of the file.
    pub time: Duration,
}

impl UsdSandbox {
    /// The running program as its own decoder, with bounds that hold any real groom: 1 GiB plus
    /// 32 bytes per byte of the file, 10 s plus 1 s per MiB. `None` when the running
    /// program's path is unknown.
    pub fn this_program() -> Option<UsdSandbox> {
        Some(UsdSandbox {
            program: std::env::current_exe().ok()?,
            memory: 1 << 30,
            bytes_per_byte: 32,
            time: Duration::from_secs(10),
        })
    }

    /// Sends every later binary USD read of this process through `self`. The first call wins.
    pub fn install(self) {
        let _ = INSTALLED.set(self);
    }

    /// The installed sandbox, if any.
    pub(super) fn installed() -> Option<&'static UsdSandbox> {
        INSTALLED.get()
    }

    /// When this process was started as a decoder: decodes its stdin and exits. Otherwise
    /// returns at once. Call it before anything else in `main`.
    pub fn serve_if_child() {
        let Some(container) = std::env::var_os(CHILD_ENV) else {
            return;
        };
        let container = match container.to_str() {
            Some("usdc") => Container::Usdc,
            Some("usdz") => Container::Usdz,
            _ => std::process::exit(2),
        };
        std::process::exit(serve(container));
    }

    /// The bounds for a file of `len` bytes: address space (bytes) and wall-clock time.
    fn bounds(&self, len: usize) -> (u64, Duration) {
        let len = len as u64;
        let memory = self
            .memory
            .saturating_add(self.bytes_per_byte.saturating_mul(len));
        (memory, self.time + Duration::from_secs(len >> 20))
    }

    /// Decodes `bytes` in a child. `path` only labels errors.
    pub(super) fn decode(
        &self,
        bytes: &[u8],
        path: &Path,
        container: Container,
    ) -> Result<Imported, ImportError> {
        let fail = |problem: String| super::error(path, container, None, problem);
        let (memory, time) = self.bounds(bytes.len());
        let mut child = Command::new(&self.program)
            .env(
                CHILD_ENV,
                if container == Container::Usdz {
                    "usdz"
                } else {
                    "usdc"
                },
            )
            .env("VKHAIR_USD_DECODER_MEMORY", memory.to_string())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| {
                fail(format!(
                    "cannot start the USD decoder {}: {e}",
                    self.program.display()
                ))
            })?;
        let mut stdin = child.stdin.take().expect("piped");
        let mut stdout = child.stdout.take().expect("piped");
        let mut stderr = child.stderr.take().expect("piped");
        // A child that stops reading (it failed early) closes the pipe; that is its answer.
        let input = bytes.to_vec();
        let feeder = std::thread::spawn(move || {
            let _ = stdin.write_all(&input);
        });
        let limit = memory;
        let reader = std::thread::spawn(move || {
            let mut out = Vec::new();
            let _ = stdout.by_ref().take(limit).read_to_end(&mut out);
            out
        });
        let errors = std::thread::spawn(move || {
            let mut text = Vec::new();
            let _ = stderr.by_ref().take(64 * 1024).read_to_end(&mut text);
            String::from_utf8_lossy(&text).into_owned()
        });
        let started = Instant::now();
        let status = loop {
            match child.try_wait() {
                Ok(Some(status)) => break Some(status),
                Ok(None) if started.elapsed() < time => {
                    std::thread::sleep(Duration::from_millis(5))
                }
                Ok(None) | Err(_) => {
                    let _ = child.kill();
                    let _ = child.wait();
                    break None;
                }
            }
        };
        let _ = feeder.join();
        let out = reader.join().unwrap_or_default();
        let errors = errors.join().unwrap_or_default();
        let Some(status) = status else {
            return Err(fail(format!(
                "the USD reader (openusd) did not finish within {} s",
                time.as_secs()
            )));
        };
        if let Some(problem) = out.strip_prefix(ERR_MAGIC) {
            return Err(fail(String::from_utf8_lossy(problem).into_owned()));
        }
        if status.success() {
            if let Some(curves) = out.strip_prefix(OK_MAGIC).and_then(decode) {
                return Ok(curves);
            }
        }
        let mib = memory >> 20;
        Err(fail(if errors.contains("memory allocation of") {
            let asked = errors
                .split("memory allocation of ")
                .nth(1)
                .and_then(|s| s.split(' ').next())
                .unwrap_or("?");
            format!(
                "the USD reader (openusd) asked for {asked} bytes, more than this file can \
                 hold (bound: {mib} MiB); the file is malformed"
            )
        } else {
            format!(
                "the USD reader (openusd) failed on malformed data ({}, bound: {mib} MiB)",
                exit_reason(&status)
            )
        }))
    }
}

#[cfg(unix)]
fn exit_reason(status: &std::process::ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (status.code(), status.signal()) {
        (_, Some(signal)) => format!("signal {signal}"),
        (Some(code), _) => format!("exit status {code}"),
        _ => "no exit status".into(),
    }
}

#[cfg(not(unix))]
fn exit_reason(status: &std::process::ExitStatus) -> String {
    format!("{status}")
}

/// The child's side: bounds itself, decodes stdin, answers on stdout. The exit status is 0
/// when it answered.
fn serve(container: Container) -> i32 {
    std::panic::set_hook(Box::new(|_| {}));
    let memory: Option<u64> = std::env::var("VKHAIR_USD_DECODER_MEMORY")
        .ok()
        .and_then(|m| m.parse().ok());
    limit_self(memory);
    let mut bytes = Vec::new();
    if std::io::stdin().read_to_end(&mut bytes).is_err() {
        return 3;
    }
    let path = Path::new("<stdin>");
    let answer = match super::parse_in_process(&bytes, path, container) {
        Ok(curves) => [OK_MAGIC.as_slice(), &encode(&curves)].concat(),
        Err(ImportError::Usd { problem, .. }) => {
            [ERR_MAGIC.as_slice(), problem.as_bytes()].concat()
        }
        Err(other) => [ERR_MAGIC.as_slice(), other.to_string().as_bytes()].concat(),
    };
    let mut out = std::io::stdout().lock();
    match out.write_all(&answer).and_then(|()| out.flush()) {
        Ok(()) => 0,
        Err(_) => 3,
    }
}

/// Bounds this process's address space to `memory` bytes (when given) and its CPU time to a
/// minute, a backstop behind the parent's wall-clock bound.
#[cfg(unix)]
fn limit_self(memory: Option<u64>) {
    if let Some(m) = memory {
        let _ = rlimit::Resource::AS.set(m, m);
    }
    let _ = rlimit::Resource::CPU.set(60, 60);
}

#[cfg(not(unix))]
fn limit_self(_memory: Option<u64>) {}

/// The curves as bytes: counts, then each attribute's array, little-endian.
fn encode(c: &Imported) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend((c.points.len() as u64).to_le_bytes());
    out.extend((c.strand_offsets.len() as u64).to_le_bytes());
    out.push(c.declared_up as u8);
    for p in &c.points {
        p.to_array()
            .iter()
            .for_each(|x| out.extend(x.to_le_bytes()));
    }
    c.strand_offsets
        .iter()
        .for_each(|o| out.extend(o.to_le_bytes()));
    for t in &c.thickness {
        out.push(t.is_some() as u8);
        out.extend(t.unwrap_or(0.0).to_le_bytes());
    }
    c.transparency
        .iter()
        .for_each(|t| out.extend(t.to_le_bytes()));
    for p in &c.colors {
        p.to_array()
            .iter()
            .for_each(|x| out.extend(x.to_le_bytes()));
    }
    out
}

/// [`encode`]'s inverse; `None` unless the bytes are exactly one encoding.
fn decode(bytes: &[u8]) -> Option<Imported> {
    let mut r = Bytes(bytes);
    let n = usize::try_from(r.u64()?).ok()?;
    let m = usize::try_from(r.u64()?).ok()?;
    // 12 + 5 + 4 + 12 bytes per point: a count the stream cannot hold is a bad stream.
    if n > bytes.len() / 33 || m > bytes.len() / 4 {
        return None;
    }
    let declared_up = r.u8()? != 0;
    let points = (0..n).map(|_| r.vec3()).collect::<Option<Vec<_>>>()?;
    let strand_offsets = (0..m).map(|_| r.u32()).collect::<Option<Vec<_>>>()?;
    let thickness = (0..n)
        .map(|_| {
            let some = r.u8()? != 0;
            let t = r.f32()?;
            Some(some.then_some(t))
        })
        .collect::<Option<Vec<_>>>()?;
    let transparency = (0..n).map(|_| r.f32()).collect::<Option<Vec<_>>>()?;
    let colors = (0..n).map(|_| r.vec3()).collect::<Option<Vec<_>>>()?;
    r.0.is_empty().then_some(Imported {
        points,
        strand_offsets,
        thickness,
        transparency,
        colors,
        declared_up,
    })
}

struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn take<const N: usize>(&mut self) -> Option<[u8; N]> {
        let (head, rest) = self.0.split_first_chunk::<N>()?;
        self.0 = rest;
        Some(*head)
    }
    fn u8(&mut self) -> Option<u8> {
        self.take::<1>().map(|b| b[0])
    }
    fn u32(&mut self) -> Option<u32> {
        self.take().map(u32::from_le_bytes)
    }
    fn u64(&mut self) -> Option<u64> {
        self.take().map(u64::from_le_bytes)
    }
    fn f32(&mut self) -> Option<f32> {
        self.take().map(f32::from_le_bytes)
    }
    fn vec3(&mut self) -> Option<glam::Vec3> {
        Some(glam::Vec3::new(self.f32()?, self.f32()?, self.f32()?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_survive_the_pipe() {
        let c = Imported {
            points: vec![glam::Vec3::new(1.0, -2.0, 3.5), glam::Vec3::ZERO],
            strand_offsets: vec![0, 2],
            thickness: vec![Some(0.1), None],
            transparency: vec![0.0, 0.25],
            colors: vec![glam::Vec3::ONE, glam::Vec3::new(0.1, 0.2, 0.3)],
            declared_up: true,
        };
        let bytes = encode(&c);
        let back = decode(&bytes).unwrap();
        assert_eq!(back.points, c.points);
        assert_eq!(back.strand_offsets, c.strand_offsets);
        assert_eq!(back.thickness, c.thickness);
        assert_eq!(back.transparency, c.transparency);
        assert_eq!(back.colors, c.colors);
        assert!(back.declared_up);
        // Any truncation or extra byte is refused, as is a count the stream cannot hold.
        assert!(decode(&bytes[..bytes.len() - 1]).is_none());
        assert!(decode(&[bytes.as_slice(), &[0]].concat()).is_none());
        let mut huge = bytes.clone();
        huge[..8].copy_from_slice(&u64::MAX.to_le_bytes());
        assert!(decode(&huge).is_none());
    }
}
