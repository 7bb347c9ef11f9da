//! The renderer's errors.

use crate::gpu::GpuError;

/// Everything that can fail while building or drawing a frame.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// A Vulkan call, a resource or a device feature.
    #[error(transparent)]
    Gpu(#[from] GpuError),
    /// Picking the guide strands or building the growth mesh.
    #[error(transparent)]
    Prep(#[from] crate::hair::prep::PrepError),
    /// Loading the scene's files.
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    /// Settings that do not go together, or a request the technique cannot draw.
    #[error("{0}")]
    Invalid(String),
}

/// The renderer's results.
pub type Result<T, E = RenderError> = std::result::Result<T, E>;
