//! Optional device features, masking them for tests, and the validation layer's extra checks.

use super::error::GpuError;
use super::Result;
use ash::vk;

/// Environment variable naming features to hide from the device, comma-separated (see
/// [`FeatureMask::parse`]). Meant for tests of degraded devices on a device that has everything.
pub const MASK_ENV: &str = "VKHAIR_MASK_FEATURES";

/// Device features to treat as absent even when the device has them, so the code paths of a
/// weaker device can be tested on a complete one. All `false` (nothing hidden) by default.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FeatureMask {
    /// `tessellationShader`: the `tess` technique.
    pub tessellation: bool,
    /// `geometryShader`: the `guides` and `tess` techniques (camera-facing ribbons).
    pub geometry: bool,
    /// `VK_EXT_line_rasterization` (`--smooth-lines`).
    pub line_rasterization: bool,
    /// `pipelineStatisticsQuery`: the benchmark's and the tests' invocation counters.
    pub pipeline_statistics: bool,
    /// `shaderInt64` + `shaderBufferInt64Atomics`: the `raster` technique.
    pub int64_atomics: bool,
    /// A `maxTexelBufferElements` above the minimum Vulkan requires (65,536): texel views of
    /// larger buffers fall back to storage-buffer reads.
    pub large_texel_buffers: bool,
}

impl FeatureMask {
    /// The names [`FeatureMask::parse`] accepts, one per field, in field order.
    pub const NAMES: [&'static str; 6] = [
        "tessellation",
        "geometry",
        "line-rasterization",
        "pipeline-statistics",
        "int64-atomics",
        "large-texel-buffers",
    ];

    /// Parses a comma-separated list of [`FeatureMask::NAMES`] (empty: nothing hidden).
    pub fn parse(s: &str) -> Result<FeatureMask> {
        let mut mask = FeatureMask::default();
        for name in s.split(',').map(str::trim).filter(|n| !n.is_empty()) {
            let flag = match name {
                "tessellation" => &mut mask.tessellation,
                "geometry" => &mut mask.geometry,
                "line-rasterization" => &mut mask.line_rasterization,
                "pipeline-statistics" => &mut mask.pipeline_statistics,
                "int64-atomics" => &mut mask.int64_atomics,
                "large-texel-buffers" => &mut mask.large_texel_buffers,
                _ => {
                    return Err(GpuError::Invalid(format!(
                        "{MASK_ENV}: unknown feature `{name}` (expected {})",
                        Self::NAMES.join(", ")
                    )))
                }
            };
            *flag = true;
        }
        Ok(mask)
    }

    /// This mask plus whatever [`MASK_ENV`] names.
    pub fn with_env(self) -> Result<FeatureMask> {
        let env = match std::env::var(MASK_ENV) {
            Ok(v) => FeatureMask::parse(&v)?,
            Err(_) => FeatureMask::default(),
        };
        Ok(FeatureMask {
            tessellation: self.tessellation || env.tessellation,
            geometry: self.geometry || env.geometry,
            line_rasterization: self.line_rasterization || env.line_rasterization,
            pipeline_statistics: self.pipeline_statistics || env.pipeline_statistics,
            int64_atomics: self.int64_atomics || env.int64_atomics,
            large_texel_buffers: self.large_texel_buffers || env.large_texel_buffers,
        })
    }

    /// Whether anything is hidden.
    pub fn any(&self) -> bool {
        *self != FeatureMask::default()
    }
}

/// The optional features of a device as vkhair uses them, after the mask.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Optional {
    /// `tessellationShader`: the `tess` technique.
    pub tessellation: bool,
    /// `geometryShader`: the `guides` and `tess` techniques.
    pub geometry: bool,
    /// `VK_EXT_line_rasterization` with `smoothLines`.
    pub smooth_lines: bool,
    /// `pipelineStatisticsQuery`: invocation counters in benchmarks and tests.
    pub pipeline_statistics: bool,
    /// `shaderInt64` and `shaderBufferInt64Atomics`: the `raster` technique.
    pub int64_atomics: bool,
}

impl Optional {
    /// `int64_atomics`: the device has `shaderInt64` and `shaderBufferInt64Atomics` (core 1.2
    /// or VK_KHR_shader_atomic_int64, as probed); `smooth_lines`: `VK_EXT_line_rasterization`'s
    /// `smoothLines`, as probed.
    pub(crate) fn new(
        f: &vk::PhysicalDeviceFeatures,
        int64_atomics: bool,
        smooth_lines: bool,
        mask: &FeatureMask,
    ) -> Optional {
        Optional {
            tessellation: f.tessellation_shader == vk::TRUE && !mask.tessellation,
            geometry: f.geometry_shader == vk::TRUE && !mask.geometry,
            smooth_lines: smooth_lines && !mask.line_rasterization,
            pipeline_statistics: f.pipeline_statistics_query == vk::TRUE
                && !mask.pipeline_statistics,
            int64_atomics: int64_atomics && f.shader_int64 == vk::TRUE && !mask.int64_atomics,
        }
    }

    /// One line for the log: what is missing that vkhair can use, and what that costs.
    pub fn missing_summary(&self) -> Option<String> {
        let mut missing = Vec::new();
        if !self.tessellation {
            missing.push("tessellationShader (the `tess` technique is unavailable)");
        }
        if !self.geometry {
            missing.push("geometryShader (the `guides` and `tess` techniques are unavailable)");
        }
        if !self.pipeline_statistics {
            missing.push("pipelineStatisticsQuery (no invocation counters in benchmarks)");
        }
        if !self.int64_atomics {
            missing.push("shaderBufferInt64Atomics (the `raster` technique is unavailable)");
        }
        // VK_EXT_line_rasterization is not listed: only the opt-in `--smooth-lines` needs it,
        // which says so when chosen (the info log names it).
        (!missing.is_empty()).then(|| format!("the device lacks {}", missing.join("; ")))
    }
}

/// The validation layer's checks beyond core validation that a validated context enables.
/// Synchronization validation is always on: lavapipe executes commands in order, so a missing
/// barrier only shows as a hazard report here (a GPU shows it as flicker or corruption).
/// Best practices is opt-in (`VKHAIR_BEST_PRACTICES=1`) for reviews: some of its advice is
/// knowingly not followed (see the README's "Validation" section), so it cannot gate tests.
pub(crate) fn validation_features() -> Vec<vk::ValidationFeatureEnableEXT> {
    let mut enables = vec![vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
    if std::env::var("VKHAIR_BEST_PRACTICES").as_deref() == Ok("1") {
        enables.push(vk::ValidationFeatureEnableEXT::BEST_PRACTICES);
    }
    enables
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mask_names_parse_and_unknown_ones_fail() {
        let m = FeatureMask::parse("tessellation, pipeline-statistics").unwrap();
        assert!(m.tessellation && m.pipeline_statistics && !m.geometry && !m.line_rasterization);
        assert_eq!(FeatureMask::parse("").unwrap(), FeatureMask::default());
        let all = FeatureMask::parse(&FeatureMask::NAMES.join(",")).unwrap();
        assert!(all.tessellation && all.geometry && all.line_rasterization);
        assert!(all.int64_atomics && all.large_texel_buffers);
        let e = FeatureMask::parse("tesselation").unwrap_err().to_string();
        assert!(e.contains("unknown feature `tesselation`"), "{e}");
    }
}
