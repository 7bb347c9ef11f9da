//! The command line's options, each declared once and flattened into every command that takes
//! it: the groom and head ([`GroomArgs`]), the device ([`DeviceArgs`]), and the render options
//! ([`RenderOptions`]: the frame, the technique and the hair's options in groups). `vkhair
//! render`, `view`, `bench`, `fidelity` and `aa-error` share them, so a flag reads and behaves
//! the same in each; a command with other defaults (a smaller frame, one MSAA sample) says so
//! with clap's `mut_arg`.

mod device;
mod hair;
pub mod number;
mod scene;

pub use device::{parse_vulkan, DeviceArgs};
pub use hair::{
    FrameArgs, GuideArgs, HairOptions, RenderOptions, ShadingArgs, ShadowArgs, SimArgs, StrandArgs,
    TransparencyArgs,
};
pub use scene::{FollowArgs, GroomArgs, ImportArgs};

/// Parses `--msaa`: 1 or 4, the sample counts every Vulkan device has.
pub fn parse_msaa(s: &str) -> Result<u32, String> {
    match s {
        "1" => Ok(1),
        "4" => Ok(4),
        _ => Err(format!(
            "`{s}` is not 1 or 4 (the sample counts every Vulkan device supports)"
        )),
    }
}

/// Parses a PNG to be written (`--out frame.png`), checked before any work: a `.png` name, not
/// a folder, in a folder that exists.
pub fn parse_png_out(s: &str) -> Result<std::path::PathBuf, String> {
    let path = std::path::PathBuf::from(s);
    if path.is_dir() {
        return Err(format!(
            "{s} is a folder; name the PNG to write, e.g. {s}/frame.png"
        ));
    }
    let png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !png {
        return Err(format!("{s}: the frame is written as PNG; name it *.png"));
    }
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => {
            Err(format!("{}: no such folder", dir.display()))
        }
        _ => Ok(path),
    }
}

/// The defaults of an options struct: what the command line gives when nothing is typed.
pub fn defaults<T: clap::Args + clap::FromArgMatches>() -> T {
    let command = T::augment_args(clap::Command::new("vkhair"));
    let matches = command
        .try_get_matches_from(["vkhair"])
        .expect("every option has a default");
    T::from_arg_matches(&matches).expect("the defaults parse")
}
