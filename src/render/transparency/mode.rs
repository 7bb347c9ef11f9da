//! How hair fragments are combined: the choice, and what it needs of the device.

use crate::gpu::{DeviceInfo, GpuError};
use crate::render::Result;
use clap::ValueEnum;

/// How hair fragments are combined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, ValueEnum)]
pub enum Transparency {
    /// Strands at least a pixel wide, depth tested and blended in draw order (MSAA for smooth
    /// edges).
    #[default]
    Opaque,
    /// Analytic coverage as alpha, weighted blended order-independent transparency (McGuire &
    /// Bavoil 2013): accumulation and revealage targets composited over the head. One sample.
    Wboit,
    /// Analytic coverage as alpha, per-pixel linked lists resolved as a k-buffer (TressFX): the
    /// 8 nearest fragments of a pixel sorted and blended exactly, the farther ones
    /// order-independently under them, node memory bounded (`RenderSettings::kbuffer_nodes`).
    /// One sample; needs `fragmentStoresAndAtomics`.
    #[value(name = "kbuffer")]
    KBuffer,
}

impl Transparency {
    pub const ALL: [Transparency; 3] = [
        Transparency::Opaque,
        Transparency::Wboit,
        Transparency::KBuffer,
    ];

    /// `frame.oit.x` in the shaders.
    pub fn index(self) -> u32 {
        self as u32
    }

    /// Whether strands draw their analytic coverage as alpha (not widened to a pixel).
    pub fn coverage(self) -> bool {
        self != Transparency::Opaque
    }

    /// An error naming the missing feature when this device cannot draw the mode.
    pub fn check_device(self, info: &DeviceInfo) -> Result<()> {
        if self == Transparency::KBuffer && !info.fragment_stores {
            return Err(GpuError::Unsupported {
                device: info.name.clone(),
                feature: "fragmentStoresAndAtomics",
                what: "the `kbuffer` transparency mode".into(),
                alternative: "`--transparency wboit` or `opaque` run without it".into(),
            }
            .into());
        }
        Ok(())
    }
}

display_as_value_name!(Transparency);
