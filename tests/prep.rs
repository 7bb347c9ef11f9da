//! Guide strands and automatic growth mesh (`vkhair::hair::prep`): spread of the guides, shape
//! and orientation of the growth mesh, coverage and reconstruction error on synthetic and
//! generated grooms, the user-mesh workflow, bad inputs, and the TressFX grooms when present.

use std::path::{Path, PathBuf};

use glam::Vec3;
use vkhair::geometry::head::HeadShape;
use vkhair::geometry::mesh::Mesh;
use vkhair::hair::generate::{generate_groom, GroomParams, HairStyle};
use vkhair::hair::prep::{
    guides_from_growth_mesh, prep, reconstruction_error_multi, reconstruction_error_single,
    write_outputs, PrepError, PrepParams, Prepared,
};
use vkhair::hair::{read_hair_file, Groom};

/// A groom from explicit strands (root first); thickness 0.5, opaque, brown.
fn groom_from_strands(strands: &[Vec<Vec3>]) -> Groom {
    let mut g = Groom::new();
    for s in strands {
        g.points.extend_from_slice(s);
        g.end_strand();
    }
    let n = g.points.len();
    g.thickness = vec![0.5; n];
    g.transparency = vec![0.0; n];
    g.colors = vec![Vec3::new(0.5, 0.3, 0.2); n];
    g
}

const CAP_RADIUS: f32 = 10.0;

/// Roots on a sphere cap (radius 10, up to 70° from +y), Fibonacci spiral (even, no grid).
fn cap_roots(n: usize) -> Vec<Vec3> {
    let cos_max = 70f32.to_radians().cos();
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    (0..n)
        .map(|i| {
            let y = 1.0 - (1.0 - cos_max) * (i as f32 + 0.5) / n as f32;
            let r = (1.0 - y * y).sqrt();
            let a = golden * i as f32;
            Vec3::new(r * a.cos(), y, r * a.sin()) * CAP_RADIUS
        })
        .collect()
}

/// Straight strands of `points(i)` points and length 8 along the cap normal, bent smoothly
/// backwards (a smooth field, so interpolation can reproduce it).
fn cap_groom(n: usize, points: impl Fn(usize) -> usize) -> Groom {
    let strands: Vec<Vec<Vec3>> = cap_roots(n)
        .into_iter()
        .enumerate()
        .map(|(i, r)| {
            let m = points(i);
            let normal = r.normalize();
            (0..m)
                .map(|k| {
                    let t = k as f32 / (m - 1) as f32;
                    r + normal * (8.0 * t) + Vec3::new(0.0, -1.0, -1.0) * (2.0 * t * t)
                })
                .collect()
        })
        .collect();
    groom_from_strands(&strands)
}

fn generated(style: HairStyle, strands: usize) -> Groom {
    let params = GroomParams {
        style,
        strands,
        points_per_strand: 16,
        ..Default::default()
    };
    generate_groom(&HeadShape::default(), &params)
}

/// Distance from each guide root to its nearest other guide root (brute force: few guides).
fn guide_nn(p: &Prepared) -> Vec<f32> {
    let pos = &p.growth_mesh.positions;
    pos.iter()
        .enumerate()
        .map(|(i, a)| {
            pos.iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, b)| a.distance(*b))
                .fold(f32::INFINITY, f32::min)
        })
        .collect()
}

fn median(mut v: Vec<f32>) -> f32 {
    v.sort_by(f32::total_cmp);
    v[v.len() / 2]
}

/// Mesh invariants every successful run must satisfy.
fn check_mesh_invariants(p: &Prepared) {
    let m = &p.growth_mesh;
    assert_eq!(m.positions.len(), p.guides.len());
    assert_eq!(m.normals.len(), p.guides.len());
    for (g, (&pos, &n)) in p.guides.iter().zip(m.positions.iter().zip(&m.normals)) {
        assert_eq!(g.root, pos);
        assert_eq!(g.points[0], pos);
        assert!((n.length() - 1.0).abs() < 1e-4, "normal {n} not unit");
        assert_eq!(g.normal, n);
        assert_eq!(g.points.len(), g.thickness.len());
        assert_eq!(g.points.len(), g.colors.len());
    }
    let mut seen = std::collections::HashSet::new();
    for t in &m.triangles {
        assert!(t.iter().all(|&i| (i as usize) < m.positions.len()));
        assert!(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
        let mut key = *t;
        key.sort();
        assert!(seen.insert(key), "duplicate triangle {t:?}");
    }
    // Every undirected edge is used by at most two triangles, every directed edge once
    // (manifold and consistently wound).
    let mut directed = std::collections::HashSet::new();
    for t in &m.triangles {
        for e in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            assert!(directed.insert(e), "directed edge {e:?} used twice");
        }
    }
    let mut sources: Vec<usize> = p.guides.iter().map(|g| g.source_strand).collect();
    sources.sort();
    sources.dedup();
    assert_eq!(sources.len(), p.guides.len(), "a strand was used twice");
}

#[test]
fn sphere_cap_guides_are_even_and_mesh_is_clean() {
    let groom = cap_groom(10_000, |_| 16);
    let p = prep(&groom, &PrepParams::default(), None).unwrap();
    check_mesh_invariants(&p);
    assert_eq!(p.guides.len(), 418);

    // Evenly spread: farthest-point sampling covers every root within the smallest guide
    // spacing, and the spacing varies little.
    let nn = guide_nn(&p);
    let min_nn = nn.iter().copied().fold(f32::INFINITY, f32::min);
    let med = median(nn.clone());
    let covering = (0..groom.strand_count())
        .map(|i| {
            let r = groom.strand(i)[0];
            p.growth_mesh
                .positions
                .iter()
                .map(|g| g.distance(r))
                .fold(f32::INFINITY, f32::min)
        })
        .fold(0.0f32, f32::max);
    assert!(
        covering <= min_nn * 1.001,
        "covering {covering} > min spacing {min_nn}"
    );
    assert!(min_nn > 0.6 * med, "min spacing {min_nn} vs median {med}");

    // No triangle spans much more than the guide spacing.
    let m = &p.growth_mesh;
    for t in &m.triangles {
        for e in 0..3 {
            let len = m.positions[t[e] as usize].distance(m.positions[t[(e + 1) % 3] as usize]);
            assert!(len < 3.0 * med, "edge {len} vs spacing {med}");
        }
    }
    // A cap of 418 evenly spread points triangulates into ~2 triangles per vertex.
    assert!(m.triangles.len() > 780, "{} triangles", m.triangles.len());

    // Outward: vertex normals ≈ the sphere normal, faces wound outward.
    for (pos, n) in m.positions.iter().zip(&m.normals) {
        assert!(n.dot(pos.normalize()) > 0.95, "normal {n} at {pos}");
    }
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.positions[i as usize]);
        assert!(
            (b - a).cross(c - a).dot(a + b + c) > 0.0,
            "inward triangle {t:?}"
        );
    }

    eprintln!("{}", p.summary);
    // Measured: coverage 1.0, single ≈ 0.0027, multi ≈ 0.0003 of the diagonal.
    let s = &p.summary;
    assert!(s.coverage > 0.99, "{s}");
    assert!(s.error_multi <= s.error_single, "{s}");
    assert!(s.error_single < 0.01, "{s}");
    assert!(s.error_multi < 0.002, "{s}");
    assert_eq!(s.error_single, reconstruction_error_single(&groom, &p));
    assert_eq!(s.error_multi, reconstruction_error_multi(&groom, &p));
}

#[test]
fn generated_styles() {
    let head = HeadShape::default();
    for style in [HairStyle::Straight, HairStyle::Wavy, HairStyle::Curly] {
        let groom = generated(style, 5000);
        let p = prep(&groom, &PrepParams::default(), None).unwrap();
        check_mesh_invariants(&p);
        eprintln!("{style}:\n{}", p.summary);
        let s = &p.summary;
        assert_eq!(s.guides, 418);
        assert!(s.coverage > 0.98, "{style}: {s}");
        assert!(s.error_multi <= s.error_single, "{style}: {s}");
        // Measured (10k strands): single 3.0–3.7 %, multi 2.6–3.1 %: the generator jitters
        // every strand's length by ±15 %, which no interpolation can reproduce.
        assert!(s.error_single < 0.05, "{style}: {s}");
        // Normals point out of the head.
        let m = &p.growth_mesh;
        for (pos, n) in m.positions.iter().zip(&m.normals) {
            assert!(
                n.dot(head.normal(*pos)) > 0.5,
                "{style}: normal {n} at {pos}"
            );
        }
        let med = s.median_spacing;
        for t in &m.triangles {
            for e in 0..3 {
                let a = m.positions[t[e] as usize];
                let b = m.positions[t[(e + 1) % 3] as usize];
                assert!(a.distance(b) < 3.0 * med, "{style}: edge {}", a.distance(b));
            }
        }
    }
}

#[test]
fn variation_weighting_still_covers() {
    let groom = generated(HairStyle::Curly, 3000);
    let params = PrepParams {
        variation_weight: 1.0,
        ..Default::default()
    };
    let p = prep(&groom, &params, None).unwrap();
    check_mesh_invariants(&p);
    assert_eq!(p.guides.len(), 418);
    assert!(p.summary.coverage > 0.95, "{}", p.summary);
}

#[test]
fn thickness_tapers_to_zero_at_the_tip() {
    let groom = cap_groom(500, |_| 16);
    let p = prep(&groom, &PrepParams::default(), None).unwrap();
    for g in &p.guides {
        assert_eq!(g.thickness[0], 0.5);
        assert_eq!(g.thickness[4], 0.5); // up to half the length: the file's value
        assert_eq!(*g.thickness.last().unwrap(), 0.0);
        assert!(g.thickness.windows(2).all(|w| w[1] <= w[0]));
    }
    let keep = PrepParams {
        taper_start: 1.0,
        ..Default::default()
    };
    let p = prep(&groom, &keep, None).unwrap();
    assert!(p
        .guides
        .iter()
        .all(|g| g.thickness.iter().all(|&t| t == 0.5)));
}

#[test]
fn progress_is_monotonic_and_deterministic() {
    let groom = cap_groom(3000, |_| 8);
    let seen = std::cell::RefCell::new(Vec::new());
    let cb = |x: f32| seen.borrow_mut().push(x);
    let a = prep(&groom, &PrepParams::default(), Some(&cb)).unwrap();
    let seen = seen.into_inner();
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "{seen:?}");
    assert_eq!(*seen.last().unwrap(), 1.0);
    let b = prep(&groom, &PrepParams::default(), None).unwrap();
    assert_eq!(a.guides, b.guides);
    assert_eq!(a.growth_mesh, b.growth_mesh);
}

/// The thesis workflow: a user mesh made from a jittered subset of the roots, as an OBJ
/// loader delivers it (one vertex per triangle corner), over strands of varying length.
#[test]
fn user_mesh_takes_nearest_unused_strands() {
    let groom = cap_groom(4000, |i| 4 + i % 13);
    let auto = prep(
        &groom,
        &PrepParams {
            guides: 150,
            ..Default::default()
        },
        None,
    )
    .unwrap();
    let spacing = auto.summary.median_spacing;
    // Jitter each vertex by up to 0.3 × spacing (deterministically), then unweld.
    let verts: Vec<Vec3> = auto
        .growth_mesh
        .positions
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let a = i as f32 * 2.399;
            p + Vec3::new(a.cos(), 0.3 * a.sin(), a.sin()) * (0.3 * spacing)
        })
        .collect();
    let mut soup = Vec::new();
    let mut tris = Vec::new();
    for t in &auto.growth_mesh.triangles {
        let base = soup.len() as u32;
        soup.extend(t.iter().map(|&i| verts[i as usize]));
        tris.push([base, base + 1, base + 2]);
    }
    // Plus a repeated vertex and a triangle that collapses when welded.
    soup.push(soup[0]);
    tris.push([0, soup.len() as u32 - 1, 1]);

    let p = guides_from_growth_mesh(&groom, &soup, &tris, &PrepParams::default(), None).unwrap();
    check_mesh_invariants(&p);
    let distinct: std::collections::HashSet<[u32; 3]> = soup
        .iter()
        .map(|v| v.to_array().map(f32::to_bits))
        .collect();
    assert_eq!(p.guides.len(), distinct.len(), "welded vertex count");
    assert_eq!(
        p.growth_mesh.triangles.len(),
        auto.growth_mesh.triangles.len()
    );
    for (g, v) in p.guides.iter().zip(&p.growth_mesh.positions) {
        // The vertex floated 0.3 spacings off the scalp, within the tolerance: it moved onto
        // the root of its strand, which is one of the nearest, and the guide is that strand.
        let src = groom.strand(g.source_strand);
        assert_eq!(*v, src[0]);
        assert_eq!(g.root, src[0]);
        assert_eq!(g.points, src);
        let jittered = verts
            .iter()
            .map(|w| w.distance(*v))
            .fold(f32::INFINITY, f32::min);
        assert!(jittered < 0.5 * spacing);
    }
    let s = &p.summary;
    assert!(s.coverage > 0.9, "{s}");
    assert!(s.error_multi <= s.error_single, "{s}");
    for (pos, n) in p.growth_mesh.positions.iter().zip(&p.growth_mesh.normals) {
        assert!(n.dot(pos.normalize()) > 0.9);
    }

    // Inward-wound input is flipped to face outward.
    let flipped: Vec<[u32; 3]> = tris.iter().map(|t| [t[0], t[2], t[1]]).collect();
    let q = guides_from_growth_mesh(&groom, &soup, &flipped, &PrepParams::default(), None).unwrap();
    for (pos, n) in q.growth_mesh.positions.iter().zip(&q.growth_mesh.normals) {
        assert!(n.dot(pos.normalize()) > 0.9);
    }

    // All vertices at one place: every vertex still gets its own strand (no strand twice).
    let same = vec![Vec3::new(0.0, CAP_RADIUS, 0.0); 3];
    let q = guides_from_growth_mesh(
        &groom,
        &same,
        &[],
        &PrepParams {
            weld_epsilon: 0.0,
            ..Default::default()
        },
        None,
    )
    .unwrap();
    assert_eq!(q.guides.len(), 1, "bitwise duplicates weld to one vertex");
}

#[test]
fn user_mesh_every_strand_once_even_when_crowded() {
    // 50 strands, 50 vertices all near one root: each vertex must get a different strand.
    let groom = cap_groom(50, |_| 5);
    let verts: Vec<Vec3> = (0..50)
        .map(|i| Vec3::new(0.0, CAP_RADIUS, 0.0) + Vec3::X * (i as f32 * 1e-3))
        .collect();
    let p = guides_from_growth_mesh(&groom, &verts, &[], &PrepParams::default(), None).unwrap();
    let mut s: Vec<usize> = p.guides.iter().map(|g| g.source_strand).collect();
    s.sort();
    assert_eq!(s, (0..50).collect::<Vec<_>>());
    assert!(
        !p.summary.warnings.is_empty(),
        "far strands and no triangles are reported"
    );
}

#[test]
fn bad_inputs_give_clear_errors() {
    let default = PrepParams::default();
    let empty = groom_from_strands(&[]);
    assert!(matches!(
        prep(&empty, &default, None),
        Err(PrepError::NoStrands)
    ));

    let one = groom_from_strands(&[vec![Vec3::ZERO, Vec3::Y]]);
    assert!(matches!(
        prep(&one, &default, None),
        Err(PrepError::TooFewRoots { distinct: 1 })
    ));

    let same_root = groom_from_strands(&vec![vec![Vec3::ZERO, Vec3::Y]; 100]);
    assert!(matches!(
        prep(&same_root, &default, None),
        Err(PrepError::TooFewRoots { distinct: 1 })
    ));

    let line: Vec<Vec<Vec3>> = (0..500)
        .map(|i| {
            let r = Vec3::new(i as f32 * 0.1, 2.0, -1.0);
            vec![r, r + Vec3::Y]
        })
        .collect();
    let err = prep(&groom_from_strands(&line), &default, None).unwrap_err();
    assert!(matches!(err, PrepError::CollinearRoots { .. }), "{err}");

    let mut nan = cap_groom(10, |_| 3);
    nan.points[4].x = f32::NAN;
    assert!(matches!(
        prep(&nan, &default, None),
        Err(PrepError::InvalidGroom(_))
    ));

    let cap = cap_groom(500, |_| 4);
    let two = PrepParams {
        guides: 2,
        ..Default::default()
    };
    assert!(matches!(
        prep(&cap, &two, None),
        Err(PrepError::TooFewGuides(2))
    ));

    // User meshes.
    let far: Vec<Vec3> = cap_roots(20)
        .iter()
        .map(|&r| r + Vec3::splat(1000.0))
        .collect();
    let err = guides_from_growth_mesh(&cap, &far, &[[0, 1, 2]], &default, None).unwrap_err();
    assert!(matches!(err, PrepError::MeshFarFromRoots { .. }), "{err}");
    let many = cap_roots(600);
    let err = guides_from_growth_mesh(&cap, &many, &[], &default, None).unwrap_err();
    assert!(
        matches!(
            err,
            PrepError::MoreVerticesThanStrands {
                vertices: 600,
                strands: 500
            }
        ),
        "{err}"
    );
    let err = guides_from_growth_mesh(&cap, &[], &[], &default, None).unwrap_err();
    assert!(matches!(err, PrepError::InvalidMesh(_)), "{err}");
    let err = guides_from_growth_mesh(&cap, &many[..3], &[[0, 1, 7]], &default, None).unwrap_err();
    assert!(matches!(err, PrepError::InvalidMesh(_)), "{err}");
    assert!(guides_from_growth_mesh(&empty, &many[..3], &[], &default, None).is_err());
}

#[test]
fn degenerate_but_valid_inputs_have_documented_fallbacks() {
    let default = PrepParams::default();
    // Fewer strands than guides: every strand becomes a guide, with a warning.
    let small = cap_groom(100, |_| 6);
    let p = prep(&small, &default, None).unwrap();
    check_mesh_invariants(&p);
    assert_eq!(p.guides.len(), 100);
    assert_eq!(p.summary.requested_guides, 418);
    assert_eq!(p.summary.warnings.len(), 1);
    assert!(
        p.summary.error_single < 1e-6,
        "every strand is its own guide"
    );

    // Duplicate roots: every strand three times; guides get distinct positions.
    let mut strands = Vec::new();
    for i in 0..small.strand_count() {
        for _ in 0..3 {
            strands.push(small.strand(i).to_vec());
        }
    }
    let dup = groom_from_strands(&strands);
    let p = prep(&dup, &default, None).unwrap();
    check_mesh_invariants(&p);
    assert_eq!(p.guides.len(), 100);
    let nn = guide_nn(&p);
    assert!(nn.iter().all(|&d| d > 0.0));

    // A flat patch of fur (roots on a plane, hair along +z): triangulates; normals are +z.
    let flat: Vec<Vec<Vec3>> = (0..3000)
        .map(|i| {
            let a = i as f32 * 2.399_963;
            let r = (i as f32 / 3000.0).sqrt() * 10.0;
            let root = Vec3::new(r * a.cos(), r * a.sin(), 0.0);
            vec![
                root,
                root + Vec3::new(0.3, 0.0, 1.0),
                root + Vec3::new(0.8, 0.0, 1.8),
            ]
        })
        .collect();
    let flat = groom_from_strands(&flat);
    let p = prep(&flat, &default, None).unwrap();
    check_mesh_invariants(&p);
    assert!(p.summary.coverage > 0.95, "{}", p.summary);
    assert!(p.growth_mesh.normals.iter().all(|n| n.z > 0.999));
    // Translation-only interpolation is exact for identical strands.
    assert!(p.summary.error_single < 1e-5 && p.summary.error_multi < 1e-5);

    // Nearly collinear: a strip 1000× longer than wide. Must finish (either way) quickly.
    let strip: Vec<Vec<Vec3>> = (0..2000)
        .map(|i| {
            let root = Vec3::new(i as f32 * 0.01, (i % 7) as f32 * 2e-5, 0.0);
            vec![root, root + Vec3::Z]
        })
        .collect();
    let _ = prep(&groom_from_strands(&strip), &default, None);

    // Exactly three strands: one triangle.
    let three = groom_from_strands(&[
        vec![Vec3::ZERO, Vec3::Z],
        vec![Vec3::X, Vec3::X + Vec3::Z],
        vec![Vec3::Y, Vec3::Y + Vec3::Z],
    ]);
    let p = prep(&three, &default, None).unwrap();
    assert_eq!(p.growth_mesh.triangles.len(), 1);
    assert!(p.growth_mesh.normals.iter().all(|n| n.z > 0.999));
}

#[test]
fn outputs_round_trip() {
    let groom = cap_groom(2000, |i| 5 + i % 3);
    let p = prep(&groom, &PrepParams::default(), None).unwrap();
    let dir = std::env::temp_dir().join(format!("vkhair-prep-test-{}", std::process::id()));
    write_outputs(&p, &dir).unwrap();
    let guides = read_hair_file(&dir.join("guides.hair")).unwrap();
    assert_eq!(guides.strand_count(), p.guides.len());
    assert_eq!(guides.strand(3), &p.guides[3].points[..]);
    let mesh = Mesh::load_obj(dir.join("growth_mesh.obj")).unwrap();
    assert_eq!(mesh.vertex_count(), p.guides.len());
    assert_eq!(mesh.triangle_count(), p.growth_mesh.triangles.len());
    let summary = std::fs::read_to_string(dir.join("summary.txt")).unwrap();
    assert!(summary.contains("coverage"), "{summary}");
    // And back through the user-mesh path: the same guides come out.
    let again =
        vkhair::hair::prep::guides_from_mesh(&groom, &mesh, &PrepParams::default(), None).unwrap();
    // (The OBJ loader may renumber vertices, so compare as sets.)
    let mut a: Vec<usize> = p.guides.iter().map(|g| g.source_strand).collect();
    let mut b: Vec<usize> = again.guides.iter().map(|g| g.source_strand).collect();
    a.sort();
    b.sort();
    assert_eq!(a, b);
    std::fs::remove_dir_all(&dir).unwrap();
}

fn tressfx(name: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/tressfx")
        .join(name);
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipping: {} not found", p.display());
        None
    }
}

/// The TressFX grooms (read-only shared data). Measured with 418 guides: ponytail coverage
/// 94 %, single 2.3 % / multi 2.1 %; Ratboy mohawk 100 %, 0.93 % / 0.70 %; bear 90 %,
/// 0.28 % / 0.24 % (its legs and snout are thinner than the guide spacing).
#[test]
fn real_grooms() {
    for (name, min_coverage) in [
        ("ponytail_tressfx.hair", 0.92),
        ("ratboy_mohawk_tressfx.hair", 0.98),
        ("bear_tressfx.hair", 0.87),
    ] {
        let Some(path) = tressfx(name) else { continue };
        let groom = read_hair_file(&path).unwrap();
        let p = prep(&groom, &PrepParams::default(), None).unwrap();
        eprintln!("{name}:\n{}", p.summary);
        check_mesh_invariants(&p);
        let s = &p.summary;
        assert_eq!(s.guides, 418);
        assert!(s.coverage > min_coverage, "{name}: {s}");
        assert!(s.error_multi <= s.error_single, "{name}: {s}");
        assert!(s.error_single < 0.03, "{name}: {s}");
    }
}
