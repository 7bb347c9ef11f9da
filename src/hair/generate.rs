//! The procedural default groom: strands rooted on the [`HeadShape`] scalp that leave along the
//! scalp normal, follow a combed-back flow over the head, fall under gravity and never pass
//! through the head. Straight, wavy or curly; fully deterministic for a seed.
//!
//! Units: centimetres, y up, like the head. The result is a plain [`Groom`] ready for
//! `write_hair_file` or upload.

use std::f32::consts::TAU;
use std::fmt;

use glam::Vec3;

use super::Groom;
use crate::geometry::head::HeadShape;
use crate::geometry::rng::Rng;

/// Seed of the built-in default scene (the ASCII bytes of "hair").
pub const DEFAULT_SEED: u64 = 0x6861_6972;

/// Stiffness at the root and at the tip: the weight of a segment's previous direction against
/// gravity. Roots are stiff (hair stands off the scalp), tips are limp (hair hangs).
const ROOT_STIFFNESS: f32 = 1.0;
const TIP_STIFFNESS: f32 = 0.3;
/// Weight of straight down in each segment's direction update.
const GRAVITY: f32 = 0.6;
/// Weight of the comb flow (the styling that keeps hair swept back along the scalp), which fades
/// out linearly over `FLOW_RANGE` cm beyond the strand's clearance.
const FLOW: f32 = 1.2;
const FLOW_RANGE: f32 = 3.0;
/// The comb flow radiates from this point in front of the forehead: hair is swept back over the
/// top and the sides, so the face stays uncovered.
const FLOW_ORIGIN: Vec3 = Vec3::new(0.0, 4.0, 14.0);
/// How much the first segment leans out along the scalp normal (vs. along the flow).
const ROOT_LIFT: f32 = 0.6;
/// Minimum gap (cm) kept between a strand and the scalp; strands rooted higher on the head get
/// up to `CLEARANCE_PER_LAYER` more, so they lie on top of those rooted lower (hair stacks).
const CLEARANCE: f32 = 0.15;
const CLEARANCE_PER_LAYER: f32 = 0.6;
/// Per-strand relative length jitter (±).
const LENGTH_JITTER: f32 = 0.15;
/// Per-strand relative brightness jitter (±) and tip lightening (sun-bleached ends).
const BRIGHTNESS_JITTER: f32 = 0.05;
const TIP_LIGHTEN: f32 = 0.08;
/// Wave amplitude (cm) and waves per strand; curl radius (cm) and turns per strand.
const WAVE_AMPLITUDE: f32 = 1.0;
const WAVES: f32 = 3.0;
const CURL_RADIUS: f32 = 1.0;
const CURL_TURNS: f32 = 3.0;
/// Waves/curls start this fraction of the length from the root (the root stays on the scalp).
const STYLE_RAMP: f32 = 0.2;

/// Strand shape of a generated groom.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "renderer", derive(clap::ValueEnum))]
pub enum HairStyle {
    /// Strands follow the comb flow and gravity alone, with no wave or curl (the default).
    #[default]
    Straight,
    /// A sinusoidal offset across the strand, tangent to the scalp.
    Wavy,
    /// A helix around the strand's fall direction.
    Curly,
}

impl HairStyle {
    /// Every style, in declaration order.
    pub const ALL: [HairStyle; 3] = [HairStyle::Straight, HairStyle::Wavy, HairStyle::Curly];

    /// The CLI spelling: "straight", "wavy" or "curly".
    pub fn name(self) -> &'static str {
        match self {
            HairStyle::Straight => "straight",
            HairStyle::Wavy => "wavy",
            HairStyle::Curly => "curly",
        }
    }
}

impl fmt::Display for HairStyle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Parameters of [`generate_groom`]; lengths in cm.
#[derive(Debug, Clone, PartialEq)]
pub struct GroomParams {
    /// Strand shape (default straight).
    pub style: HairStyle,
    /// Number of strands (default 10 000).
    pub strands: usize,
    /// Points per strand, root and tip included (default 16; values below 2 are treated as 2).
    pub points_per_strand: usize,
    /// Mean fiber length (default 25 cm), jittered ±15 % per strand. For wavy and curly hair this
    /// is the length along the wave/helix, so they hang shorter than straight hair.
    pub length_cm: f32,
    /// Seed of every random choice: root placement, length, color and shape jitter (default
    /// [`DEFAULT_SEED`]).
    pub seed: u64,
    /// Base linear RGB color in [0, 1] (default a medium brown); each strand varies by ±5 %.
    pub color: Vec3,
    /// Fiber diameter at the root and the tip, in cm: the `.hair` "thickness", tapering linearly.
    /// Defaults 0.025 / 0.008 cm, about 3x a real fiber at the root: each of the 10k strands
    /// stands for many real hairs, and a head-filling 1080p view has ~0.03 cm per pixel, so
    /// strands render as ~1 px lines.
    pub root_thickness: f32,
    /// Fiber diameter at the tip, in cm (see `root_thickness`).
    pub tip_thickness: f32,
}

impl Default for GroomParams {
    fn default() -> Self {
        GroomParams {
            style: HairStyle::Straight,
            strands: 10_000,
            points_per_strand: 16,
            length_cm: 25.0,
            seed: DEFAULT_SEED,
            color: Vec3::new(0.11, 0.055, 0.025),
            root_thickness: 0.025,
            tip_thickness: 0.008,
        }
    }
}

/// Generates a groom on `head`'s scalp: exactly `strands` strands of exactly
/// `max(points_per_strand, 2)` points each, roots on the surface (|sdf| < 1e-3 cm), every other
/// point outside the head (sdf > 0). Same parameters, same bytes.
pub fn generate_groom(head: &HeadShape, params: &GroomParams) -> Groom {
    let pts = params.points_per_strand.max(2);
    let mut rng = Rng::new(params.seed);
    let roots = head.sample_scalp(&mut rng, params.strands);
    let (y_lo, y_hi) = roots.iter().fold((f32::MAX, f32::MIN), |(lo, hi), (p, _)| {
        (lo.min(p.y), hi.max(p.y))
    });

    let total = roots.len() * pts;
    let mut groom = Groom {
        points: Vec::with_capacity(total),
        strand_offsets: Vec::with_capacity(roots.len() + 1),
        thickness: Vec::with_capacity(total),
        transparency: vec![0.0; total],
        colors: Vec::with_capacity(total),
    };
    groom.strand_offsets.push(0);
    let mut strand = Vec::with_capacity(pts);
    for &(root, normal) in &roots {
        // One generator per strand, seeded from the main sequence: a strand's look depends only
        // on the seed and its index.
        let mut r = Rng::new(rng.next_u64());
        let layer = ((root.y - y_lo) / (y_hi - y_lo).max(1e-3)).clamp(0.0, 1.0);
        grow_strand(
            head,
            params.style,
            params.length_cm,
            (root, normal),
            layer,
            pts,
            &mut r,
            &mut strand,
        );

        let brightness = 1.0 + r.range(-BRIGHTNESS_JITTER, BRIGHTNESS_JITTER);
        for (i, &p) in strand.iter().enumerate() {
            let t = i as f32 / (pts - 1) as f32;
            groom.points.push(p);
            groom
                .thickness
                .push(params.root_thickness + (params.tip_thickness - params.root_thickness) * t);
            let tint = brightness * (1.0 + TIP_LIGHTEN * t);
            groom
                .colors
                .push((params.color * tint).clamp(Vec3::ZERO, Vec3::ONE));
        }
        groom.end_strand();
    }
    groom
}

/// The comb direction at `p`: away from [`FLOW_ORIGIN`], in the tangent plane of the scalp.
fn comb_flow(head: &HeadShape, p: Vec3) -> Vec3 {
    let n = head.normal(p);
    let v = p - FLOW_ORIGIN;
    (v - n * n.dot(v)).normalize_or_zero()
}

/// Pushes `p` out along the head normal until it is at least `clearance` from the scalp
/// (to within the SDF's accuracy). Returns whether it was moved.
fn push_out(head: &HeadShape, p: &mut Vec3, clearance: f32) -> bool {
    let d = head.sdf(*p);
    if d >= clearance {
        return false;
    }
    *p += head.normal(*p) * (clearance - d);
    true
}

/// A strand's wave or curl: offset amplitude (cm), cycles along the strand, phase (radians) and
/// wavelength (cm along the guide).
#[derive(Debug, Clone, Copy)]
struct Shape {
    style: HairStyle,
    amp: f32,
    cycles: f32,
    phase: f32,
    wavelength: f32,
}

/// Grows one strand of `pts` points from `root` (on the scalp, outward `normal`) into `out`
/// (cleared first). `layer` in [0, 1] ranks the root's height on the scalp.
#[allow(clippy::too_many_arguments)]
fn grow_strand(
    head: &HeadShape,
    style: HairStyle,
    length_cm: f32,
    (root, normal): (Vec3, Vec3),
    layer: f32,
    pts: usize,
    r: &mut Rng,
    out: &mut Vec<Vec3>,
) {
    let segs = (pts - 1) as f32;
    let fiber_len = length_cm * (1.0 + r.range(-LENGTH_JITTER, LENGTH_JITTER));
    // Cycles are capped so every cycle gets at least ~4.5 points (otherwise the polyline aliases
    // into zigzags). `slope_share`: mean squared slope relative to the peak slope.
    let (amp, cycles, slope_share) = match style {
        HairStyle::Straight => (0.0, 0.0, 0.0),
        HairStyle::Wavy => (
            WAVE_AMPLITUDE * r.range(0.8, 1.2),
            (WAVES * r.range(0.85, 1.15)).min(segs / 4.5),
            0.5,
        ),
        HairStyle::Curly => (
            CURL_RADIUS * r.range(0.8, 1.2),
            (CURL_TURNS * r.range(0.85, 1.15)).min(segs / 4.5),
            1.0,
        ),
    };
    // Curls get a fully random phase (separate ringlets); waves only a small random shift, since
    // their phase follows world height so neighbouring strands wave together.
    let phase = match style {
        HairStyle::Wavy => r.range(-0.15, 0.15) * TAU,
        _ => r.range(0.0, TAU),
    };
    // The fiber winds along the wave/helix, so the axis it winds around is shorter.
    let slope = TAU * amp * cycles / fiber_len;
    let guide_len = fiber_len / (1.0 + slope_share * slope * slope).sqrt();
    let seg_len = guide_len / segs;
    // Waves and curls need room: keep the guide an amplitude further from the scalp.
    let clearance = CLEARANCE + CLEARANCE_PER_LAYER * layer + amp;
    // A small per-strand bias of the comb flow breaks up identical-looking neighbours.
    let jitter = Vec3::new(r.range(-1.0, 1.0), r.range(-1.0, 1.0), r.range(-1.0, 1.0)) * 0.15;

    out.clear();
    out.push(root);
    let mut dir = (normal * ROOT_LIFT + comb_flow(head, root) + jitter).normalize_or(normal);
    let mut prev = root;
    for i in 1..pts {
        let t = i as f32 / segs;
        let stiffness = ROOT_STIFFNESS + (TIP_STIFFNESS - ROOT_STIFFNESS) * t;
        // The flow acts at the strand's own layer, however far out that is.
        let near = (1.0 - (head.sdf(prev) - clearance) / FLOW_RANGE).clamp(0.0, 1.0);
        let flow = (comb_flow(head, prev) + jitter) * (FLOW * near);
        dir = (dir * stiffness + Vec3::NEG_Y * GRAVITY + flow).normalize_or(dir);
        let mut p = prev + dir * seg_len;
        // Collision: push out of the head, then restore the segment length; a few rounds settle
        // points in concave spots (under the back of the skull).
        for _ in 0..4 {
            if !push_out(head, &mut p, clearance) {
                break;
            }
            p = prev + (p - prev).normalize_or(dir) * seg_len;
        }
        // Guarantee: never leave a point inside, even at the cost of a slightly longer segment.
        for _ in 0..4 {
            if !push_out(head, &mut p, 0.5 * clearance) {
                break;
            }
        }
        dir = (p - prev).normalize_or(dir);
        out.push(p);
        prev = p;
    }
    if amp > 0.0 {
        let wavelength = guide_len / cycles.max(1e-3);
        let shape = Shape {
            style,
            amp,
            cycles,
            phase,
            wavelength,
        };
        add_style_offsets(head, shape, normal, out);
    }
}

/// Offsets the guide polyline in `strand` by a wave (tangent to the scalp) or a helix around it,
/// using a frame transported along the strand, then pushes any point that dipped into the head
/// back out.
fn add_style_offsets(head: &HeadShape, shape: Shape, root_normal: Vec3, strand: &mut [Vec3]) {
    let n = strand.len();
    let guide = strand.to_vec();
    let tangent = |i: usize| {
        (guide[(i + 1).min(n - 1)] - guide[i.saturating_sub(1)]).normalize_or(Vec3::NEG_Y)
    };
    // First frame axis: across the strand and along the scalp, so waves lie flat on the head.
    let t0 = tangent(0);
    let mut b1 = t0
        .cross(root_normal)
        .try_normalize()
        .unwrap_or_else(|| t0.any_orthonormal_vector());
    for i in 1..n {
        let t = tangent(i);
        // Projection transport: the minimal rotation of b1 onto the new normal plane.
        b1 = (b1 - t * t.dot(b1))
            .try_normalize()
            .unwrap_or_else(|| t.any_orthonormal_vector());
        let b2 = t.cross(b1);
        let s = i as f32 / (n - 1) as f32;
        let x = (s / STYLE_RAMP).min(1.0);
        let ramp = x * x * (3.0 - 2.0 * x);
        let offset = match shape.style {
            HairStyle::Straight => Vec3::ZERO,
            HairStyle::Wavy => b1 * (shape.phase - TAU * guide[i].y / shape.wavelength).sin(),
            HairStyle::Curly => {
                let theta = TAU * shape.cycles * s + shape.phase;
                b1 * theta.cos() + b2 * theta.sin()
            }
        };
        let mut p = guide[i] + offset * (shape.amp * ramp);
        for _ in 0..4 {
            if !push_out(head, &mut p, CLEARANCE) {
                break;
            }
        }
        strand[i] = p;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg(feature = "renderer")]
    fn style_names_round_trip() {
        use clap::ValueEnum;
        for style in HairStyle::ALL {
            assert_eq!(HairStyle::from_str(&style.to_string(), false), Ok(style));
        }
        assert_eq!(HairStyle::from_str("Curly", true), Ok(HairStyle::Curly));
        assert!(HairStyle::from_str("afro", true).is_err());
    }

    #[test]
    fn single_point_request_gives_two_point_strands() {
        let params = GroomParams {
            strands: 20,
            points_per_strand: 1,
            ..Default::default()
        };
        let g = generate_groom(&HeadShape::default(), &params);
        assert_eq!(g.point_count(), 40);
        g.validate().unwrap();
    }
}
