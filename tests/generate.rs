//! The built-in default scene: procedural head mesh, scalp roots and generated grooms.

use std::collections::HashMap;

use glam::Vec3;
use vkhair::geometry::head::{HeadShape, DEFAULT_MESH_RESOLUTION};
use vkhair::geometry::mesh::Mesh;
use vkhair::geometry::rng::Rng;
use vkhair::hair::generate::*;
use vkhair::hair::Groom;

fn params(style: HairStyle, strands: usize, points: usize) -> GroomParams {
    GroomParams {
        style,
        strands,
        points_per_strand: points,
        ..Default::default()
    }
}

/// Bit patterns of every float in the groom: "same bytes", not just "equal floats".
fn bits(g: &Groom) -> Vec<u32> {
    let v3 = |v: &Vec3| v.to_array().map(f32::to_bits);
    g.points
        .iter()
        .flat_map(v3)
        .chain(g.colors.iter().flat_map(v3))
        .chain(g.thickness.iter().map(|t| t.to_bits()))
        .chain(g.transparency.iter().map(|t| t.to_bits()))
        .chain(g.strand_offsets.iter().copied())
        .collect()
}

/// Nearest-neighbour distance of every point (brute force; fine for a few thousand).
fn nearest_neighbour(points: &[Vec3]) -> Vec<f32> {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            points
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, q)| p.distance(*q))
                .fold(f32::MAX, f32::min)
        })
        .collect()
}

/// Mean discrete curvature |p[i-1] + p[i+1] - 2 p[i]| over all interior points.
fn mean_bend(g: &Groom) -> f32 {
    let (mut sum, mut n) = (0.0, 0);
    for s in 0..g.strand_count() {
        for w in g.strand(s).windows(3) {
            sum += (w[0] + w[2] - 2.0 * w[1]).length();
            n += 1;
        }
    }
    sum / n as f32
}

#[test]
fn generation_is_deterministic_per_seed() {
    let head = HeadShape::default();
    for style in HairStyle::ALL {
        let p = params(style, 800, 16);
        let a = generate_groom(&head, &p);
        let b = generate_groom(&head, &p);
        assert_eq!(bits(&a), bits(&b), "{style}");
        let c = generate_groom(&head, &GroomParams { seed: 7, ..p });
        assert_ne!(a.points, c.points, "{style}: seed must matter");
    }
    // Root sampling alone is deterministic too.
    let r1 = head.sample_scalp(&mut Rng::new(3), 300);
    let r2 = head.sample_scalp(&mut Rng::new(3), 300);
    assert_eq!(r1, r2);
}

#[test]
fn default_groom_has_exact_counts_and_is_valid() {
    let defaults = GroomParams::default();
    assert_eq!(defaults.strands, 10_000);
    assert_eq!(defaults.points_per_strand, 16);
    assert_eq!(defaults.seed, DEFAULT_SEED);
    let g = generate_groom(&HeadShape::default(), &defaults);
    g.validate().unwrap();
    assert_eq!(g.strand_count(), 10_000);
    assert_eq!(g.point_count(), 160_000);
    let stats = g.stats();
    assert_eq!((stats.min_segments, stats.max_segments), (15, 15));
    // ±15 % jitter around 25 cm; collisions stretch a few segments slightly.
    assert!((22.0..28.0).contains(&stats.mean_length), "{stats:?}");
}

#[test]
fn counts_hold_for_every_style_and_size() {
    let head = HeadShape::default();
    for style in HairStyle::ALL {
        for (strands, points) in [(500, 5), (1200, 16), (37, 2), (0, 16)] {
            let g = generate_groom(&head, &params(style, strands, points));
            g.validate().unwrap();
            assert_eq!(g.strand_count(), strands, "{style} {strands}x{points}");
            assert_eq!(g.point_count(), strands * points);
            assert!((0..strands).all(|s| g.strand(s).len() == points));
        }
    }
}

#[test]
fn roots_lie_on_the_scalp_surface_and_no_point_is_inside() {
    let head = HeadShape::default();
    for style in HairStyle::ALL {
        let g = generate_groom(&head, &params(style, 3000, 16));
        for s in 0..g.strand_count() {
            let strand = g.strand(s);
            let root = strand[0];
            assert!(
                head.sdf(root).abs() < 1e-3,
                "{style}: root {root} off surface"
            );
            assert!(
                head.scalp_region(root),
                "{style}: root {root} off the scalp"
            );
            for &p in &strand[1..] {
                assert!(head.sdf(p) > 0.0, "{style}: strand {s} point {p} inside");
            }
        }
    }
}

#[test]
fn scalp_roots_are_evenly_spread() {
    let head = HeadShape::default();
    let roots = head.sample_scalp(&mut Rng::new(DEFAULT_SEED), 2000);
    assert_eq!(roots.len(), 2000);
    for &(p, n) in &roots {
        assert!(head.sdf(p).abs() < 1e-3);
        assert!((n.length() - 1.0).abs() < 1e-4);
        // The normal points away from the head.
        assert!(head.sdf(p + n * 0.1) > 0.05);
    }
    let positions: Vec<Vec3> = roots.iter().map(|r| r.0).collect();
    let nn = nearest_neighbour(&positions);
    let mean = nn.iter().sum::<f32>() / nn.len() as f32;
    let min = nn.iter().copied().fold(f32::MAX, f32::min);
    assert!(min > 0.3 * mean, "min NN {min} vs mean {mean}");
    // Coverage: no big bald patch. Each of many random scalp points has a root nearby.
    let mut rng = Rng::new(11);
    let probes = head.sample_scalp(&mut rng, 400);
    for (q, _) in probes {
        let d = positions
            .iter()
            .map(|p| p.distance(q))
            .fold(f32::MAX, f32::min);
        assert!(
            d < 2.5 * mean,
            "bald spot at {q}: {d} vs mean spacing {mean}"
        );
    }
}

#[test]
fn strands_fall_and_taper() {
    let head = HeadShape::default();
    for style in HairStyle::ALL {
        let g = generate_groom(&head, &params(style, 2000, 16));
        // Tip below root for nearly all strands (a few front-hairline strands swept back over
        // the crown may end higher), and well below on average.
        let drops: Vec<f32> = (0..g.strand_count())
            .map(|s| {
                let st = g.strand(s);
                st[0].y - st[st.len() - 1].y
            })
            .collect();
        let falling = drops.iter().filter(|&&d| d > 0.0).count();
        assert!(falling * 100 >= drops.len() * 95, "{style}: {falling} fall");
        let mean_drop = drops.iter().sum::<f32>() / drops.len() as f32;
        assert!(mean_drop > 8.0, "{style}: mean drop {mean_drop} cm");
        for s in 0..g.strand_count() {
            let r = g.strand_range(s);
            assert!(g.thickness[r.start] > g.thickness[r.end - 1]);
        }
        assert!(g.thickness.iter().all(|&t| t > 0.0));
        assert!(g.transparency.iter().all(|t| (0.0..=1.0).contains(t)));
        assert!(g
            .colors
            .iter()
            .all(|c| c.cmpge(Vec3::ZERO).all() && c.cmple(Vec3::ONE).all()));
    }
}

#[test]
fn strands_vary_in_color_and_length() {
    let g = generate_groom(&HeadShape::default(), &params(HairStyle::Straight, 500, 16));
    let roots: Vec<Vec3> = (0..500)
        .map(|s| g.colors[g.strand_range(s).start])
        .collect();
    let lo = roots.iter().map(|c| c.x).fold(f32::MAX, f32::min);
    let hi = roots.iter().map(|c| c.x).fold(f32::MIN, f32::max);
    assert!(
        hi > lo * 1.03 && hi < lo * 1.2,
        "brightness range {lo}..{hi}"
    );
    let lengths: Vec<f32> = (0..500)
        .map(|s| g.strand(s).windows(2).map(|w| w[0].distance(w[1])).sum())
        .collect();
    let lmin = lengths.iter().copied().fold(f32::MAX, f32::min);
    let lmax = lengths.iter().copied().fold(f32::MIN, f32::max);
    assert!(
        lmax - lmin > 4.0 && lmin > 18.0 && lmax < 32.0,
        "{lmin}..{lmax}"
    );
}

#[test]
fn curly_and_wavy_strands_bend_more_than_straight() {
    let head = HeadShape::default();
    let bend = |style| mean_bend(&generate_groom(&head, &params(style, 1000, 16)));
    let (straight, wavy, curly) = (
        bend(HairStyle::Straight),
        bend(HairStyle::Wavy),
        bend(HairStyle::Curly),
    );
    assert!(wavy > 1.5 * straight, "wavy {wavy} vs straight {straight}");
    assert!(
        curly > 2.0 * straight,
        "curly {curly} vs straight {straight}"
    );
}

#[test]
fn hair_style_parses_from_cli_names() {
    for (name, style) in [
        ("straight", HairStyle::Straight),
        ("wavy", HairStyle::Wavy),
        ("curly", HairStyle::Curly),
    ] {
        assert_eq!(clap::ValueEnum::from_str(name, false), Ok(style));
        assert_eq!(style.to_string(), name);
    }
    assert!(<HairStyle as clap::ValueEnum>::from_str("frizzy", false).is_err());
}

#[test]
fn head_mesh_is_closed_with_outward_unit_normals() {
    let head = HeadShape::default();
    let mesh = head.mesh(DEFAULT_MESH_RESOLUTION);
    let tris = mesh.triangle_count();
    assert!((5_000..=15_000).contains(&tris), "{tris} triangles");
    assert_eq!(mesh.normals.len(), mesh.positions.len());

    // Closed and consistently oriented: every directed edge once, its reverse exactly once.
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for t in mesh.indices.chunks_exact(3) {
        for k in 0..3 {
            *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
    }
    for (&(a, b), &count) in &directed {
        assert_eq!(count, 1, "edge {a}-{b} repeated");
        assert_eq!(
            directed.get(&(b, a)),
            Some(&1),
            "edge {a}-{b} is on a boundary"
        );
    }

    let centre = head.centre();
    let mut outward = 0;
    for (&p, &n) in mesh.positions.iter().zip(&mesh.normals) {
        assert!((n.length() - 1.0).abs() < 1e-4);
        assert!(head.sdf(p).abs() < 1e-3, "vertex {p} off surface");
        outward += usize::from(n.dot(p - centre) > 0.0);
    }
    assert!(outward * 100 >= mesh.vertex_count() * 95);
    // Front faces CCW from outside: each triangle's winding normal agrees with its normals.
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[t[k] as usize]);
        let n: Vec3 = [0, 1, 2].map(|k| mesh.normals[t[k] as usize]).iter().sum();
        assert!((b - a).cross(c - a).dot(n) > 0.0);
    }

    // Head-like proportions (cm): ~16 wide, ~21 deep, crown at ~12, neck down to ~-20.
    let (lo, hi) = mesh.bounds();
    let size = hi - lo;
    assert!(
        (14.0..18.0).contains(&size.x) && (18.0..23.0).contains(&size.z),
        "{size}"
    );
    assert!(
        (11.0..13.0).contains(&hi.y) && (-21.0..-19.0).contains(&lo.y),
        "{lo} {hi}"
    );
}

#[test]
fn head_obj_round_trips() {
    let dir = std::env::temp_dir().join(format!("vkhair-generate-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("head.obj");
    let mesh = HeadShape::default().mesh(DEFAULT_MESH_RESOLUTION);
    mesh.write_obj(&path).unwrap();
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(size < 1_000_000, "head.obj is {size} bytes");
    let back = Mesh::load_obj(&path).unwrap();
    // tobj renumbers vertices in order of first use: compare triangle corners, not indices.
    assert_eq!(back.vertex_count(), mesh.vertex_count());
    assert_eq!(back.indices.len(), mesh.indices.len());
    for (&i, &j) in back.indices.iter().zip(&mesh.indices) {
        let (i, j) = (i as usize, j as usize);
        assert!(back.positions[i].distance(mesh.positions[j]) < 1e-5);
        assert!(back.normals[i].distance(mesh.normals[j]) < 1e-5);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
