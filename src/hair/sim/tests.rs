//! CPU checks of the simulation on a synthetic scalp (the GPU comparison is tests/sim.rs).

use super::*;
use crate::hair::follow::GuideSet;
use glam::{Quat, Vec3, Vec4};

/// 80 guides of 12 points on a 0.1-unit sphere: each leaves the scalp along its normal and
/// bends down as it goes, its distance from the centre growing (never inside the head).
fn scalp() -> (GuideSet, CollisionShape) {
    let mut guides = Vec::new();
    for k in 0..80 {
        let phi = k as f32 * 2.399_963; // golden angle
        let y = 1.0 - (k as f32 + 0.5) / 80.0;
        let r = (1.0 - y * y).sqrt();
        let n = Vec3::new(r * phi.cos(), y, r * phi.sin());
        let pts: Vec<Vec3> = (0..12)
            .map(|i| {
                let s = i as f32 / 11.0;
                let dir = (n - Vec3::Y * (0.8 * s)).normalize_or(n);
                dir * (0.1 + 0.25 * s)
            })
            .collect();
        guides.push((pts, vec![1e-4; 12], Vec3::ONE, n));
    }
    let set = GuideSet::from_polylines(&guides, vec![], 12);
    let shape = CollisionShape {
        spheres: vec![Vec4::new(0.0, 0.0, 0.0, 0.098)],
        margin: 0.001,
    };
    (set, shape)
}

fn size(set: &GuideSet) -> f32 {
    let (lo, hi) = set
        .points
        .iter()
        .fold((Vec3::MAX, Vec3::MIN), |(a, b), p| (a.min(*p), b.max(*p)));
    lo.distance(hi)
}

#[test]
fn at_rest_under_gravity_the_shape_holds() {
    let (set, shape) = scalp();
    let params = SimParams::for_groom(size(&set), Vec3::Y);
    let mut state = SimState::new(&set);
    for _ in 0..1000 {
        state.step(&params, &shape, &HeadPose::IDENTITY, &HeadPose::IDENTITY);
    }
    let worst = state
        .positions
        .iter()
        .zip(&state.rest)
        .map(|(p, r)| p.truncate().distance(r.truncate()))
        .fold(0.0, f32::max);
    assert!(worst < 0.01 * size(&set), "{worst} of {}", size(&set));
    // Gravity does act: the tips sag a little below rest.
    let tip = state.positions[11].y - state.rest[11].y;
    assert!(tip < 0.0, "tip moved {tip}");
}

#[test]
fn shaking_keeps_lengths_and_stays_out_of_the_head() {
    let (set, shape) = scalp();
    let params = SimParams::for_groom(size(&set), Vec3::Y);
    let mut state = SimState::new(&set);
    let pose = |k: u64| Motion::Shake.pose(k as f32 / STEP_HZ, Vec3::ZERO, Vec3::Y);
    for k in 0..240 {
        state.step(&params, &shape, &pose(k), &pose(k + 1));
    }
    let head = pose(240);
    let n = state.points_per_guide;
    for (i, (p, r)) in state.positions.iter().zip(&state.rest).enumerate() {
        assert!(p.is_finite());
        if i % n + 1 < n {
            let len = p.truncate().distance(state.positions[i + 1].truncate());
            assert!(
                (len - r.w).abs() <= 0.01 * r.w,
                "edge {i}: {len} vs {}",
                r.w
            );
        }
        // In the head's frame, outside the sphere.
        let local = head.rotation.inverse() * (p.truncate() - head.translation);
        assert!(
            shape.depth(local) <= 1e-5,
            "vertex {i} inside by {}: {p} rest {r} local {local} head {head:?}",
            shape.depth(local)
        );
    }
    // And the hair moved: the head turned, so did the strands.
    let moved = state.positions[n - 1]
        .truncate()
        .distance(state.rest[n - 1].truncate());
    assert!(moved > 1e-3);
}

#[test]
fn frames_turn_with_the_head() {
    let (set, _) = scalp();
    let state = SimState::new(&set);
    let q = Quat::from_rotation_y(0.5);
    let pose = HeadPose::about(Vec3::ZERO, q, Vec3::ZERO);
    let mut turned = state.clone();
    turned.reset(&pose);
    let (_, frames) = turned.control_points(&pose);
    for f in frames {
        assert!(Quat::from_vec4(f).angle_between(q) < 1e-3);
    }
    let (points, rest_frames) = state.control_points(&HeadPose::IDENTITY);
    assert_eq!(points, set.control_points());
    assert!(rest_frames.iter().all(|f| f.distance(Vec4::W) < 1e-6));
}
