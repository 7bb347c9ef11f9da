//! Live mode switching: each key edits `RenderSettings`, and the viewer rebuilds the renderer.
//!
//! Cycling goes through each mode's `ALL` list, so new techniques, shading models or shadow
//! modes appear without changes here.

use super::keys::Action;
use crate::render::{
    Interpolation, RenderSettings, ShadingModel, ShadowMode, Technique, Transparency,
};

/// What a mode key did.
#[derive(Debug, Clone, PartialEq)]
pub enum Change {
    /// The settings changed (the renderer must be rebuilt); a message for the overlay.
    Applied(String),
    /// Nothing to change; the message says why.
    Unavailable(String),
}

/// The element after (`step` > 0) or before `current` in `all`, wrapping around. A value not
/// in the list goes to the first element.
pub fn cycle<T: Copy + PartialEq>(all: &[T], current: T, step: isize) -> T {
    let n = all.len() as isize;
    match all.iter().position(|&x| x == current) {
        Some(i) => all[(i as isize + step).rem_euclid(n) as usize],
        None => all[0],
    }
}

/// Follow-strand count limits (as `vkhair render --strands` accepts) and the factor per key.
const STRANDS: (u32, u32) = (1, 64 * 1024 * 1024);
const SEGMENTS: (u32, u32) = (1, 4096);
const STEP: f64 = 1.25;

/// `value` scaled by `STEP` up or down, moving by at least 1, within `limits`.
fn scale(value: u32, up: bool, limits: (u32, u32)) -> u32 {
    let v = value as f64;
    let next = if up {
        (v * STEP).round().max(v + 1.0)
    } else {
        (v / STEP).round().min(v - 1.0)
    };
    (next.max(limits.0 as f64).min(limits.1 as f64)) as u32
}

/// Applies a mode key to `s`. `reverse` (Shift) cycles backwards. Non-mode actions do nothing.
pub fn apply(action: Action, s: &mut RenderSettings, reverse: bool) -> Change {
    let step = if reverse { -1 } else { 1 };
    let uses_tess = |s: &RenderSettings| {
        if s.technique.draws_follow_strands() {
            ""
        } else {
            " (used by tess, tess-lines, lines, ribbons and raster)"
        }
    };
    match action {
        Action::Technique => {
            s.technique = cycle(&Technique::ALL, s.technique, step);
            Change::Applied(format!("technique: {}", s.technique))
        }
        Action::Interpolation => {
            s.strands.interpolation = cycle(&Interpolation::ALL, s.strands.interpolation, step);
            Change::Applied(format!(
                "interpolation: {}{}",
                s.strands.interpolation,
                uses_tess(s)
            ))
        }
        Action::MoreStrands | Action::FewerStrands => {
            // The session resolves "as many as the groom" to a number before the first key.
            let current = s.strands.count.unwrap_or(STRANDS.0.max(1));
            let next = scale(current, action == Action::MoreStrands, STRANDS);
            if next == current {
                return Change::Unavailable(format!("strands: already {next}"));
            }
            s.strands.count = Some(next);
            Change::Applied(format!("strands: {next}{}", uses_tess(s)))
        }
        Action::MoreSegments | Action::FewerSegments => {
            let next = scale(s.strands.segments, action == Action::MoreSegments, SEGMENTS);
            if next == s.strands.segments {
                return Change::Unavailable(format!("segments: already {next}"));
            }
            s.strands.segments = next;
            Change::Applied(format!("segments: {next}{}", uses_tess(s)))
        }
        Action::Shading => {
            s.shading = cycle(&ShadingModel::ALL, s.shading, step);
            s.hair_light_gain = s.shading.default_light_gain();
            Change::Applied(format!("shading: {}", s.shading))
        }
        Action::Transparency => {
            s.transparency = cycle(&Transparency::ALL, s.transparency, step);
            Change::Applied(format!("transparency: {}", s.transparency))
        }
        Action::Shadows => {
            s.shadows.mode = cycle(&ShadowMode::ALL, s.shadows.mode, step);
            Change::Applied(format!("shadows: {}", s.shadows.mode))
        }
        Action::Lod => {
            s.strands.lod.enabled = !s.strands.lod.enabled;
            let on = if s.strands.lod.enabled { "on" } else { "off" };
            Change::Applied(format!("distance LOD: {on}{}", uses_tess(s)))
        }
        Action::Wireframe => {
            s.wireframe = !s.wireframe;
            Change::Applied(format!(
                "wireframe: {}",
                if s.wireframe { "on" } else { "off" }
            ))
        }
        _ => Change::Unavailable(String::new()),
    }
}

/// One-line summary of the modes, for the overlay.
pub fn describe(s: &RenderSettings) -> String {
    let mut line = if s.transparency.coverage() {
        // Coverage replaces MSAA (one sample whatever `samples` says).
        format!(
            "{}  {}  shadows {}  {} (1x)",
            s.technique, s.shading, s.shadows.mode, s.transparency
        )
    } else {
        format!(
            "{}  {}  shadows {}  {}x MSAA",
            s.technique, s.shading, s.shadows.mode, s.samples
        )
    };
    if s.wireframe {
        line += "  wireframe";
    }
    if s.smooth_lines_apply() {
        line += "  smooth lines";
    }
    if s.technique.uses_guides() {
        line += &format!("  {}", s.guides);
    }
    if s.technique.draws_follow_strands() {
        line += &format!(
            "  {} strands x {} seg  {}",
            s.strands
                .count
                .map_or("groom's".to_string(), |n| n.to_string()),
            s.strands.segments,
            s.strands.interpolation
        );
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cycling_wraps_both_ways_through_every_technique() {
        let mut t = Technique::ALL[0];
        let mut seen = vec![t];
        for _ in 1..Technique::ALL.len() {
            t = cycle(&Technique::ALL, t, 1);
            seen.push(t);
        }
        assert_eq!(seen, Technique::ALL.to_vec());
        assert_eq!(cycle(&Technique::ALL, t, 1), Technique::ALL[0]);
        assert_eq!(cycle(&Technique::ALL, Technique::ALL[0], -1), t);
        assert_eq!(cycle(&[1, 2, 3], 7, 1), 1);
    }

    #[test]
    fn keys_edit_the_settings() {
        let mut s = RenderSettings::default();
        let before = s.clone();
        assert!(matches!(
            apply(Action::Technique, &mut s, false),
            Change::Applied(_)
        ));
        assert_eq!(s.technique, cycle(&Technique::ALL, before.technique, 1));
        assert!(matches!(
            apply(Action::Technique, &mut s, true),
            Change::Applied(_)
        ));
        assert_eq!(s, before);
        apply(Action::MoreStrands, &mut s, false);
        assert!(s.strands.count > before.strands.count);
        apply(Action::FewerSegments, &mut s, false);
        assert!(s.strands.segments < before.strands.segments);
        apply(Action::Interpolation, &mut s, false);
        assert_ne!(s.strands.interpolation, before.strands.interpolation);
    }

    #[test]
    fn shading_shadows_and_wireframe_cycle_through_every_mode() {
        let mut s = RenderSettings::default();
        let mut seen = vec![s.shading];
        for _ in 1..ShadingModel::ALL.len() {
            assert!(matches!(
                apply(Action::Shading, &mut s, false),
                Change::Applied(_)
            ));
            seen.push(s.shading);
        }
        assert!(ShadingModel::ALL.iter().all(|m| seen.contains(m)));
        let mut modes = vec![s.shadows.mode];
        for _ in 1..ShadowMode::ALL.len() {
            apply(Action::Shadows, &mut s, false);
            modes.push(s.shadows.mode);
        }
        assert!(ShadowMode::ALL.iter().all(|m| modes.contains(m)));
        let mut kinds = vec![s.transparency];
        for _ in 1..Transparency::ALL.len() {
            apply(Action::Transparency, &mut s, false);
            kinds.push(s.transparency);
        }
        assert!(Transparency::ALL.iter().all(|t| kinds.contains(t)));
        apply(Action::Wireframe, &mut s, false);
        assert!(s.wireframe);
        apply(Action::Wireframe, &mut s, false);
        assert!(!s.wireframe);
    }

    #[test]
    fn the_overlay_says_smooth_lines_only_where_they_apply() {
        let mut s = RenderSettings {
            technique: Technique::Lines,
            samples: 1,
            smooth_lines: true,
            ..RenderSettings::default()
        };
        assert!(describe(&s).contains("smooth lines"));
        s.samples = 4;
        assert!(!describe(&s).contains("smooth lines"));
        s.samples = 1;
        s.technique = Technique::Ribbons;
        assert!(!describe(&s).contains("smooth lines"));
    }

    #[test]
    fn scaling_moves_at_least_one_and_stops_at_the_limits() {
        assert_eq!(scale(1, true, SEGMENTS), 2);
        assert_eq!(scale(2, false, SEGMENTS), 1);
        assert_eq!(scale(1, false, SEGMENTS), 1);
        assert_eq!(scale(100, true, SEGMENTS), 125);
        assert_eq!(scale(4000, true, SEGMENTS), 4096);
        let mut s = RenderSettings::default();
        s.strands.segments = 1;
        assert!(matches!(
            apply(Action::FewerSegments, &mut s, false),
            Change::Unavailable(_)
        ));
    }
}
