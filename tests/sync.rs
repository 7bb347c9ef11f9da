//! Synchronization: every test context runs the Khronos synchronization validation, which
//! reports the hazards lavapipe's in-order execution hides (a GPU shows them as flicker). A
//! deliberately missing barrier must be reported, and every technique with every shadow mode,
//! two frames back to back in one command buffer (as a GPU overlaps consecutive frames), must
//! be clean.

mod common;

use common::*;
use vkhair::gpu::{vk, Buffer, ImageUse, MemoryLocation};
use vkhair::hair::generate::HairStyle;
use vkhair::render::{
    default_frame_state, RenderSettings, RenderTargets, Renderer, ShadingRate, ShadowMode,
    ShadowSettings, TargetFormats, Technique,
};

#[test]
fn a_missing_barrier_is_reported_as_a_hazard() {
    let ctx = context();
    let buffer = |name| {
        Buffer::new(
            &ctx,
            name,
            256,
            vk::BufferUsageFlags::TRANSFER_SRC | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuOnly,
        )
        .unwrap()
    };
    let (a, b) = (buffer("hazard a"), buffer("hazard b"));
    ctx.submit_and_wait(|cmd| {
        // Two copies into `b` with no barrier between them: a GPU may run them at once.
        cmd.copy_buffer(&a, &b, 256);
        cmd.copy_buffer(&a, &b, 256);
        Ok(())
    })
    .unwrap();
    let messages = ctx.validation().messages();
    assert!(
        messages
            .iter()
            .any(|m| m.contains("SYNC-HAZARD-WRITE-AFTER-WRITE")),
        "synchronization validation is not active: {messages:?}"
    );
}

/// A hazard the renderer must never have: a shadow map sampled by a fragment shader, then
/// discarded for the next light pass by a barrier that waited for nothing. Recorded with the
/// renderer's own passes, so this is the check that the validation layer sees such reads at all.
#[test]
fn a_discard_racing_a_sampled_read_is_reported() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 50, 4);
    let mut settings = RenderSettings {
        width: 16,
        height: 16,
        technique: Technique::Brute,
        ..RenderSettings::default()
    };
    settings.shadows = ShadowSettings {
        mode: ShadowMode::Pcf,
        size: 16,
        ..ShadowSettings::default()
    };
    let formats = TargetFormats::new(1);
    let renderer = Renderer::new(&ctx, formats, &scene, None, &settings).unwrap();
    let targets = RenderTargets::new(&ctx, 16, 16, formats).unwrap();
    let state = default_frame_state(&scene, &settings);
    renderer.update(&state).unwrap();
    ctx.submit_and_wait(|cmd| {
        renderer.render_frame(cmd, &targets, &state); // samples the head's shadow map
        cmd.discard(
            renderer.shadow_maps().images()[0],
            ImageUse::Undefined,
            ImageUse::DepthAttachment,
        );
        Ok(())
    })
    .unwrap();
    let messages = ctx.validation().messages();
    assert!(
        messages
            .iter()
            .any(|m| m.contains("SYNC-HAZARD-WRITE-AFTER-READ")),
        "the racing discard went unreported: {messages:?}"
    );
}

#[test]
fn every_technique_and_shadow_mode_is_free_of_hazards_across_frames() {
    let ctx = context();
    let scene = small_scene(HairStyle::Wavy, 150, 8);
    let formats = TargetFormats::new(1);
    // Shaded once per pixel (the fibers, their compute passes and resolve) and per fragment.
    let rates = [ShadingRate::Pixel, ShadingRate::Fragment];
    for (technique, rate) in Technique::ALL
        .into_iter()
        .flat_map(|t| rates.map(|r| (t, r)))
    {
        let guides = technique.uses_guides().then(|| scene.guides(30).unwrap());
        for mode in ShadowMode::ALL {
            let mut settings = RenderSettings {
                width: 48,
                height: 40,
                time: 1.0,
                technique,
                samples: 1,
                shading_rate: rate,
                guides: vkhair::scene::GuideSource::Auto(Some(30)),
                ..RenderSettings::default()
            };
            settings.strands.count = Some(300);
            settings.shadows = ShadowSettings {
                mode,
                size: 64,
                ..ShadowSettings::default()
            };
            let messages =
                two_frames_and_readback(&ctx, &scene, guides.as_ref(), &settings, formats);
            assert!(
                messages.is_empty(),
                "{technique} shaded per {rate} with {mode} shadows: {} message(s):\n{}",
                messages.len(),
                messages.join("\n")
            );
        }
    }
}
