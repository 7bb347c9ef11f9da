//! A groom to a PNG with vkhair's own Vulkan context.
//!
//! `cargo run --release --example offscreen [GROOM] [OUT.png]`: the built-in scene (or GROOM,
//! any format vkhair reads) drawn by the thesis technique (tessellated follow strands,
//! Kajiya-Kay, PCF shadows) to `offscreen.png`.

use vkhair::gpu::{Context, ContextOptions};
use vkhair::hair::import::ImportOptions;
use vkhair::render::{render_offscreen, RenderSettings, Technique};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let groom = args.next();
    let out = args.next().unwrap_or_else(|| "offscreen.png".into());

    // The groom (and, for the built-in one, its head) in scene units, y up.
    let scene = vkhair::scene::load_scene_with(
        groom.as_deref().map(std::path::Path::new),
        None,
        &ImportOptions::default(),
    )?;
    let settings = RenderSettings {
        width: 640,
        height: 480,
        technique: Technique::Tess,
        ..RenderSettings::default()
    };
    // A context on the best device there is (a GPU before the CPU driver).
    let ctx = Context::new(&ContextOptions::default())?;
    // Picks the guide strands, builds the growth mesh, draws one frame and reads it back.
    let frame = render_offscreen(&ctx, &scene, &settings)?;
    frame.image.save(&out)?;
    println!(
        "{out}: {} strands drawn as {} on {}",
        scene.groom.strand_count(),
        settings.technique,
        ctx.info().name
    );
    Ok(())
}
