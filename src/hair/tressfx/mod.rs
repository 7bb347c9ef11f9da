//! TressFX grooms as TressFX draws them. The strands of a `.tfx` are **guide strands**: TressFX
//! generates follow hairs around each at load time ([`follow`]) and draws them as thick
//! ribbons, so a `.tfx` of a few hundred guides is a whole haircut. A TressFX project
//! (`.tfxproj`, [`project`]) names the sections of a groom, each with its own follow-hair
//! parameters, and the simulation's collision spheres and iterations.
//!
//! Defaults, where the file does not say (a `.tfx` alone, or flags left out):
//! - **follow hairs per guide**: TressFX 3's loader default, [`DEFAULT_PER_GUIDE`], raised for
//!   a sparse groom until [`MIN_DRAWN_STRANDS`] strands are drawn, at most [`MAX_PER_GUIDE`]
//!   (the most the Rust TressFX port draws per guide);
//! - **radius**: half the median distance between neighbouring guide roots, so that the
//!   squares of root offsets of neighbouring guides meet (TressFX's own defaults, 0.5 and
//!   0.012, are absolute and fit one asset's units each);
//! - **tip separation**: [`DEFAULT_TIP_SEPARATION`], TressFX 4.1's sample's for its fur;
//! - **fiber width**: [`FIBER_OF_ROOT_SPACING`] times the median spacing of the guide roots.
//!   TressFX draws its fibers about as wide as its guides are apart, far wider than a real
//!   fiber, because it draws thousands of strands, not a hundred thousand: TressFX 4.1 draws
//!   its Ratboy mohawk (roots 0.0035 apart) 0.0042 wide (radius 0.0021), TressFX 3 its
//!   ponytail (roots about 0.5 apart) 0.3 wide (its default thickness 0.15, a radius).

pub mod follow;
pub mod project;

use std::path::Path;

use glam::{Vec3, Vec4};

pub use follow::FollowHairs;

use crate::hair::import::{self, ImportError, ImportOptions, UpAxis};
use crate::hair::{orient, Groom};

/// Follow hairs per guide unless a sparse groom needs more: TressFX 3's loader default.
pub const DEFAULT_PER_GUIDE: u32 = 4;
/// The most follow hairs per guide the defaults choose.
pub const MAX_PER_GUIDE: u32 = 15;
/// The defaults draw at least this many strands where [`MAX_PER_GUIDE`] allows: the low end of
/// AMD's own TressFX assets as drawn (the Ratboy mohawk: 2,228 guides × 3 = 6,684).
pub const MIN_DRAWN_STRANDS: usize = 5000;
/// The tip separation factor unless set.
pub const DEFAULT_TIP_SEPARATION: f32 = 1.0;
/// Fiber diameter over the median spacing of the guide roots: between TressFX 3's ponytail
/// (0.3 / 0.5) and TressFX 4.1's mohawk (0.0042 / 0.0035), their geometric mean.
pub const FIBER_OF_ROOT_SPACING: f32 = 0.85;
/// Fiber diameter over the guides' bounding-box diagonal where the roots have no spacing (a
/// single guide): TressFX 4.1's mohawk's (0.0042 / 1.10).
pub const FIBER_OF_DIAGONAL: f32 = 0.0042 / 1.1024;

/// What the user asked of the follow hairs (`--follow-per-guide`, `--follow-radius`,
/// `--tip-separation`); `None` takes the project's value, then the default.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FollowRequest {
    /// Follow hairs per guide.
    pub per_guide: Option<u32>,
    /// Root radius, scene units.
    pub radius: Option<f32>,
    /// Tip separation factor.
    pub tip_separation: Option<f32>,
}

impl FollowRequest {
    /// Whether any parameter is set.
    pub fn is_set(&self) -> bool {
        self.per_guide.is_some() || self.radius.is_some() || self.tip_separation.is_some()
    }

    /// The parameters for `guides`: the request's, else `given` (a project section's), else
    /// the defaults derived from the guides.
    pub fn resolve(&self, guides: &Groom, given: Option<&FollowHairs>) -> FollowHairs {
        let n = guides.strand_count().max(1);
        let sparse = MIN_DRAWN_STRANDS.div_ceil(n).saturating_sub(1) as u32;
        let per_guide = self.per_guide.or(given.map(|g| g.per_guide));
        let radius = self.radius.or(given.map(|g| g.radius));
        FollowHairs {
            per_guide: per_guide.unwrap_or_else(|| sparse.clamp(DEFAULT_PER_GUIDE, MAX_PER_GUIDE)),
            radius: radius
                .unwrap_or_else(|| follow::median_root_spacing(guides).map_or(0.0, |d| 0.5 * d)),
            tip_separation: self
                .tip_separation
                .or(given.map(|g| g.tip_separation))
                .unwrap_or(DEFAULT_TIP_SEPARATION),
        }
    }
}

/// One section of a TressFX groom as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionSummary {
    /// The section's name (a `.tfx` alone: its file stem).
    pub name: String,
    /// Guide strands in its file.
    pub guides: usize,
    /// Its follow hairs.
    pub follow: FollowHairs,
}

impl SectionSummary {
    /// Strands drawn: each guide and its follow hairs.
    pub fn strands(&self) -> usize {
        self.guides * (1 + self.follow.per_guide as usize)
    }
}

/// A TressFX groom as loaded: what its files held and what vkhair made of them.
#[derive(Debug, Clone, PartialEq)]
pub struct TressFxGroom {
    /// Its sections (one for a `.tfx`).
    pub sections: Vec<SectionSummary>,
    /// The fiber diameter every strand got, scene units, and why.
    pub fiber: (f32, String),
    /// A project's collision spheres `(centre, radius)`, scene units and axes.
    pub collision_spheres: Vec<Vec4>,
    /// A project's local shape iterations.
    pub local_iterations: Option<u32>,
    /// What the project names that is not read (its `.sdkmesh`), as one line.
    pub unread: Option<String>,
}

impl TressFxGroom {
    /// Guide strands in the files.
    pub fn guides(&self) -> usize {
        self.sections.iter().map(|s| s.guides).sum()
    }
}

/// `guides` (a `.tfx` read with `options`) with TressFX's follow hairs, and the fiber width.
pub fn expand(
    guides: &Groom,
    name: &str,
    request: &FollowRequest,
    options: &ImportOptions,
) -> (Groom, TressFxGroom) {
    let follow = request.resolve(guides, None);
    let section = SectionSummary {
        name: name.to_string(),
        guides: guides.strand_count(),
        follow,
    };
    let mut groom = follow::generate(guides, &follow);
    let fiber = fiber_width(&mut groom, guides, options);
    (
        groom,
        TressFxGroom {
            sections: vec![section],
            fiber,
            collision_spheres: Vec::new(),
            local_iterations: None,
            unread: None,
        },
    )
}

/// Every strand's width: `--thickness`, else as TressFX draws such guides (`guides`, in scene
/// units): about as wide as their roots are apart.
fn fiber_width(groom: &mut Groom, guides: &Groom, options: &ImportOptions) -> (f32, String) {
    let (t, why) = match (options.thickness, follow::median_root_spacing(guides)) {
        (Some(t), _) => (t, "--thickness".to_string()),
        (None, Some(d)) => (
            FIBER_OF_ROOT_SPACING * d,
            format!(
                "as TressFX draws its grooms, {FIBER_OF_ROOT_SPACING} times the median spacing \
                 of the guide roots ({d:.4})"
            ),
        ),
        (None, None) => {
            let diag = guides.bounds().map_or(1.0, |(lo, hi)| lo.distance(hi));
            (
                FIBER_OF_DIAGONAL * diag,
                format!("{FIBER_OF_DIAGONAL:.2e} of the guides' {diag:.4} diagonal (one root)"),
            )
        }
    };
    groom.thickness.iter_mut().for_each(|x| *x = t);
    (t, why)
}

/// Reads the TressFX project at `path`: each section's `.tfx`, oriented and scaled as one groom
/// by `options`, with its own follow hairs (the request's parameters override every section's).
pub fn load_project(
    path: &Path,
    options: &ImportOptions,
    request: &FollowRequest,
) -> Result<(Groom, TressFxGroom), ImportError> {
    let bad = |problem: String| ImportError::BadOption {
        path: path.into(),
        problem,
    };
    let bytes = crate::geometry::input::read(path).map_err(|error| ImportError::Io {
        path: path.into(),
        op: "read",
        error,
    })?;
    let text = String::from_utf8(bytes).map_err(|_| bad("not UTF-8 text".into()))?;
    let p = project::parse(&text, path).map_err(|e| bad(format!("TressFX project: {e}")))?;
    // The file's own units and axes for every section, so one decision orients them all.
    let raw_options = ImportOptions {
        scale: 1.0,
        up: UpAxis::Y,
        thickness: None,
        fix_placeholder_thickness: false,
    };
    let raw: Vec<Groom> = p
        .sections
        .iter()
        .map(|s| import::read_groom_with(&s.file, &raw_options).map(|g| g.0))
        .collect::<Result<_, _>>()?;
    let mut all = Groom::new();
    raw.iter().for_each(|g| append(&mut all, g));
    let z_up = match options.up {
        UpAxis::Y => false,
        UpAxis::Z => true,
        UpAxis::Auto => orient::detect_up(&all).z_up,
    };
    let s = options.scale;
    let place = |v: Vec3| (if z_up { orient::z_up_to_y_up(v) } else { v }) * s;
    let mut groom = Groom::new();
    let mut sections = Vec::new();
    let mut placed = Groom::new();
    for (section, mut guides) in p.sections.iter().zip(raw) {
        guides.points.iter_mut().for_each(|v| *v = place(*v));
        let given = FollowHairs {
            per_guide: section.per_guide,
            radius: section.radius * s,
            tip_separation: section.tip_separation,
        };
        let follow = request.resolve(&guides, Some(&given));
        append(&mut groom, &follow::generate(&guides, &follow));
        append(&mut placed, &guides);
        sections.push(SectionSummary {
            name: section.name.clone(),
            guides: guides.strand_count(),
            follow,
        });
    }
    let fiber = fiber_width(&mut groom, &placed, options);
    let spheres = p
        .collision_spheres
        .iter()
        .map(|c| place(c.truncate()).extend(c.w * s))
        .collect();
    let unread = p.mesh.as_ref().map(|m| {
        format!(
            "{}: its mesh {} is a DirectX SDK mesh, which vkhair does not read: give the \
             character with --head FILE.obj",
            path.display(),
            m.display()
        )
    });
    let summary = TressFxGroom {
        sections,
        fiber,
        collision_spheres: spheres,
        local_iterations: p.local_iterations,
        unread,
    };
    Ok((groom, summary))
}

fn append(to: &mut Groom, g: &Groom) {
    for s in 0..g.strand_count() {
        let r = g.strand_range(s);
        to.points.extend_from_slice(&g.points[r.clone()]);
        to.thickness.extend_from_slice(&g.thickness[r.clone()]);
        to.transparency
            .extend_from_slice(&g.transparency[r.clone()]);
        to.colors.extend_from_slice(&g.colors[r]);
        to.end_strand();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(n: usize) -> Groom {
        let mut g = Groom::new();
        for s in 0..n {
            for k in 0..4 {
                g.points.push(Vec3::new(s as f32, -(k as f32), 0.0));
                g.thickness.push(0.1);
                g.transparency.push(0.0);
                g.colors.push(Vec3::ONE);
            }
            g.end_strand();
        }
        g
    }

    #[test]
    fn defaults_follow_the_guides() {
        let none = FollowRequest::default();
        // A sparse groom gets more follow hairs, up to the cap; a dense one TressFX's 4.
        assert_eq!(none.resolve(&row(228), None).per_guide, 15);
        assert_eq!(none.resolve(&row(500), None).per_guide, 9);
        assert_eq!(none.resolve(&row(5000), None).per_guide, 4);
        let f = none.resolve(&row(10), None);
        assert_eq!((f.radius, f.tip_separation), (0.5, DEFAULT_TIP_SEPARATION));
        // A project's values come before the defaults, the request before both.
        let given = FollowHairs {
            per_guide: 2,
            radius: 0.2,
            tip_separation: 10.0,
        };
        assert_eq!(none.resolve(&row(10), Some(&given)), given);
        let asked = FollowRequest {
            per_guide: Some(0),
            ..Default::default()
        };
        assert_eq!(asked.resolve(&row(10), Some(&given)).per_guide, 0);
    }
}
