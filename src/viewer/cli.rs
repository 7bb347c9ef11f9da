//! `vkhair view` options (parsed by the binary's clap parser) and the scripted-run helpers.

use crate::cli::{number, DeviceArgs, GroomArgs, RenderOptions};
use crate::gpu::PresentMode;
use crate::render::RenderSettings;
use std::path::PathBuf;
use std::str::FromStr;

/// Scene time advanced per frame in a scripted run (`--frames`), seconds: frame `i` shows
/// `--time + i / 60`, whatever the real frame rate, so its light position is reproducible.
pub const SCRIPT_TIME_STEP: f32 = 1.0 / 60.0;

/// Open a window and fly around the groom; every mode switches live by key (F1 lists them).
#[derive(Debug, Clone, clap::Args)]
#[command(next_help_heading = "Viewer")]
pub struct ViewArgs {
    /// Presentation: falls back to fifo (vsync) when unsupported.
    #[arg(long, default_value = "fifo")]
    pub present_mode: PresentMode,
    /// Scripted run: render N frames, then exit. Frame i shows time --time + i/60 s.
    #[arg(long, allow_negative_numbers = true, value_parser = number::count(1u32..=100_000_000, "frames"))]
    pub frames: Option<u32>,
    /// With --frames: save the last frame (as presented) to this PNG.
    #[arg(long, value_parser = crate::cli::parse_png_out)]
    pub screenshot: Option<PathBuf>,
    /// With --frames: resize the window to WxH before frame F, e.g. 320x200@10.
    #[arg(long)]
    pub script_resize: Option<ScriptResize>,
    /// With --frames: a resize storm of N cycles first (resize to varying sizes, 1x1 included,
    /// then minimize and restore), ending at --width x --height; --frames count after it.
    #[arg(long, allow_negative_numbers = true, value_parser = number::count(1u32..=100_000, "resizes"))]
    pub script_storm: Option<u32>,
    /// Frame-time budget while the camera moves, milliseconds: moving frames drop MSAA, then
    /// resolution, then follow strands and segments, to the first setting measured to fit;
    /// the full frame is drawn again once the camera stops. 0 turns it off.
    #[arg(long, default_value_t = super::budget::DEFAULT_BUDGET_MS, value_parser = budget_parser)]
    pub budget_ms: f32,
    /// With --frames: the camera flies forward during the first N frames (at the fixed time
    /// step, so the run is reproducible), which counts as moving for --budget-ms.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = number::count(0u32..=100_000_000, "frames"))]
    pub script_fly: u32,
    /// Start without the text overlay (O toggles it).
    #[arg(long)]
    pub no_overlay: bool,
    /// The groom, its head and import options.
    #[command(flatten)]
    pub scene: GroomArgs,
    /// The device.
    #[command(flatten)]
    pub device: DeviceArgs,
    /// The settings at start (T cycles the technique, and the other keys their modes).
    #[command(flatten)]
    pub render: RenderOptions,
}

fn budget_parser(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(ms) if ms.is_finite() && ms >= 0.0 => Ok(ms),
        _ => Err(format!(
            "`{s}` is not a frame time in milliseconds (0 turns the budget off)"
        )),
    }
}

impl Default for ViewArgs {
    /// The command-line defaults: what `vkhair` with no arguments opens.
    fn default() -> Self {
        crate::cli::defaults()
    }
}

impl ViewArgs {
    /// The render settings at start. Out-of-range options are reported by `validate`, which
    /// `run` calls first (they are the defaults here).
    pub fn settings(&self) -> RenderSettings {
        self.render.settings().unwrap_or_default()
    }

    /// The window's size at start.
    pub fn size(&self) -> (u32, u32) {
        (self.render.frame.width, self.render.frame.height)
    }

    /// Checks what clap cannot: the scripted options need `--frames`, and the resize must
    /// happen within the run.
    pub fn validate(&self) -> Result<(), String> {
        self.render.settings()?;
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
        self.render.frame.time + index as f32 * SCRIPT_TIME_STEP
    }
}

/// `WxH@F`: resize the window to W x H pixels before frame F (0-based) of a scripted run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScriptResize {
    /// New window width, pixels.
    pub width: u32,
    /// New window height, pixels.
    pub height: u32,
    /// The frame before which the window is resized (0-based).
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
        // The thesis technique, shaded and shadowed, as `vkhair render` draws by default.
        assert_eq!(ViewArgs::default().settings(), RenderSettings::default());
        let mut a = ViewArgs::default();
        a.render.frame.time = 1.5;
        assert_eq!(a.script_time(0), 1.5);
        assert!((a.script_time(30) - 2.0).abs() < 1e-6);
    }
}
