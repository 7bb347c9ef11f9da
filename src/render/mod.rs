//! Render passes built from safe `gpu` types, and the frame that strings them together.

mod brute_pass;
mod frame;
mod head_pass;
mod offscreen;
mod renderer;
mod targets;

pub use frame::{FrameState, FrameUniforms};
pub use offscreen::{render_offscreen, OffscreenFrame};
pub use renderer::Renderer;
pub use targets::{RenderTargets, TargetFormats};

use crate::gpu::GpuError;
use std::fmt;
use std::str::FromStr;

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(transparent)]
    Gpu(#[from] GpuError),
    #[error("{0}")]
    Invalid(String),
}

pub type Result<T, E = RenderError> = std::result::Result<T, E>;

/// How the groom is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Technique {
    /// Every strand as a line strip, all strands in one indexed draw with primitive restart.
    Brute,
    /// Every strand as a line strip, one draw call per strand (the thesis's chapter 3 loop).
    BrutePerStrand,
}

impl Technique {
    pub const ALL: [Technique; 2] = [Technique::Brute, Technique::BrutePerStrand];

    pub fn name(self) -> &'static str {
        match self {
            Technique::Brute => "brute",
            Technique::BrutePerStrand => "brute-per-strand",
        }
    }
}

impl fmt::Display for Technique {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Technique {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Technique::ALL
            .into_iter()
            .find(|t| t.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = Technique::ALL.iter().map(|t| t.name()).collect();
                format!("unknown technique `{s}` (expected one of: {})", names.join(", "))
            })
    }
}

/// Settings of one rendered image.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    /// Scene time in seconds: drives the orbiting light.
    pub time: f32,
    pub technique: Technique,
    /// MSAA samples: 1 or 4.
    pub samples: u32,
}

impl RenderSettings {
    /// Checks the image size (1..=16384 per side) and the sample count.
    pub fn validate(&self) -> Result<()> {
        let ok = |v: u32| (1..=16384).contains(&v);
        if !ok(self.width) || !ok(self.height) {
            return Err(RenderError::Invalid(format!(
                "image size {} x {} is out of range (1 to 16384 pixels per side)",
                self.width, self.height
            )));
        }
        if !matches!(self.samples, 1 | 4) {
            return Err(RenderError::Invalid(format!("{} MSAA samples: use 1 or 4", self.samples)));
        }
        Ok(())
    }
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings { width: 1280, height: 720, time: 0.0, technique: Technique::Brute, samples: 4 }
    }
}
