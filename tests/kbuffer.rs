//! The k-buffer transparency mode: its blending order checked exactly against a CPU
//! front-to-back blend on a hand-made groom of straight strands at known depths and opacities
//! (more than K of them over some pixels, so the approximate tail is checked too), and a pool
//! far too small for the frame: fragments dropped and counted, the frame a blend of the
//! groom's colors all the same, the lists emptied every frame.

mod common;

use common::*;
use glam::Vec3;
use vkhair::gpu::{Context, ImageUse};
use vkhair::hair::generate::HairStyle;
use vkhair::hair::Groom;
use vkhair::render::transparency::kbuffer::{KBufferStats, KBUFFER_K};
use vkhair::render::{
    FrameState, RenderSettings, RenderTargets, Renderer, ShadingModel, ShadowMode, Technique,
    Transparency, BACKGROUND,
};
use vkhair::scene::camera::Camera;
use vkhair::scene::light::OrbitLight;
use vkhair::scene::Scene;

/// Odd height: the row through the image center has its pixel centers on the camera's axis
/// plane y = 0, where the strands lie.
const W: u32 = 64;
const H: u32 = 63;
/// Strands over the center row: more than K, so the nearest K of the pixels covered by all of
/// them are blended exactly and the rest approximately.
const STRANDS: usize = KBUFFER_K + 4;
const EYE_Z: f32 = 4.0;

fn settings(width: u32, height: u32, nodes: u32) -> RenderSettings {
    let mut s = RenderSettings {
        width,
        height,
        technique: Technique::Brute,
        samples: 1,
        transparency: Transparency::KBuffer,
        kbuffer_nodes: nodes,
        shading: ShadingModel::Flat,
        ..RenderSettings::default()
    };
    s.shadows.mode = ShadowMode::None;
    s
}

/// Strand `i` of the hand-made groom: a straight two-point line along x at y = 0 and depth
/// `z`, from `x0` to 1.2 (so the strands overlap more toward +x), with its color and opacity.
struct Strand {
    z: f32,
    x0: f32,
    color: Vec3,
    opacity: f32,
}

/// The strands in draw (groom) order, which is not their depth order.
fn strands() -> Vec<Strand> {
    (0..STRANDS)
        .map(|i| {
            // A permutation of the depth slots (5 is coprime with 12).
            let slot = (i * 5 + 3) % STRANDS;
            let f = i as f32 / (STRANDS - 1) as f32;
            Strand {
                z: -1.0 + 2.0 * slot as f32 / (STRANDS - 1) as f32,
                x0: -1.2 + 1.6 * f,
                color: Vec3::new(
                    (0.15 + 0.7 * f).fract(),
                    (0.9 - 0.6 * f).abs(),
                    (0.3 + 0.37 * i as f32).fract(),
                ),
                opacity: 0.25 + 0.5 * ((i * 7) % STRANDS) as f32 / STRANDS as f32,
            }
        })
        .collect()
}

fn groom(strands: &[Strand]) -> Groom {
    let mut g = Groom::new();
    for s in strands {
        for x in [s.x0, 1.2] {
            g.points.push(Vec3::new(x, 0.0, s.z));
            // Thick fibers: brute lines draw one pixel with the opacity as alpha.
            g.thickness.push(0.05);
            g.transparency.push(1.0 - s.opacity);
            g.colors.push(s.color);
        }
        g.strand_offsets.push(g.points.len() as u32);
    }
    g
}

fn state(width: u32, height: u32) -> FrameState {
    FrameState {
        camera: Camera {
            eye: Vec3::new(0.0, 0.0, EYE_Z),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: 45f32.to_radians(),
            near: 0.5,
            far: 20.0,
        },
        light: OrbitLight::around(Vec3::ZERO, 2.0),
        time: 0.0,
        width,
        height,
        matrices: None,
    }
}

/// Renders `scene` with the k-buffer `frames` times in one submission, returning the image
/// and the pool's use.
fn render(
    ctx: &Context,
    scene: &Scene,
    s: &RenderSettings,
    state: &FrameState,
    frames: usize,
) -> (image::RgbaImage, KBufferStats) {
    let formats = s.target_formats(ctx.info());
    let renderer = Renderer::new(ctx, formats, scene, None, s).unwrap();
    draw(ctx, &renderer, state, frames)
}

/// `frames` frames of `renderer` in one submission into new targets of the state's size.
fn draw(
    ctx: &Context,
    renderer: &Renderer,
    state: &FrameState,
    frames: usize,
) -> (image::RgbaImage, KBufferStats) {
    let formats = *renderer.formats();
    let targets = RenderTargets::new(ctx, state.width, state.height, formats).unwrap();
    renderer.update(state).unwrap();
    ctx.submit_and_wait(|cmd| {
        for _ in 0..frames {
            renderer.render_frame(cmd, &targets, state);
        }
        Ok(())
    })
    .unwrap();
    let image = ctx
        .read_rgba8(targets.output(), ImageUse::ColorAttachment)
        .unwrap();
    (
        image,
        renderer.kbuffer_stats().unwrap().expect("k-buffer stats"),
    )
}

fn unorm8(x: f32) -> f64 {
    (x.clamp(0.0, 1.0) * 255.0).round() as f64 / 255.0
}

fn to_srgb8(linear: f64) -> f64 {
    let c = linear.clamp(0.0, 1.0);
    let s = if c <= 0.0031308 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    s * 255.0
}

/// The CPU reference of one pixel: the strands over it (color, opacity, view depth), the K
/// nearest blended front to back, the rest as one layer under them (opacity 1 - product of
/// 1 - alpha, the alpha-weighted mean color), all over the background. Linear RGB.
fn reference(mut layers: Vec<([f64; 3], f64, f64)>) -> [f64; 3] {
    layers.sort_by(|a, b| a.2.total_cmp(&b.2));
    let (mut color, mut light) = ([0.0f64; 3], 1.0f64);
    let split = layers.len().min(KBUFFER_K);
    for (c, a, _) in &layers[..split] {
        for k in 0..3 {
            color[k] += light * a * c[k];
        }
        light *= 1.0 - a;
    }
    let tail = &layers[split..];
    if !tail.is_empty() {
        let sum_a: f64 = tail.iter().map(|l| l.1).sum();
        let tail_light: f64 = tail.iter().map(|l| 1.0 - l.1).product();
        for (k, c) in color.iter_mut().enumerate() {
            let mean = tail.iter().map(|l| l.0[k] * l.1).sum::<f64>() / sum_a;
            *c += light * (1.0 - tail_light) * mean;
        }
        light *= tail_light;
    }
    std::array::from_fn(|k| color[k] + light * BACKGROUND[k] as f64)
}

#[test]
fn blending_order_matches_a_cpu_front_to_back_blend() {
    let ctx = context();
    let all = strands();
    let s = settings(W, H, 8);
    let st = state(W, H);
    let frame = |strands: &[Strand]| {
        let scene = Scene::new(None, groom(strands));
        render(&ctx, &scene, &s, &st, 1).0
    };
    // Which pixels each strand covers, from the strand drawn alone (its own rasterization,
    // nothing assumed about line rules or perspective); no strand reaches the corner.
    let solo: Vec<image::RgbaImage> = all.iter().map(|x| frame(std::slice::from_ref(x))).collect();
    let image = frame(&all);
    let bg = *image.get_pixel(0, 0);
    for k in 0..3 {
        assert!((bg[k] as f64 - to_srgb8(BACKGROUND[k] as f64)).abs() <= 0.6);
    }
    let (mut checked, mut deepest, mut worst) = (0, 0, 0.0f64);
    let mut counts = [0usize; STRANDS + 1];
    for (x, y, px) in image.enumerate_pixels() {
        let layers: Vec<_> = all
            .iter()
            .zip(&solo)
            .filter(|(_, img)| *img.get_pixel(x, y) != bg)
            .map(|(strand, _)| {
                let c = strand.color;
                (
                    [unorm8(c.x), unorm8(c.y), unorm8(c.z)],
                    unorm8(strand.opacity),
                    (EYE_Z - strand.z) as f64,
                )
            })
            .collect();
        counts[layers.len()] += 1;
        if layers.is_empty() {
            assert_eq!(
                *px, bg,
                "({x}, {y}) has no strand but is not the background"
            );
            continue;
        }
        deepest = deepest.max(layers.len());
        let want = reference(layers.clone());
        for k in 0..3 {
            let err = (px[k] as f64 - to_srgb8(want[k])).abs();
            worst = worst.max(err);
            assert!(
                err <= 1.5,
                "({x}, {y}) channel {k}: {} against the CPU's {:.2} ({} layers)",
                px[k],
                to_srgb8(want[k]),
                layers.len()
            );
        }
        checked += 1;
    }
    eprintln!(
        "{checked} hair pixels checked, up to {deepest} layers, worst error {worst:.2} / 255; \
         pixels by layer count: {counts:?}"
    );
    let sorted: usize = counts[3..=KBUFFER_K].iter().sum();
    let tail: usize = counts[KBUFFER_K + 1..].iter().sum();
    assert!(
        sorted >= 10 && tail >= 3,
        "the scene must put 3..=K and more than K layers over pixels: {counts:?}"
    );
    assert_validation_clean(&ctx);
}

/// One node per pixel for a groom that needs many: fragments are dropped and counted, what
/// is drawn stays a blend of the groom's colors and the background, and the next frame starts
/// from empty lists (the same count, not twice it).
#[test]
fn an_exhausted_pool_drops_and_counts_fragments() {
    let ctx = context();
    let scene = Scene {
        head: None,
        ..small_scene(HairStyle::Straight, 800, 8)
    };
    let s = settings(32, 32, 1);
    let st = vkhair::render::default_frame_state(&scene, &s);
    let (image, once) = render(&ctx, &scene, &s, &st, 1);
    let (_, twice) = render(&ctx, &scene, &s, &st, 2);
    eprintln!(
        "{} nodes asked for, {} in the pool, {} dropped",
        once.asked,
        once.capacity,
        once.dropped()
    );
    assert_eq!(once.capacity, 32 * 32);
    assert!(once.dropped() > 0, "{once:?}");
    assert_eq!(once.asked, twice.asked, "the counter restarts every frame");
    assert_eq!(once.bytes, 32 * 32 * (4 + 16) + 4);
    // Flat shading: every pixel is a convex blend of the groom's colors and the background.
    let (mut lo, mut hi) = ([1.0f32; 3], [0.0f32; 3]);
    for c in scene.groom.colors.iter().map(|c| c.to_array()).chain([[
        BACKGROUND[0],
        BACKGROUND[1],
        BACKGROUND[2],
    ]]) {
        for k in 0..3 {
            lo[k] = lo[k].min(c[k]);
            hi[k] = hi[k].max(c[k]);
        }
    }
    let mut hair = 0;
    for px in image.pixels() {
        hair += (px.0[..3] != image.get_pixel(0, 0).0[..3]) as usize;
        for k in 0..3 {
            let v = px[k] as f64;
            assert!(
                v >= to_srgb8(lo[k] as f64) - 1.5 && v <= to_srgb8(hi[k] as f64) + 1.5,
                "channel {k} = {v} outside the groom's colors"
            );
        }
    }
    assert!(hair > 50, "{hair} hair pixels");
    assert_validation_clean(&ctx);
}

/// A renderer made for a smaller frame grows its lists to the targets it is given (the
/// viewer's resize): the frame is then the one a renderer made at that size draws, and the
/// pool is sized from the new frame.
#[test]
fn lists_grow_to_a_larger_frame() {
    let ctx = context();
    let scene = Scene::new(None, groom(&strands()));
    let st = state(W, H);
    let (want, stats) = render(&ctx, &scene, &settings(W, H, 2), &st, 1);
    let small = settings(16, 16, 2);
    let formats = small.target_formats(ctx.info());
    let mut renderer = Renderer::new(&ctx, formats, &scene, None, &small).unwrap();
    renderer.fit(&ctx, W, H).unwrap();
    let (image, grown) = draw(&ctx, &renderer, &st, 1);
    assert_eq!(grown, stats);
    assert_eq!(grown.capacity, (W * H * 2) as u64);
    assert!(image == want, "the grown renderer draws another frame");
    assert_validation_clean(&ctx);
}
