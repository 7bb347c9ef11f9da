//! `vkhair view` options (parsed by the binary's clap parser) and the scripted-run helpers.

use crate::gpu::{DeviceSelector, PresentMode, Validation};
use crate::render::{RenderSettings, Technique};
use clap::builder::{PossibleValuesParser, TypedValueParser};
use std::path::PathBuf;
use std::str::FromStr;

/// Scene time advanced per frame in a scripted run (`--frames`), seconds: frame `i` shows
/// `--time + i / 60`, whatever the real frame rate, so its light position is reproducible.
pub const SCRIPT_TIME_STEP: f32 = 1.0 / 60.0;

/// Open a window and fly around the groom; every mode switches live by key (F1 lists them).
#[derive(Debug, Clone, clap::Args)]
pub struct ViewArgs {
    /// Groom file (.hair). Default: the built-in scene.
    #[arg(long)]
    pub hair: Option<PathBuf>,
    /// Head mesh (.obj). Default: the built-in head with the built-in groom, none otherwise.
    #[arg(long)]
    pub head: Option<PathBuf>,
    /// Window width, pixels.
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Window height, pixels.
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Hair technique at start (T cycles through all of them).
    #[arg(long, default_value = "tess")]
    pub technique: Technique,
    /// MSAA samples (1 or 4).
    #[arg(long, default_value_t = 4, value_parser = msaa_parser())]
    pub msaa: u32,
    /// Presentation: fifo (vsync), mailbox or immediate; falls back to fifo when unsupported.
    #[arg(long, default_value = "fifo")]
    pub present_mode: PresentMode,
    /// Scene time of the first frame, seconds (drives the orbiting light).
    #[arg(long, default_value_t = 0.0)]
    pub time: f32,
    /// Scripted run: render N frames, then exit. Frame i shows time --time + i/60 s.
    #[arg(long)]
    pub frames: Option<u32>,
    /// With --frames: save the last frame (as presented) to this PNG.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// With --frames: resize the window to WxH before frame F, e.g. 320x200@10.
    #[arg(long)]
    pub script_resize: Option<ScriptResize>,
    /// With --frames: a resize storm of N cycles first (resize to varying sizes, 1x1 included,
    /// then minimize and restore), ending at --width x --height; --frames count after it.
    #[arg(long)]
    pub script_storm: Option<u32>,
    /// Frame-time budget while the camera moves, milliseconds: moving frames drop MSAA, then
    /// resolution, then follow strands and segments, to the first setting measured to fit;
    /// the full frame is drawn again once the camera stops. 0 turns it off.
    #[arg(long, default_value_t = super::budget::DEFAULT_BUDGET_MS, value_parser = budget_parser)]
    pub budget_ms: f32,
    /// With --frames: the camera flies forward during the first N frames (at the fixed time
    /// step, so the run is reproducible), which counts as moving for --budget-ms.
    #[arg(long, default_value_t = 0)]
    pub script_fly: u32,
    /// Start without the text overlay (O toggles it).
    #[arg(long)]
    pub no_overlay: bool,
    /// Vulkan device: index or name substring (also VKHAIR_DEVICE).
    #[arg(long)]
    pub device: Option<String>,
    /// Use the device as Vulkan 1.1, 1.2 or 1.3 at most (+khr: with the 1.3 features as
    /// extensions), as a device of that version would be (also VKHAIR_VULKAN).
    #[arg(long, value_parser = crate::cli::parse_vulkan)]
    pub vulkan: Option<crate::gpu::VulkanCap>,
    /// Load the Khronos validation layer (default: on in debug builds when installed); any
    /// validation message makes the exit status 1.
    #[arg(long)]
    pub validation: bool,
    #[command(flatten)]
    pub import: crate::cli::ImportArgs,
    #[command(flatten)]
    pub hair_options: crate::cli::HairArgs,
}

fn budget_parser(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(ms) if ms.is_finite() && ms >= 0.0 => Ok(ms),
        _ => Err(format!(
            "`{s}` is not a frame time in milliseconds (0 turns the budget off)"
        )),
    }
}

fn msaa_parser() -> impl TypedValueParser<Value = u32> {
    PossibleValuesParser::new(["1", "4"]).try_map(|s| s.parse::<u32>())
}

impl Default for ViewArgs {
    /// The command-line defaults: what `vkhair` with no arguments opens.
    fn default() -> Self {
        #[derive(clap::Parser)]
        struct Wrapper {
            #[command(flatten)]
            args: ViewArgs,
        }
        <Wrapper as clap::Parser>::parse_from(["vkhair"]).args
    }
}

impl ViewArgs {
    /// The render settings at start: window size, technique, MSAA, time and the hair options.
    pub fn settings(&self) -> RenderSettings {
        let mut s = RenderSettings {
            width: self.width,
            height: self.height,
            time: self.time,
            technique: self.technique,
            samples: self.msaa,
            ..RenderSettings::default()
        };
        // Out-of-range options are reported by `validate`, which `run` calls first.
        let _ = self.hair_options.apply(&mut s);
        s
    }

    pub fn device(&self) -> DeviceSelector {
        DeviceSelector::from_arg_or_env(self.device.as_deref())
    }

    pub fn validation(&self) -> Validation {
        if self.validation {
            Validation::Required
        } else if cfg!(debug_assertions) {
            Validation::IfAvailable
        } else {
            Validation::Off
        }
    }

    /// Checks what clap cannot: the scripted options need `--frames`, and the resize must
    /// happen within the run.
    pub fn validate(&self) -> Result<(), String> {
        self.hair_options.apply(&mut RenderSettings::default())?;
        match (self.frames, self.script_resize) {
            (Some(0), _) => Err("--frames must be at least 1".into()),
            (None, _)
                if self.screenshot.is_some()
                    || self.script_resize.is_some()
                    || self.script_storm.is_some()
                    || self.script_fly > 0 =>
            {
                Err(
                    "--screenshot, --script-resize, --script-storm and --script-fly need --frames N (a scripted run)"
                        .into(),
                )
            }
            (_, Some(_)) if self.script_storm.is_some() => {
                Err("--script-resize and --script-storm exclude each other".into())
            }
            (Some(n), Some(r)) if r.at_frame >= n => Err(format!(
                "--script-resize at frame {} never happens in a run of {n} frames",
                r.at_frame
            )),
            _ => Ok(()),
        }
    }

    /// Scene time of scripted frame `index`.
    pub fn script_time(&self, index: u32) -> f32 {
        self.time + index as f32 * SCRIPT_TIME_STEP
    }
}

/// `WxH@F`: resize the window to W x H pixels before frame F (0-based) of a scripted run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScriptResize {
    pub width: u32,
    pub height: u32,
    pub at_frame: u32,
}

impl FromStr for ScriptResize {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("`{s}` is not WxH@FRAME (e.g. 320x200@10)");
        let (size, frame) = s.split_once('@').ok_or_else(bad)?;
        let (w, h) = size.split_once(['x', 'X']).ok_or_else(bad)?;
        let num = |v: &str| v.trim().parse::<u32>().map_err(|_| bad());
        let r = ScriptResize {
            width: num(w)?,
            height: num(h)?,
            at_frame: num(frame)?,
        };
        if !(1..=16384).contains(&r.width) || !(1..=16384).contains(&r.height) {
            return Err(format!(
                "`{s}`: the size must be 1 to 16384 pixels per side"
            ));
        }
        Ok(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn script_resize_parses() {
        assert_eq!(
            "320x200@10".parse(),
            Ok(ScriptResize {
                width: 320,
                height: 200,
                at_frame: 10
            })
        );
        assert_eq!("64X48@0".parse::<ScriptResize>().map(|r| r.height), Ok(48));
        for bad in ["320x200", "320@10", "ax2@1", "0x10@1", "10x10@-1"] {
            assert!(bad.parse::<ScriptResize>().is_err(), "{bad}");
        }
    }

    #[test]
    fn scripted_options_need_frames() {
        let base = ViewArgs::default();
        assert!(base.validate().is_ok());
        let shot = ViewArgs {
            screenshot: Some("a.png".into()),
            ..base.clone()
        };
        assert!(shot.validate().unwrap_err().contains("--frames"));
        assert!(ViewArgs {
            frames: Some(3),
            ..shot
        }
        .validate()
        .is_ok());
        let resize = ScriptResize {
            width: 8,
            height: 8,
            at_frame: 5,
        };
        let late = ViewArgs {
            frames: Some(5),
            script_resize: Some(resize),
            ..base.clone()
        };
        assert!(late.validate().unwrap_err().contains("never happens"));
        assert!(ViewArgs {
            frames: Some(0),
            ..base
        }
        .validate()
        .is_err());
    }

    #[test]
    fn defaults_match_the_render_defaults_and_time_steps_are_fixed() {
        let a = ViewArgs::default();
        let s = a.settings();
        // The thesis technique, shaded and shadowed, as `vkhair render` draws by default.
        assert_eq!(
            (s.width, s.height, s.technique, s.samples),
            (1280, 720, Technique::Tess, 4)
        );
        assert_eq!(s.shadows.mode, crate::render::ShadowMode::Pcf);
        assert_eq!(s.shading, crate::render::ShadingModel::KajiyaKay);
        let a = ViewArgs {
            time: 1.5,
            ..ViewArgs::default()
        };
        assert_eq!(a.script_time(0), 1.5);
        assert!((a.script_time(30) - 2.0).abs() < 1e-6);
    }
}
