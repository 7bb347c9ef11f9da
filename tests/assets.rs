//! The committed default scene is exactly what `vkhair generate` makes.

mod common;

use vkhair::geometry::mesh::Mesh;
use vkhair::hair::generate::GroomParams;
use vkhair::hair::read_hair_file;
use vkhair::scene;

#[test]
fn committed_assets_match_the_generator() {
    let dir = scene::default_asset_dir();
    let groom = read_hair_file(&dir.join(scene::DEFAULT_HAIR))
        .expect("assets/default.hair (run `vkhair generate`)");
    let head = Mesh::load_obj(dir.join(scene::DEFAULT_HEAD))
        .expect("assets/head.obj (run `vkhair generate`)");
    let (shape, expected) = scene::default_scene_data(&GroomParams::default());
    assert_eq!(groom.strand_count(), 10_000);
    assert_eq!(groom.point_count(), 160_000);
    assert_eq!(groom.strand_offsets, expected.strand_offsets);
    // Bit-exact on the machine that wrote them; a small tolerance covers other libm builds.
    let worst = groom
        .points
        .iter()
        .zip(&expected.points)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0f32, f32::max);
    assert!(
        worst < 1e-3,
        "assets/default.hair is stale by up to {worst} cm: rerun `vkhair generate`"
    );
    let expected_head = shape.mesh(scene::HEAD_RESOLUTION);
    assert_eq!(head.triangle_count(), expected_head.triangle_count());
    let (lo, hi) = head.bounds();
    let (elo, ehi) = expected_head.bounds();
    assert!(lo.distance(elo) < 1e-3 && hi.distance(ehi) < 1e-3);
    // The head carries its albedo: skin, and a darker scalp under the hair.
    assert_eq!(head.colors.len(), head.positions.len());
    let crown = head
        .positions
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.y.total_cmp(&b.1.y))
        .unwrap()
        .0;
    let chin = head
        .positions
        .iter()
        .enumerate()
        .filter(|(_, p)| p.z > 5.0)
        .min_by(|a, b| a.1.y.total_cmp(&b.1.y))
        .unwrap()
        .0;
    assert!(
        head.colors[crown].length() < 0.5 * head.colors[chin].length(),
        "scalp {} vs skin {}",
        head.colors[crown],
        head.colors[chin]
    );
    let size = std::fs::metadata(dir.join(scene::DEFAULT_HAIR))
        .unwrap()
        .len()
        + std::fs::metadata(dir.join(scene::DEFAULT_HEAD))
            .unwrap()
            .len();
    assert!(
        size < 6 * 1024 * 1024,
        "committed assets grew to {size} bytes"
    );
}
