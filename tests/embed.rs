//! vkhair in an application's own Vulkan frame (`examples/embed_ash`): the application makes
//! the instance, device, images and a box of its own, vkhair draws the hair into the same
//! images. Its hair matches `vkhair render`'s of the same groom, camera and light; the box hides
//! the hair behind it; the images come back in the layouts the API documents (the
//! application's own pass after vkhair's loads them in those layouts, under the validation
//! layer); validation, synchronization validation included, is clean; the Vulkan 1.1 path
//! works; given the application's allocator, vkhair allocates from it and frees what it took.

mod common;

#[path = "../examples/embed_ash/app/mod.rs"]
mod app;

use common::*;
use vkhair::gpu::{Via, VulkanCap};
use vkhair::render::{render_offscreen, RenderSettings, ShadowMode, ShadowSettings, Technique};

fn options(with_box: bool, hair: bool) -> app::Options {
    app::Options {
        width: 256,
        height: 200,
        with_box,
        hair,
        vulkan: None,
        validation: true,
        shared_allocator: false,
        settings: RenderSettings {
            technique: Technique::Tess,
            time: 1.0,
            shadows: ShadowSettings {
                mode: ShadowMode::Pcf,
                size: 512,
                ..ShadowSettings::default()
            },
            ..RenderSettings::default()
        },
    }
}

fn assert_clean(what: &str, out: &app::Output) {
    assert!(
        out.messages.is_empty(),
        "{what}: {} validation message(s), the first: {}",
        out.messages.len(),
        out.messages[0]
    );
}

#[test]
fn embedded_hair_is_vkhair_renders_and_the_applications_box_hides_it() {
    let hair = app::run(&options(false, true)).unwrap();
    assert_clean("hair alone", &hair);
    // `vkhair render`'s path: the same groom (no head), settings and framing.
    let ctx = context();
    let reference = render_offscreen(&ctx, &hair.scene, &hair.settings).unwrap();
    let (d, _) = diff_images(&hair.image, &reference.image);
    eprintln!(
        "embedded against render_offscreen: mean {:.3}, p99 {}, max {}",
        d.mean, d.p99, d.max
    );
    assert!(
        d.mean <= GOLDEN_TOLERANCE.mean && d.p99 <= GOLDEN_TOLERANCE.p99,
        "the embedded hair differs from render_offscreen's: {d:?}"
    );
    assert!(
        hair_pixels(&hair.image) > 2000,
        "the embedded frame shows hair"
    );

    let with_box = app::run(&options(true, true)).unwrap();
    assert_clean("hair and box", &with_box);
    let box_alone = app::run(&options(true, false)).unwrap();
    assert_clean("box alone", &box_alone);
    let (x0, y0, x1, y1) = with_box.box_pixels.unwrap();
    assert!(
        x1 > x0 + 10 && y1 > y0 + 10,
        "the box covers {x0},{y0}-{x1},{y1}"
    );
    let (mut hidden, mut covered) = (0, 0);
    for y in y0..y1 {
        for x in x0..x1 {
            // Hair drawn there without the box, and the box drawn over it with the hair.
            if hair.image.get_pixel(x, y) != reference.image.get_pixel(0, 0) {
                covered += 1;
            }
            if with_box.image.get_pixel(x, y) == box_alone.image.get_pixel(x, y) {
                hidden += 1;
            }
        }
    }
    let area = (x1 - x0) * (y1 - y0);
    eprintln!(
        "box: {area} pixels, {covered} of them hair without the box, {hidden} unchanged by it"
    );
    assert!(covered > area / 4, "the box stands in front of hair");
    assert_eq!(hidden, area, "hair shows through the application's box");
    // Outside the box the hair is as before.
    let (d, _) = diff_images(&with_box.image, &box_alone.image);
    assert!(d.max > 0, "the hair is drawn around the box");
}

#[test]
fn the_vulkan_1_1_path_works_through_the_embedding() {
    let mut o = options(true, true);
    let default = app::run(&o).unwrap();
    o.vulkan = Some(VulkanCap::parse("1.1").unwrap());
    let old = app::run(&o).unwrap();
    assert_clean("Vulkan 1.1", &old);
    // A Vulkan 1.1 device without 1.3's extensions: render passes, not dynamic rendering.
    assert_eq!(old.rendering, Via::Fallback);
    let (d, _) = diff_images(&default.image, &old.image);
    eprintln!("1.1 against default: mean {:.3}, max {}", d.mean, d.max);
    assert!(
        d.mean <= GOLDEN_TOLERANCE.mean && d.p99 <= GOLDEN_TOLERANCE.p99,
        "the Vulkan 1.1 path draws another frame: {d:?}"
    );
}

#[test]
fn vkhair_allocates_from_the_applications_allocator_and_frees_what_it_took() {
    let own = app::run(&options(true, true)).unwrap();
    let mut o = options(true, true);
    o.shared_allocator = true;
    let shared = app::run(&o).unwrap();
    assert_clean("shared allocator", &shared);
    let (during, after) = shared.shared_allocations.unwrap();
    eprintln!("shared allocator: {during} live allocations with vkhair's renderer, {after} after");
    assert!(
        during > 0,
        "vkhair allocated nothing from the application's allocator"
    );
    assert_eq!(after, 0, "vkhair's objects left allocations behind");
    let (d, _) = diff_images(&own.image, &shared.image);
    assert_eq!(d.max, 0, "the shared allocator changes the frame: {d:?}");
}

/// Pixels that are not the background.
fn hair_pixels(image: &image::RgbaImage) -> usize {
    let background = *image.get_pixel(0, 0);
    image.pixels().filter(|&&p| p != background).count()
}
