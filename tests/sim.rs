//! Guide simulation: the GPU step against the CPU reference, the rest pose under
//! gravity, a shaking head (inextensible, outside the head, finite), follow strands clear of
//! the scalp, determinism and a golden frame of `--motion nod`. Small grooms: the default
//! head with a generated groom and 400-odd guides.

mod common;

use common::*;
use glam::{Vec3, Vec4};
use vkhair::hair::follow::GuideSet;
use vkhair::hair::generate::HairStyle;
use vkhair::hair::sim::{Motion, SimSettings, SimState, STEP_HZ};
use vkhair::render::simulation::pass::{SimPass, SimPassOptions, StepPush};
use vkhair::render::simulation::SimSetup;
use vkhair::render::{render_offscreen, RenderSettings, ShadowMode, ShadowSettings, Technique};
use vkhair::scene::{GuideSource, Scene};

fn scene_and_guides() -> (Scene, GuideSet) {
    let scene = small_scene(HairStyle::Wavy, 2000, 16);
    let guides = scene.guides_from(&GuideSource::Auto(Some(418))).unwrap();
    (scene, guides)
}

/// The steps `first..first + count` of `motion` with `wind`, as the renderer pushes them.
fn steps(setup: &SimSetup, motion: Motion, wind: Vec3, count: u64) -> Vec<StepPush> {
    let pose = |k: u64| motion.pose(k as f32 / STEP_HZ, setup.pivot, setup.up);
    (0..count)
        .map(|k| StepPush::new(k, &pose(k), &pose(k + 1), wind))
        .collect()
}

/// Runs `count` steps on the GPU and returns the positions (and the pass, for more reads).
fn run_gpu(
    ctx: &vkhair::gpu::Context,
    guides: &GuideSet,
    setup: &SimSetup,
    pushes: &[StepPush],
) -> (SimPass, Vec<Vec4>) {
    run_gpu_with(ctx, guides, setup, pushes, false)
}

/// [`run_gpu`]; `storage_loads`: the step reads its state through storage buffers (the path
/// of a device whose texel views are too small) instead of texel views.
fn run_gpu_with(
    ctx: &vkhair::gpu::Context,
    guides: &GuideSet,
    setup: &SimSetup,
    pushes: &[StepPush],
    storage_loads: bool,
) -> (SimPass, Vec<Vec4>) {
    let options = SimPassOptions {
        readable: true,
        storage_loads,
    };
    let pass = SimPass::new(ctx, guides, &setup.params, &setup.shape, options).unwrap();
    // lavapipe's texel views cover far more than these 418 x 16 vertices.
    assert_eq!(pass.texel_loads(), !storage_loads);
    ctx.submit_and_wait(|cmd| {
        pass.record(cmd, pushes);
        cmd.host_read_barrier();
        Ok(())
    })
    .unwrap();
    let positions = pass.read_positions().unwrap();
    (pass, positions)
}

fn groom_size(scene: &Scene) -> f32 {
    let (lo, hi) = scene.groom.bounds().unwrap();
    lo.distance(hi)
}

#[test]
fn gpu_steps_match_the_cpu_reference_over_100_steps() {
    gpu_matches_the_cpu_reference(false);
}

#[test]
fn gpu_steps_read_through_storage_buffers_match_the_cpu_reference_too() {
    gpu_matches_the_cpu_reference(true);
}

fn gpu_matches_the_cpu_reference(storage_loads: bool) {
    let ctx = context();
    let (scene, guides) = scene_and_guides();
    let settings = SimSettings {
        motion: Motion::Shake,
        wind: 1.0,
        ..SimSettings::default()
    };
    let setup = SimSetup::new(&scene, &guides, &settings);
    let wind = setup.breeze;
    let pushes = steps(&setup, Motion::Shake, wind, 100);
    let (pass, gpu) = run_gpu_with(&ctx, &guides, &setup, &pushes, storage_loads);
    let mut params = setup.params;
    params.wind = wind;
    let mut cpu = SimState::new(&guides);
    let pose = |k: u64| Motion::Shake.pose(k as f32 / STEP_HZ, setup.pivot, setup.up);
    for k in 0..100 {
        cpu.step(&params, &setup.shape, &pose(k), &pose(k + 1));
    }
    let worst = gpu
        .iter()
        .zip(&cpu.positions)
        .map(|(g, c)| g.truncate().distance(c.truncate()))
        .fold(0.0, f32::max);
    let moved = cpu
        .positions
        .iter()
        .zip(&cpu.rest)
        .map(|(p, r)| p.truncate().distance(r.truncate()))
        .fold(0.0, f32::max);
    eprintln!(
        "GPU vs CPU after 100 steps: {worst:.3e} of scene size {:.3} ({:.2e}); the hair moved up to {moved:.3}",
        setup.scene_size,
        worst / setup.scene_size
    );
    assert!(worst <= 1e-4 * setup.scene_size, "{worst}");
    assert!(
        moved > 0.02 * setup.scene_size,
        "the shake barely moved the hair: {moved}"
    );
    // The control points and frames the hair passes read, too.
    let (points, frames) = pass.read_points().unwrap();
    let (cpu_points, cpu_frames) = cpu.control_points(&pose(100));
    let worst_point = points
        .iter()
        .zip(&cpu_points)
        .map(|(a, b)| Vec4::from(*a).distance(Vec4::from(*b)))
        .fold(0.0, f32::max);
    let worst_frame = frames
        .iter()
        .zip(&cpu_frames)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f32::max);
    assert!(worst_point <= 1e-4 * setup.scene_size, "{worst_point}");
    assert!(worst_frame <= 1e-3, "{worst_frame}");
    assert_validation_clean(&ctx);
}

#[test]
fn at_rest_under_gravity_guides_hold_their_shape_for_1000_steps() {
    let ctx = context();
    let (scene, guides) = scene_and_guides();
    let setup = SimSetup::new(&scene, &guides, &SimSettings::default());
    let pushes = steps(&setup, Motion::None, Vec3::ZERO, 1000);
    let (_, gpu) = run_gpu(&ctx, &guides, &setup, &pushes);
    let rest = SimState::new(&guides).rest;
    let worst = gpu
        .iter()
        .zip(&rest)
        .map(|(p, r)| p.truncate().distance(r.truncate()))
        .fold(0.0, f32::max);
    let size = groom_size(&scene);
    eprintln!(
        "at rest after 1000 steps: worst {worst:.4} = {:.3} % of the groom's {size:.3}",
        100.0 * worst / size
    );
    assert!(worst <= 0.01 * size, "{worst} of {size}");
    assert_validation_clean(&ctx);
}

#[test]
fn shaking_keeps_edge_lengths_stays_outside_the_head_and_is_finite() {
    let ctx = context();
    let (scene, guides) = scene_and_guides();
    let setup = SimSetup::new(&scene, &guides, &SimSettings::default());
    let count = 300;
    let pushes = steps(&setup, Motion::Shake, Vec3::ZERO, count);
    let (_, gpu) = run_gpu(&ctx, &guides, &setup, &pushes);
    let state = SimState::new(&guides);
    let n = state.points_per_guide;
    let head = Motion::Shake.pose(count as f32 / STEP_HZ, setup.pivot, setup.up);
    let (mut worst_len, mut deepest) = (0.0f32, f32::NEG_INFINITY);
    for (i, p) in gpu.iter().enumerate() {
        assert!(p.is_finite(), "vertex {i} is {p}");
        if i % n + 1 < n {
            let rest = state.rest[i].w;
            let len = p.truncate().distance(gpu[i + 1].truncate());
            worst_len = worst_len.max((len - rest).abs() / rest);
        }
        let local = head.rotation.inverse() * (p.truncate() - head.translation);
        deepest = deepest.max(setup.shape.depth(local));
    }
    eprintln!(
        "shake, {count} steps: worst edge length error {:.3} %, deepest vertex {deepest:.2e} ({} spheres)",
        100.0 * worst_len,
        setup.shape.spheres.len()
    );
    assert!(worst_len <= 0.01, "{worst_len}");
    assert!(
        deepest <= 0.0,
        "a guide vertex is {deepest} inside the collision shape"
    );
    assert_validation_clean(&ctx);
}

fn nod_settings(time: f32) -> RenderSettings {
    RenderSettings {
        width: 256,
        height: 256,
        time,
        technique: Technique::Tess,
        samples: 4,
        sim: Some(SimSettings {
            motion: Motion::Nod,
            ..SimSettings::default()
        }),
        shadows: ShadowSettings {
            mode: ShadowMode::None,
            ..ShadowSettings::default()
        },
        ..RenderSettings::default()
    }
}

#[test]
fn a_nodding_frame_is_deterministic_and_matches_its_golden() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 2000, 16);
    let s = nod_settings(0.75);
    let a = render_offscreen(&ctx, &scene, &s).unwrap();
    let b = render_offscreen(&ctx, &scene, &s).unwrap();
    assert_eq!(
        diff_images(&a.image, &b.image).0.max,
        0,
        "the same frame twice differs"
    );
    check_golden("sim_nod_t0.75", &a.image, &GOLDEN_TOLERANCE);
    // The head and hair moved: the frame differs from the rest pose at the same time.
    let rest = RenderSettings {
        sim: None,
        ..s.clone()
    };
    let still = render_offscreen(&ctx, &scene, &rest).unwrap();
    let moved = diff_images(&a.image, &still.image).0.mean;
    assert!(
        moved > 2.0,
        "nodding barely changed the frame: mean difference {moved}"
    );
    assert_validation_clean(&ctx);
}

#[test]
fn simulated_frames_are_clean_under_synchronization_validation() {
    // Two frames in one command buffer, each with its own steps: frame 2's simulation writes
    // the control points frame 1's hair passes read, so only barriers order them.
    use vkhair::render::{default_frame_state, RenderTargets, Renderer, TargetFormats};
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 600, 8);
    let guides = scene.guides_from(&GuideSource::Auto(Some(60))).unwrap();
    for technique in [Technique::Tess, Technique::Ribbons] {
        let settings = RenderSettings {
            width: 64,
            height: 64,
            technique,
            samples: 1,
            ..nod_settings(0.5)
        };
        let formats = TargetFormats::new(1);
        let renderer = Renderer::new(&ctx, formats, &scene, Some(&guides), &settings).unwrap();
        let targets = RenderTargets::new(&ctx, 64, 64, formats).unwrap();
        let state = default_frame_state(&scene, &settings);
        let sim = renderer.simulation().expect("a simulation");
        renderer.update(&state).unwrap();
        ctx.submit_and_wait(|cmd| {
            sim.advance_to(0.25, None);
            renderer.render_frame(cmd, &targets, &state);
            sim.advance_to(0.5, None);
            renderer.render_frame(cmd, &targets, &state);
            Ok(())
        })
        .unwrap();
        assert_eq!(sim.steps(), 30);
        ctx.read_rgba8(targets.output(), vkhair::gpu::ImageUse::ColorAttachment)
            .unwrap();
        let messages = ctx.validation().messages();
        assert!(messages.is_empty(), "{technique}: {messages:#?}");
    }
}

/// The simulation on the Vulkan 1.1 path (`vkCmdPipelineBarrier`, render passes) gives the
/// default path's frame, validation clean.
#[test]
fn a_nodding_frame_on_vulkan_1_1_matches_the_default_path() {
    use vkhair::gpu::{Context, ContextOptions, DeviceSelector, Validation, VulkanCap};
    let capped = Context::new(&ContextOptions {
        validation: Validation::Required,
        device: DeviceSelector::from_arg_or_env(None),
        vulkan: Some(VulkanCap::parse("1.1").unwrap()),
        ..ContextOptions::default()
    })
    .unwrap();
    let scene = small_scene(HairStyle::Straight, 600, 8);
    let s = RenderSettings {
        width: 96,
        height: 96,
        technique: Technique::Lines,
        ..nod_settings(0.5)
    };
    let old = render_offscreen(&capped, &scene, &s).unwrap();
    assert_validation_clean(&capped);
    let ctx = context();
    let new = render_offscreen(&ctx, &scene, &s).unwrap();
    let (d, _) = diff_images(&old.image, &new.image);
    assert!(
        d.mean <= GOLDEN_TOLERANCE.mean && d.p99 <= GOLDEN_TOLERANCE.p99,
        "{d:?}"
    );
}

/// Follow strands between the simulated guides stay out of the scalp: the compute-generated
/// strand vertices after a shake, taken into the head's rest frame, lie inside the procedural
/// head (its signed distance) no more often than at rest, where the groom itself decides.
#[test]
fn follow_strands_do_not_sink_into_the_scalp_under_motion() {
    use vkhair::render::compute_strands::strands::GeneratedStrands;
    use vkhair::render::StrandSettings;
    let ctx = context();
    let (scene, guides) = scene_and_guides();
    let head = vkhair::geometry::head::HeadShape::default();
    let setup = SimSetup::new(&scene, &guides, &SimSettings::default());
    let params = StrandSettings {
        segments: 15,
        ..StrandSettings::default()
    };
    // Vertices deeper inside than 0.2 % of the groom's size (the fibers' own scale), roots
    // excluded (they sit on the scalp).
    let deep = 0.002 * groom_size(&scene);
    let inside_fraction = |count: u64| {
        let pass = SimPass::new(
            &ctx,
            &guides,
            &setup.params,
            &setup.shape,
            SimPassOptions::default(),
        )
        .unwrap();
        let points = pass.points().clone();
        let strands =
            GeneratedStrands::with_points(&ctx, &guides, &params, true, None, Some(&points))
                .unwrap();
        let pushes = steps(&setup, Motion::Shake, Vec3::ZERO, count);
        ctx.submit_and_wait(|cmd| {
            pass.record(cmd, &pushes);
            strands.record(cmd);
            cmd.host_read_barrier();
            Ok(())
        })
        .unwrap();
        let pose = Motion::Shake.pose(count as f32 / STEP_HZ, setup.pivot, setup.up);
        let per_strand = strands.vertices_per_strand as usize;
        let vertices = strands.read_vertices().unwrap();
        let (mut inside, mut near, mut total) = (0usize, 0usize, 0usize);
        for (i, v) in vertices.iter().enumerate() {
            if i % per_strand == 0 {
                continue;
            }
            let local = pose.rotation.inverse() * (v.truncate() - pose.translation);
            total += 1;
            let d = head.sdf(local);
            inside += (d < -deep) as usize;
            near += (d < 15.0 * deep) as usize;
        }
        (inside as f64 / total as f64, near as f64 / total as f64)
    };
    let (at_rest, near_rest) = inside_fraction(0);
    let (shaken, near) = inside_fraction(150);
    eprintln!(
        "follow-strand vertices inside the head: {:.3} % at rest, {:.3} % after 150 steps of \
         shake; within 3 % of the groom's size of the scalp: {:.1} %, {:.1} %",
        100.0 * at_rest,
        100.0 * shaken,
        100.0 * near_rest,
        100.0 * near
    );
    // Not vacuous: a good part of the hair lies on the scalp, where sinking would show.
    assert!(near > 0.05, "{near}");
    assert!(shaken <= at_rest + 0.005, "{shaken} vs {at_rest} at rest");
    assert_validation_clean(&ctx);
}
