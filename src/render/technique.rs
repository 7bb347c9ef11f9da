//! The techniques a user picks from. Each lives in a folder of its own under `render/` (and
//! `glsl/`) and implements [`HairTechnique`]; [`Technique::room`] is the list. Adding a
//! technique: its folder, a variant here and its line in [`Technique::room`].

use crate::gpu::{DeviceInfo, GpuError};
use crate::render::error::Result;
use crate::render::hair_technique::HairTechnique;
use crate::render::{brute, compute_strands, guides, raster, tess};
use clap::ValueEnum;

/// How the groom is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, ValueEnum)]
pub enum Technique {
    /// Every strand as a line strip, all strands in one indexed draw with primitive restart.
    Brute,
    /// Every strand as a line strip, one draw call per strand (the thesis's chapter 3 loop).
    BrutePerStrand,
    /// Only the guide strands, as camera-facing ribbons from the geometry shader (chapter 5).
    Guides,
    /// Guides as tessellated B-spline isolines generating follow strands, drawn as ribbons
    /// (chapter 6).
    Tess,
    /// The tess technique's isolines rasterized as lines: no geometry shader, for strands one
    /// or two pixels wide.
    TessLines,
    /// Follow strands generated once per frame in compute, drawn as hardware line strips.
    Lines,
    /// Follow strands generated once per frame in compute, drawn as camera-facing ribbons
    /// expanded in the vertex shader (no geometry shader).
    Ribbons,
    /// Follow strands generated in compute, rasterized in compute as one-pixel lines and
    /// shaded once per covered pixel: no fixed-function rasterizer for the main pass's hair.
    Raster,
}

display_as_value_name!(Technique);

impl Technique {
    /// Every technique, in the command line's order.
    pub const ALL: [Technique; 8] = [
        Technique::Brute,
        Technique::BrutePerStrand,
        Technique::Guides,
        Technique::Tess,
        Technique::TessLines,
        Technique::Lines,
        Technique::Ribbons,
        Technique::Raster,
    ];

    /// The folder that implements it.
    pub(crate) fn room(self) -> &'static dyn HairTechnique {
        match self {
            Technique::Brute => &brute::Brute { per_strand: false },
            Technique::BrutePerStrand => &brute::Brute { per_strand: true },
            Technique::Guides => &guides::Guides,
            Technique::Tess => &tess::Tess { ribbons: true },
            Technique::TessLines => &tess::Tess { ribbons: false },
            Technique::Lines => &compute_strands::ComputeStrands::LINES,
            Technique::Ribbons => &compute_strands::ComputeStrands::RIBBONS,
            Technique::Raster => &raster::Raster,
        }
    }

    /// Whether the technique draws guide strands (and so needs `Scene::guides`).
    pub fn uses_guides(self) -> bool {
        self.room().needs_guides()
    }

    /// Whether its main pass can write fibers for per-pixel shading (`ShadingRate::Pixel`): it
    /// rasterizes through the fixed-function pipeline and shades per fragment otherwise.
    pub fn writes_fibers(self) -> bool {
        self.room().writes_fibers()
    }

    /// Whether `--smooth-lines` smooths the technique's lines: those drawing line strips.
    pub fn smooths_lines(self) -> bool {
        self.room().smooths_lines()
    }

    /// Whether the technique draws follow strands generated from the guides (and so honours
    /// `StrandSettings`: count, segments, interpolation, and the simulation).
    pub fn draws_follow_strands(self) -> bool {
        self.room().draws_follow_strands()
    }

    /// The optional device feature the technique cannot run without, when `info` lacks it.
    pub fn required_feature(self, info: &DeviceInfo) -> Option<&'static str> {
        self.room().missing_feature(info)
    }

    /// An error naming the missing feature, and what runs instead, when this device cannot
    /// run the technique.
    pub fn check_device(self, info: &DeviceInfo) -> Result<()> {
        let Some(feature) = self.required_feature(info) else {
            return Ok(());
        };
        let runs: Vec<String> = Technique::ALL
            .iter()
            .filter(|t| t.required_feature(info).is_none())
            .enumerate()
            .map(|(i, t)| match i {
                0 => format!("`--technique {t}`"),
                _ => format!("`{t}`"),
            })
            .collect();
        let alternative = match runs.split_last() {
            None => "no technique runs without it".to_string(),
            Some((last, [])) => format!("{last} runs without it"),
            Some((last, rest)) => format!("{} or {last} run without it", rest.join(", ")),
        };
        Err(GpuError::Unsupported {
            device: info.name.clone(),
            feature,
            what: format!("the `{self}` technique"),
            alternative,
        }
        .into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_list_is_every_variant_with_its_command_line_name() {
        assert_eq!(Technique::ALL.as_slice(), Technique::value_variants());
        let names: Vec<String> = Technique::ALL.iter().map(|t| t.to_string()).collect();
        assert_eq!(
            names,
            [
                "brute",
                "brute-per-strand",
                "guides",
                "tess",
                "tess-lines",
                "lines",
                "ribbons",
                "raster"
            ]
        );
    }
}
