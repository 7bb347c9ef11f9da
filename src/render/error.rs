//! The renderer's errors.

use crate::gpu::GpuError;

/// Everything that can fail while building or drawing a frame.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(transparent)]
    Gpu(#[from] GpuError),
    #[error(transparent)]
    Prep(#[from] crate::hair::prep::PrepError),
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    /// Settings that do not go together, or a request the technique cannot draw.
    #[error("{0}")]
    Invalid(String),
}

pub type Result<T, E = RenderError> = std::result::Result<T, E>;
