//! vkhair's hair in an application's own Vulkan frame.
//!
//! `cargo run --release --example embed_ash [OUT.png]`: a minimal ash application makes its own
//! instance, device, color and depth images and draws a box of its own, then asks vkhair to draw
//! the built-in groom into the same images, with the application's camera matrices; the box
//! hides the hair behind it. The frame goes to `embed_ash.png`. The application is `app/`.

mod app;

fn main() -> anyhow::Result<()> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "embed_ash.png".into());
    let out = app::run(&app::Options::default())?;
    out.image.save(&path)?;
    println!(
        "{path}: {}x{} on {}, the application's box and {}'s hair",
        out.image.width(),
        out.image.height(),
        out.device,
        out.settings.technique
    );
    Ok(())
}
