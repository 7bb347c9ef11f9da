//! A hand-made growth mesh (quads, an n-gon, vertices floating a few strand widths off the
//! roots, saved as OBJ) drives `prep`, `render`, `bench` and `view`.

mod common;

use common::*;
use glam::Vec3;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use vkhair::hair::generate::HairStyle;
use vkhair::hair::prep::{prep, PrepParams};

fn scratch() -> PathBuf {
    let dir = manifest_dir().join("target/growth-mesh-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes the groom and an OBJ growth mesh made from its automatic one: triangle pairs merged
/// into quads, one pentagon, every vertex moved `float` strand widths off its root; `z_up`
/// writes the mesh turned z-up (as a z-up scene's export would be).
fn hand_made(dir: &Path, float: f32, z_up: bool) -> (PathBuf, PathBuf, usize) {
    let groom = small_scene(HairStyle::Straight, 3000, 8).groom;
    let hair = dir.join("groom.hair");
    vkhair::hair::write_hair_file(&hair, &groom, "growth mesh test").unwrap();
    let auto = prep(
        &groom,
        &PrepParams {
            guides: 200,
            ..Default::default()
        },
        None,
    )
    .unwrap();
    let mesh = &auto.growth_mesh;
    let width = groom.thickness.iter().fold(0.0f32, |a, &b| a.max(b));
    let mut obj = String::from("# hand-made growth mesh\n");
    for (i, (p, n)) in mesh.positions.iter().zip(&mesh.normals).enumerate() {
        // Off the scalp along the normal and a little sideways, like a retopologized mesh.
        let a = i as f32 * 2.399;
        let side = n.any_orthonormal_vector() * a.cos();
        let mut q = *p + (*n * 0.8 + side * 0.6) * float * width;
        if z_up {
            q = Vec3::new(q.x, -q.z, q.y);
        }
        writeln!(obj, "v {} {} {}", q.x, q.y, q.z).unwrap();
    }
    // Pair each triangle with an unused neighbour across an edge into a quad.
    let tris = &mesh.triangles;
    let mut used = vec![false; tris.len()];
    let mut quads = 0;
    let mut pentagon = false;
    for t in 0..tris.len() {
        if used[t] {
            continue;
        }
        used[t] = true;
        let [a, b, c] = tris[t];
        let partner = (t + 1..tris.len()).find(|&u| {
            !used[u] && {
                let s = tris[u];
                s.contains(&b) && s.contains(&c) && !s.contains(&a)
            }
        });
        match partner {
            Some(u) => {
                used[u] = true;
                let d = *tris[u].iter().find(|&&v| v != b && v != c).unwrap();
                if !pentagon {
                    // One pentagon: the quad plus a vertex beyond edge (c, a), if there is one.
                    if let Some(w) = (0..tris.len()).find(|&w| {
                        !used[w]
                            && tris[w].contains(&c)
                            && tris[w].contains(&a)
                            && !tris[w].contains(&b)
                    }) {
                        used[w] = true;
                        let e = *tris[w].iter().find(|&&v| v != c && v != a).unwrap();
                        writeln!(obj, "f {} {} {} {} {}", a + 1, b + 1, d + 1, c + 1, e + 1)
                            .unwrap();
                        pentagon = true;
                        continue;
                    }
                }
                writeln!(obj, "f {} {} {} {}", a + 1, b + 1, d + 1, c + 1).unwrap();
                quads += 1;
            }
            None => writeln!(obj, "f {} {} {}", a + 1, b + 1, c + 1).unwrap(),
        }
    }
    assert!(quads > 50 && pentagon, "{quads} quads");
    let path = dir.join("hand_made.obj");
    std::fs::write(&path, obj).unwrap();
    (hair, path, mesh.positions.len())
}

fn vkhair(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_vkhair"))
        .args(args)
        .output()
        .expect("running vkhair");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "vkhair {args:?}:\n{text}");
    text
}

#[test]
fn a_hand_made_mesh_drives_prep_render_bench_and_view() {
    let dir = scratch();
    let (hair, obj, vertices) = hand_made(&dir, 3.0, false);
    let (hair, obj) = (hair.to_str().unwrap(), obj.to_str().unwrap());
    let out = dir.join("prep");
    let text = vkhair(&[
        "prep",
        hair,
        "--growth-mesh",
        obj,
        "--out",
        out.to_str().unwrap(),
    ]);
    let coverage: f32 = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("coverage:"))
        .and_then(|v| v.split('%').next())
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no coverage in:\n{text}"));
    assert!(coverage >= 90.0, "coverage {coverage} %:\n{text}");
    assert!(text.contains(&format!("guides: {vertices}")), "{text}");

    // The same guides from the mesh and from prep's folder: the same picture.
    let png = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let common = [
        "--technique",
        "tess",
        "--width",
        "96",
        "--height",
        "96",
        "--msaa",
        "1",
    ];
    let mut from_mesh = vec!["render", "--hair", hair, "--growth-mesh", obj, "--out"];
    let a = png("mesh.png");
    from_mesh.push(&a);
    from_mesh.extend(common);
    vkhair(&from_mesh);
    let prep_dir = out.to_str().unwrap();
    let b = png("prep.png");
    let mut from_prep = vec!["render", "--hair", hair, "--prep", prep_dir, "--out", &b];
    from_prep.extend(common);
    vkhair(&from_prep);
    let (ia, ib) = (image::open(&a).unwrap(), image::open(&b).unwrap());
    assert_eq!(
        ia.as_bytes(),
        ib.as_bytes(),
        "--growth-mesh and --prep differ"
    );

    let bench_out = dir.join("bench");
    let bench = vkhair(&[
        "bench",
        "--hair",
        hair,
        "--growth-mesh",
        obj,
        "--techniques",
        "tess",
        "--frames",
        "1",
        "--warmup",
        "0",
        "--width",
        "64",
        "--height",
        "64",
        "--out",
        bench_out.to_str().unwrap(),
    ]);
    let json = std::fs::read_to_string(bench_out.join("bench.json")).unwrap();
    assert!(json.contains("growth mesh"), "{bench}\n{json}");

    if Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .is_ok_and(|o| o.status.success())
    {
        let shot = png("view.png");
        let out = Command::new("xvfb-run")
            .args(["-a", "-s", "-screen 0 640x480x24"])
            .arg(env!("CARGO_BIN_EXE_vkhair"))
            .args([
                "view",
                "--hair",
                hair,
                "--growth-mesh",
                obj,
                "--technique",
                "tess",
                "--frames",
                "2",
                "--width",
                "96",
                "--height",
                "96",
                "--msaa",
                "1",
                "--no-overlay",
                "--screenshot",
                &shot,
            ])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(Path::new(&shot).exists());
    } else {
        eprintln!("skipping the viewer: xvfb-run is not installed");
    }
}

#[test]
fn floating_and_turned_meshes_still_cover_and_sit_on_roots() {
    for z_up in [false, true] {
        let dir = scratch().join(format!("float-{z_up}"));
        std::fs::create_dir_all(&dir).unwrap();
        let (hair, obj, _) = hand_made(&dir, 5.0, z_up);
        let groom = vkhair::scene::load_scene(Some(&hair), None).unwrap().groom;
        let mesh = vkhair::geometry::mesh::Mesh::load_obj(&obj).unwrap();
        let p = vkhair::hair::prep::guides_from_mesh(&groom, &mesh, &PrepParams::default(), None)
            .unwrap();
        assert!(p.summary.coverage >= 0.9, "z-up {z_up}: {}", p.summary);
        let roots: Vec<Vec3> = (0..groom.strand_count())
            .map(|s| groom.strand(s)[0])
            .collect();
        for v in &p.growth_mesh.positions {
            assert!(roots.contains(v), "vertex {v} is not on a root");
        }
    }
}
