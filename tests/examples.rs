//! The examples as a user runs them: each with no arguments, in an empty folder, exits 0 and
//! writes a PNG with hair in it. `cargo test` builds the examples before it runs the tests; a
//! run that selects test targets alone (`--test examples`) needs `cargo build --examples` first.

use std::path::{Path, PathBuf};
use std::process::Command;

/// `target/<profile>/examples/<name>`, next to this test's `target/<profile>/deps/`.
fn example(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("the test's own path");
    let profile = exe
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>/deps/");
    let path = profile
        .join("examples")
        .join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    assert!(
        path.exists(),
        "{} is not built: `cargo test` builds the examples, `cargo build --examples` too",
        path.display()
    );
    path
}

/// Runs example `name` in a new empty folder and returns its PNG.
fn run(name: &str, png: &str) -> image::RgbaImage {
    let dir = std::env::temp_dir().join(format!("vkhair-example-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new(example(name))
        .current_dir(&dir)
        .output()
        .unwrap_or_else(|e| panic!("running the {name} example: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    eprintln!("{name}: {}{}", stdout, String::from_utf8_lossy(&out.stderr));
    assert!(
        out.status.success(),
        "the {name} example exited with {}",
        out.status
    );
    let image = image::open(dir.join(png))
        .unwrap_or_else(|e| panic!("the {name} example's {png}: {e}"))
        .to_rgba8();
    std::fs::remove_dir_all(&dir).ok();
    image
}

/// Pixels that differ from the top-left one (the background).
fn drawn_pixels(image: &image::RgbaImage) -> usize {
    let background = *image.get_pixel(0, 0);
    image.pixels().filter(|&&p| p != background).count()
}

#[test]
fn the_offscreen_example_writes_a_picture_of_hair() {
    let image = run("offscreen", "offscreen.png");
    assert_eq!(image.dimensions(), (640, 480));
    let drawn = drawn_pixels(&image);
    assert!(
        drawn > 640 * 480 / 20,
        "offscreen.png is nearly blank ({drawn} pixels drawn)"
    );
}

#[test]
fn the_embed_ash_example_writes_its_frame_with_hair() {
    let image = run("embed_ash", "embed_ash.png");
    assert_eq!(image.dimensions(), (640, 480));
    let drawn = drawn_pixels(&image);
    assert!(
        drawn > 640 * 480 / 20,
        "embed_ash.png is nearly blank ({drawn} pixels drawn)"
    );
}
