//! CPU scene data: what one frame shows (a head mesh and a groom), its camera and light. No
//! Vulkan here.

pub mod camera;
pub mod light;

use crate::geometry::{head, mesh, mesh::Mesh};
use crate::hair::Groom;
use glam::Vec3;

/// What one frame shows: an optional head mesh and a groom.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The head (or other growth surface) drawn under the hair; `None`: the groom alone.
    pub head: Option<Mesh>,
    /// The strands to render.
    pub groom: Groom,
    /// For a TressFX groom: what its files held (guide strands, sections) and the follow
    /// hairs and width vkhair gave them.
    pub tressfx: Option<crate::hair::tressfx::TressFxGroom>,
}

impl Scene {
    /// The groom in a few words for summary lines: `11140 strands, 356480 points`, and for a
    /// TressFX groom what its files held: `(2228 TressFX guide strands, 4 follow hairs each)`.
    pub fn describe(&self) -> String {
        let g = &self.groom;
        let mut s = format!("{} strands, {} points", g.strand_count(), g.point_count());
        if let Some(t) = &self.tressfx {
            match t.sections.as_slice() {
                [one] => {
                    s += &format!(
                        " ({} TressFX guide strands, {} follow hairs each)",
                        one.guides, one.follow.per_guide
                    )
                }
                all => {
                    s += &format!(
                        " ({} TressFX guide strands in {} sections: {})",
                        t.guides(),
                        all.len(),
                        all.iter()
                            .map(|x| format!("{} {}+{}", x.name, x.guides, x.follow.per_guide))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                }
            }
        }
        s
    }

    /// `groom` on `head`.
    pub fn new(head: Option<Mesh>, groom: Groom) -> Scene {
        Scene {
            head,
            groom,
            tressfx: None,
        }
    }
}

/// Where the guide strands and growth mesh come from.
#[derive(Debug, Clone, PartialEq)]
pub enum GuideSource {
    /// Automatic preprocessing with this many guides; `None`: as many as cover the groom
    /// (the thesis's 418 first, doubled while less than [`AUTO_COVERAGE`] of the roots lie
    /// under the growth mesh, up to one guide per [`MIN_STRANDS_PER_GUIDE`] strands).
    Auto(Option<usize>),
    /// A user growth mesh (.obj; quads and n-gons are triangulated): each vertex takes its
    /// nearest unused strand.
    GrowthMesh(std::path::PathBuf),
    /// A `vkhair prep` output folder: its `growth_mesh.obj` drives the guides.
    Prepared(std::path::PathBuf),
}

impl Default for GuideSource {
    fn default() -> Self {
        GuideSource::Auto(None)
    }
}

/// Growth-mesh coverage the automatic guide count aims for.
pub const AUTO_COVERAGE: f32 = 0.95;
/// The automatic guide count never goes below this many input strands per guide.
pub const MIN_STRANDS_PER_GUIDE: usize = 8;

impl std::fmt::Display for GuideSource {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            GuideSource::Auto(Some(n)) => write!(f, "{n} guides"),
            GuideSource::Auto(None) => f.write_str("automatic guides"),
            GuideSource::GrowthMesh(p) => write!(f, "growth mesh {}", p.display()),
            GuideSource::Prepared(p) => write!(f, "prep folder {}", p.display()),
        }
    }
}

impl Scene {
    /// `count` guide strands picked from the groom, with their growth mesh (see `hair::prep`)
    /// and the groom's strands attached as follow strands.
    pub fn guides(
        &self,
        count: usize,
    ) -> Result<crate::hair::follow::GuideSet, crate::hair::prep::PrepError> {
        Ok(self.guide_set(&self.prepare(count)?))
    }

    fn prepare(
        &self,
        count: usize,
    ) -> Result<crate::hair::prep::Prepared, crate::hair::prep::PrepError> {
        // Keep the groom's own thickness: the renderer's ribbons fade with their width, and a
        // taper to zero would make the lower half of every follow strand vanish.
        let params = crate::hair::prep::PrepParams {
            guides: count,
            taper_start: 1.0,
            ..Default::default()
        };
        crate::hair::prep::prep(&self.groom, &params, None)
    }

    fn guide_set(&self, prepared: &crate::hair::prep::Prepared) -> crate::hair::follow::GuideSet {
        crate::hair::follow::GuideSet::for_groom(prepared, &self.groom)
    }

    /// The guide strands `source` asks for, with the groom attached.
    pub fn guides_from(
        &self,
        source: &GuideSource,
    ) -> Result<crate::hair::follow::GuideSet, SceneError> {
        use crate::hair::prep::PrepError;
        match self.guides_prepared(source) {
            // Too few or collinear roots for a growth mesh (a strand or two, a row of strands):
            // guides without one still carry the groom's strands.
            Err(SceneError::Prep(
                e @ (PrepError::TooFewRoots { .. }
                | PrepError::CollinearRoots { .. }
                | PrepError::NoTriangles { .. }),
            )) if matches!(source, GuideSource::Auto(_)) => {
                log::warn!("{e}: guides without a growth mesh");
                Ok(self.guides_without_mesh(match source {
                    GuideSource::Auto(Some(n)) => *n,
                    _ => 418,
                }))
            }
            other => other,
        }
    }

    /// Every `strands / count`-th strand as a guide, no growth mesh, the groom attached.
    fn guides_without_mesh(&self, count: usize) -> crate::hair::follow::GuideSet {
        let groom = &self.groom;
        let n = groom.strand_count();
        let step = n.div_ceil(count.max(1)).max(1);
        let polylines: Vec<_> = (0..n)
            .step_by(step)
            .map(|s| {
                let r = groom.strand_range(s);
                let p = &groom.points[r.clone()];
                let normal = (p[1] - p[0]).normalize_or(Vec3::Y);
                (
                    p.to_vec(),
                    groom.thickness[r.clone()].to_vec(),
                    groom.colors[r.start],
                    normal,
                )
            })
            .collect();
        let points = (0..n)
            .map(|s| groom.strand_range(s).len())
            .max()
            .unwrap_or(2);
        let mut set = crate::hair::follow::GuideSet::from_polylines(
            &polylines,
            Vec::new(),
            points.clamp(2, crate::hair::follow::MAX_POINTS_PER_STRAND),
        );
        set.attach_groom(groom);
        set
    }

    fn guides_prepared(
        &self,
        source: &GuideSource,
    ) -> Result<crate::hair::follow::GuideSet, SceneError> {
        let prepared = match source {
            GuideSource::Auto(Some(n)) => self.prepare(*n)?,
            GuideSource::Auto(None) => {
                let strands = self.groom.strand_count();
                let most = (strands / MIN_STRANDS_PER_GUIDE).max(3);
                let mut count = 418.min(most);
                loop {
                    let p = self.prepare(count)?;
                    if p.summary.coverage >= AUTO_COVERAGE || count >= most {
                        break p;
                    }
                    count = (count * 2).min(most);
                }
            }
            GuideSource::GrowthMesh(path) => self.prepare_with_mesh(path)?,
            GuideSource::Prepared(dir) => self.prepare_with_mesh(&dir.join("growth_mesh.obj"))?,
        };
        Ok(self.guide_set(&prepared))
    }

    fn prepare_with_mesh(
        &self,
        path: &std::path::Path,
    ) -> Result<crate::hair::prep::Prepared, SceneError> {
        let mesh = mesh::Mesh::load_obj(path)?;
        let params = crate::hair::prep::PrepParams {
            taper_start: 1.0,
            ..Default::default()
        };
        Ok(crate::hair::prep::guides_from_mesh(
            &self.groom,
            &mesh,
            &params,
            None,
        )?)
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

/// Where the committed default scene lives (made by `vkhair generate`): `assets/` in the current
/// folder, else next to one of the executable's parent folders (`target/<profile>/vkhair` and
/// `target/<profile>/deps/<test>` inside the repository), else `assets/` (absent: the scene is then
/// generated in memory). Looked up at run time: a path of the build machine compiled into the
/// binary would point nowhere on any other.
pub fn default_asset_dir() -> std::path::PathBuf {
    let has_scene = |dir: &std::path::Path| dir.join(DEFAULT_HAIR).is_file();
    let here = std::path::PathBuf::from("assets");
    if has_scene(&here) {
        return here;
    }
    let exe = std::env::current_exe().ok();
    let above_exe = exe.iter().flat_map(|e| e.ancestors().skip(1).take(4));
    above_exe
        .map(|dir| dir.join("assets"))
        .find(|dir| has_scene(dir))
        .unwrap_or(here)
}

/// File name of the default scene's groom inside [`default_asset_dir`].
pub const DEFAULT_HAIR: &str = "default.hair";
/// File name of the default scene's head mesh inside [`default_asset_dir`].
pub const DEFAULT_HEAD: &str = "head.obj";

/// Why a scene could not be loaded or its guide strands prepared.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// A `.hair` file could not be read or written.
    #[error(transparent)]
    Hair(#[from] crate::hair::HairError),
    /// The groom file could not be read (any supported format).
    #[error(transparent)]
    Import(#[from] crate::hair::import::ImportError),
    /// Reading an OBJ mesh (the head or a growth mesh) failed.
    #[error(transparent)]
    Mesh(#[from] mesh::MeshError),
    /// Building the guide strands and growth mesh failed.
    #[error(transparent)]
    Prep(#[from] crate::hair::prep::PrepError),
    /// An import option that converts a groom file was given without a groom file.
    #[error(
        "--scale and --up convert a groom file's units and axes (--hair): the built-in groom \
         is in scene units, y-up (--thickness applies to it)"
    )]
    BuiltInConversion,
    /// Follow-hair options for a groom whose strands are not guides.
    #[error(
        "{}: --follow-per-guide, --follow-radius and --tip-separation generate TressFX's follow \
         hairs around guide strands (.tfx, .tfxproj); this groom's strands are drawn as they are",
        .0.display()
    )]
    NotGuides(std::path::PathBuf),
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
/// (scale, up axis) applied to it. The default scene takes only `options.thickness`: a scale
/// or up axis other than the default is [`SceneError::BuiltInConversion`].
pub fn load_scene_with(
    hair: Option<&std::path::Path>,
    head: Option<&std::path::Path>,
    options: &crate::hair::import::ImportOptions,
) -> Result<Scene, SceneError> {
    load_groom_scene(hair, head, options, &Default::default())
}

/// [`load_scene_with`], a TressFX groom (`.tfx`, `.tfxproj`) with its follow hairs as
/// `follow` asks ([`crate::hair::tressfx`]).
pub fn load_groom_scene(
    hair: Option<&std::path::Path>,
    head: Option<&std::path::Path>,
    options: &crate::hair::import::ImportOptions,
    follow: &crate::hair::tressfx::FollowRequest,
) -> Result<Scene, SceneError> {
    use crate::hair::{import, tressfx};
    let head = head.map(mesh::Mesh::load_obj).transpose()?;
    if let Some(hair) = hair {
        if tressfx::project::is_project(hair) {
            let (groom, summary) = tressfx::load_project(hair, options, follow)?;
            if let Some(line) = &summary.unread {
                log::warn!("{line}");
            }
            return Ok(Scene {
                head,
                groom,
                tressfx: Some(summary),
            });
        }
        let (groom, format) = import::read_groom_with(hair, options)?;
        if !format.holds_guides() {
            if follow.is_set() {
                return Err(SceneError::NotGuides(hair.to_path_buf()));
            }
            return Ok(Scene::new(head, groom));
        }
        let name = hair.file_stem().map(|s| s.to_string_lossy().into_owned());
        let (groom, summary) = tressfx::expand(&groom, &name.unwrap_or_default(), follow, options);
        return Ok(Scene {
            head,
            groom,
            tressfx: Some(summary),
        });
    }
    if follow.is_set() {
        return Err(SceneError::NotGuides("the built-in groom".into()));
    }
    use crate::hair::import::UpAxis;
    if options.scale != 1.0 || !matches!(options.up, UpAxis::Auto | UpAxis::Y) {
        return Err(SceneError::BuiltInConversion);
    }
    let mut scene = default_scene(head)?;
    if let Some(t) = options.thickness {
        scene.groom.thickness.fill(t);
    }
    Ok(scene)
}

/// The committed default scene, or the same generated in memory; `head` replaces its head.
fn default_scene(head: Option<mesh::Mesh>) -> Result<Scene, SceneError> {
    let dir = default_asset_dir();
    let (hair_path, head_path) = (dir.join(DEFAULT_HAIR), dir.join(DEFAULT_HEAD));
    if hair_path.exists() {
        let head = match head {
            Some(h) => Some(h),
            None if head_path.exists() => Some(mesh::Mesh::load_obj(&head_path)?),
            None => None,
        };
        let groom = crate::hair::import::read_groom(&hair_path)?.0;
        return Ok(Scene::new(head, groom));
    }
    log::warn!(
        "{} not found: generating the default scene in memory",
        hair_path.display()
    );
    let (shape, groom) = default_scene_data(&crate::hair::generate::GroomParams::default());
    let head = head.unwrap_or_else(|| shape.mesh(HEAD_RESOLUTION));
    Ok(Scene::new(Some(head), groom))
}

/// Mesh resolution of the committed head (see `HeadShape::mesh`).
pub const HEAD_RESOLUTION: usize = head::DEFAULT_MESH_RESOLUTION;

/// The built-in groom with `strands` strands and no head mesh: a small scene for unit tests.
#[cfg(test)]
pub(crate) fn built_in_groom(strands: usize) -> Scene {
    let params = crate::hair::generate::GroomParams {
        strands,
        ..Default::default()
    };
    Scene::new(None, default_scene_data(&params).1)
}

/// The default head shape and a groom generated on it.
pub fn default_scene_data(params: &crate::hair::generate::GroomParams) -> (head::HeadShape, Groom) {
    let shape = head::HeadShape::default();
    let groom = crate::hair::generate::generate_groom(&shape, params);
    (shape, groom)
}
