//! CPU scene data: meshes, the procedural head, camera and light. No Vulkan here.

pub mod camera;
pub mod head;
pub mod light;
pub mod mesh;

use crate::hair::Groom;
use glam::Vec3;
use mesh::Mesh;

/// What one frame shows: an optional head mesh and a groom.
#[derive(Debug, Clone)]
pub struct Scene {
    pub head: Option<Mesh>,
    pub groom: Groom,
}

impl Scene {
    /// `count` guide strands picked from the groom, with their growth mesh (see `hair::prep`).
    pub fn guides(
        &self,
        count: usize,
    ) -> Result<crate::hair::follow::GuideSet, crate::hair::prep::PrepError> {
        // Keep the groom's own thickness: the renderer's ribbons fade with their width, and a
        // taper to zero would make the lower half of every follow strand vanish.
        let params = crate::hair::prep::PrepParams {
            guides: count,
            taper_start: 1.0,
            ..Default::default()
        };
        let prepared = crate::hair::prep::prep(&self.groom, &params, None)?;
        Ok(crate::hair::follow::GuideSet::from_prepared(&prepared))
    }

    /// Bounds of the head and the groom together; a unit box around the origin when empty.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let hair = self.groom.bounds();
        let head = self
            .head
            .as_ref()
            .filter(|m| !m.positions.is_empty())
            .map(|m| m.bounds());
        match (hair, head) {
            (Some((a, b)), Some((c, d))) => (a.min(c), b.max(d)),
            (Some(x), None) | (None, Some(x)) => x,
            (None, None) => (Vec3::splat(-1.0), Vec3::splat(1.0)),
        }
    }
}

/// Where the committed default scene lives (made by `vkhair generate`).
pub fn default_asset_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets")
}

/// File names of the default scene inside [`default_asset_dir`].
pub const DEFAULT_HAIR: &str = "default.hair";
pub const DEFAULT_HEAD: &str = "head.obj";

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error(transparent)]
    Hair(#[from] crate::hair::HairError),
    #[error(transparent)]
    Import(#[from] crate::hair::import::ImportError),
    #[error(transparent)]
    Mesh(#[from] mesh::MeshError),
}

/// Loads `hair` (with `head` if given). With neither, loads the committed default scene, or
/// generates it in memory when the assets are not there (an installed binary).
pub fn load_scene(
    hair: Option<&std::path::Path>,
    head: Option<&std::path::Path>,
) -> Result<Scene, SceneError> {
    load_scene_with(hair, head, &crate::hair::import::ImportOptions::default())
}

/// [`load_scene`], reading `hair` in any format `hair::import::read_groom` knows, with `options`
/// (scale, up axis) applied to it; the default scene ignores `options`.
pub fn load_scene_with(
    hair: Option<&std::path::Path>,
    head: Option<&std::path::Path>,
    options: &crate::hair::import::ImportOptions,
) -> Result<Scene, SceneError> {
    let head = head.map(mesh::Mesh::load_obj).transpose()?;
    if let Some(hair) = hair {
        return Ok(Scene {
            head,
            groom: crate::hair::import::read_groom_with(hair, options)?.0,
        });
    }
    let dir = default_asset_dir();
    let (hair_path, head_path) = (dir.join(DEFAULT_HAIR), dir.join(DEFAULT_HEAD));
    if hair_path.exists() {
        let head = match head {
            Some(h) => Some(h),
            None if head_path.exists() => Some(mesh::Mesh::load_obj(&head_path)?),
            None => None,
        };
        return Ok(Scene {
            head,
            groom: crate::hair::import::read_groom(&hair_path)?.0,
        });
    }
    log::warn!(
        "{} not found: generating the default scene in memory",
        hair_path.display()
    );
    let (shape, groom) = default_scene_data(&crate::hair::generate::GroomParams::default());
    Ok(Scene {
        head: Some(head.unwrap_or_else(|| shape.mesh(HEAD_RESOLUTION))),
        groom,
    })
}

/// Mesh resolution of the committed head (see `HeadShape::mesh`).
pub const HEAD_RESOLUTION: usize = head::DEFAULT_MESH_RESOLUTION;

/// The default head shape and a groom generated on it.
pub fn default_scene_data(params: &crate::hair::generate::GroomParams) -> (head::HeadShape, Groom) {
    let shape = head::HeadShape::default();
    let groom = crate::hair::generate::generate_groom(&shape, params);
    (shape, groom)
}
