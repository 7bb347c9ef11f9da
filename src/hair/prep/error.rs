//! Errors of the guide / growth-mesh preprocessing.

use thiserror::Error;

/// Why a groom (or a user-made growth mesh) cannot be turned into guide strands and a growth
/// mesh. Every bad input ends here instead of panicking or looping.
#[derive(Debug, Error)]
pub enum PrepError {
    /// The groom breaks the [`Groom`](crate::hair::Groom) invariants (lengths, non-finite values).
    #[error("invalid groom: {0}")]
    InvalidGroom(String),

    /// The groom has no strands at all.
    #[error("the groom has no strands")]
    NoStrands,

    /// A growth mesh needs at least three distinct root positions (duplicate roots count once).
    #[error("the groom has {distinct} distinct root position(s); a growth mesh needs at least 3")]
    TooFewRoots {
        /// Distinct root positions the groom has.
        distinct: usize,
    },

    /// All roots lie on (or very near) one line, so no surface can be spanned.
    #[error("the roots are collinear (spread across the line is {spread:.3e} of their length); no growth mesh can be built")]
    CollinearRoots {
        /// The roots' extent across their line relative to their extent along it (the ratio of
        /// the second to the first principal standard deviation).
        spread: f32,
    },

    /// Triangulation ran but every candidate triangle was rejected.
    #[error("no growth-mesh triangle survived ({candidates} candidate(s) rejected as too long, folded or over bald skin)")]
    NoTriangles {
        /// Candidate triangles the triangulation produced, all rejected.
        candidates: usize,
    },

    /// `PrepParams::guides` is 0 (or below 3 for automatic growth meshes).
    #[error("requested {0} guide strands; at least 3 are needed")]
    TooFewGuides(usize),

    /// A user-made growth mesh has more (distinct) vertices than the groom has strands, so some
    /// vertex would not get a strand of its own.
    #[error(
        "the growth mesh has {vertices} distinct vertices but the groom has only {strands} strands"
    )]
    MoreVerticesThanStrands {
        /// Distinct vertices of the growth mesh, after welding.
        vertices: usize,
        /// Strands in the groom.
        strands: usize,
    },

    /// A user-made growth mesh has no vertices, or a triangle index is out of range.
    #[error("invalid growth mesh: {0}")]
    InvalidMesh(String),

    /// A user-made growth mesh does not sit on the roots: typically another coordinate frame or
    /// unit (e.g. metres vs centimetres).
    #[error("the growth mesh is not on the scalp: median vertex-to-root distance {median_distance:.4} exceeds the tolerance {tolerance:.4} (scene units)")]
    MeshFarFromRoots {
        /// Median distance from a mesh vertex to its nearest root, scene units.
        median_distance: f32,
        /// The largest median accepted: `PrepParams::max_root_distance` times the groom's
        /// bounding-box diagonal, scene units.
        tolerance: f32,
    },

    /// Writing the outputs failed.
    #[error("writing {path}: {message}")]
    Write {
        /// The file or folder being written.
        path: String,
        /// The underlying error, as text.
        message: String,
    },
}
