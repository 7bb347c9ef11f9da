//! The key bindings: one table used both to handle keys and to print the F1 help.
//!
//! Keys are physical (by position, US-layout names), so WASD stays under the left hand on any
//! layout.

use winit::keyboard::KeyCode;

/// What a key does. Movement actions act while held; the others once per press.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Action {
    Forward,
    Back,
    Left,
    Right,
    Down,
    Up,
    ResetCamera,
    PauseLight,
    /// Next technique (previous with Shift).
    Technique,
    Shading,
    Shadows,
    /// Next transparency mode (opaque, wboit, kbuffer).
    Transparency,
    Interpolation,
    MoreStrands,
    FewerStrands,
    FewerSegments,
    MoreSegments,
    Wireframe,
    Lod,
    /// Wind on / off (simulation).
    Wind,
    /// Guide simulation back to rest.
    ResetSimulation,
    Help,
    Overlay,
    Screenshot,
    Quit,
}

impl Action {
    /// Whether the action lasts while the key is held (fly movement).
    pub fn is_held(self) -> bool {
        matches!(
            self,
            Action::Forward
                | Action::Back
                | Action::Left
                | Action::Right
                | Action::Down
                | Action::Up
        )
    }
}

/// One help line: its keys and what each does.
pub struct Binding {
    pub keys: &'static [(KeyCode, Action)],
    /// The keys as the help shows them.
    pub label: &'static str,
    pub help: &'static str,
}

pub const BINDINGS: &[Binding] = &[
    Binding {
        keys: &[
            (KeyCode::KeyW, Action::Forward),
            (KeyCode::KeyA, Action::Left),
            (KeyCode::KeyS, Action::Back),
            (KeyCode::KeyD, Action::Right),
        ],
        label: "W A S D",
        help: "fly forward / left / back / right",
    },
    Binding {
        keys: &[(KeyCode::KeyQ, Action::Down), (KeyCode::KeyE, Action::Up)],
        label: "Q E",
        help: "fly down / up",
    },
    Binding {
        keys: &[(KeyCode::KeyR, Action::ResetCamera)],
        label: "R",
        help: "reset the camera to the framed view",
    },
    Binding {
        keys: &[(KeyCode::KeyP, Action::PauseLight)],
        label: "P",
        help: "pause / resume the orbiting light",
    },
    Binding {
        keys: &[(KeyCode::KeyT, Action::Technique)],
        label: "T",
        help: "next technique (Shift: previous)",
    },
    Binding {
        keys: &[(KeyCode::KeyH, Action::Shading)],
        label: "H",
        help: "next shading model",
    },
    Binding {
        keys: &[(KeyCode::KeyM, Action::Shadows)],
        label: "M",
        help: "next shadow mode",
    },
    Binding {
        keys: &[(KeyCode::KeyV, Action::Transparency)],
        label: "V",
        help: "next transparency mode (opaque / coverage + WBOIT / + k-buffer)",
    },
    Binding {
        keys: &[(KeyCode::KeyI, Action::Interpolation)],
        label: "I",
        help: "next strand interpolation",
    },
    Binding {
        keys: &[
            (KeyCode::Equal, Action::MoreStrands),
            (KeyCode::NumpadAdd, Action::MoreStrands),
            (KeyCode::Minus, Action::FewerStrands),
            (KeyCode::NumpadSubtract, Action::FewerStrands),
        ],
        label: "+ -",
        help: "more / fewer strands",
    },
    Binding {
        keys: &[
            (KeyCode::BracketLeft, Action::FewerSegments),
            (KeyCode::BracketRight, Action::MoreSegments),
        ],
        label: "[ ]",
        help: "fewer / more segments per strand",
    },
    Binding {
        keys: &[(KeyCode::KeyF, Action::Wireframe)],
        label: "F",
        help: "wireframe on / off",
    },
    Binding {
        keys: &[(KeyCode::KeyL, Action::Lod)],
        label: "L",
        help: "distance LOD on / off (tess)",
    },
    Binding {
        keys: &[(KeyCode::KeyG, Action::Wind)],
        label: "G",
        help: "wind on / off (--simulate)",
    },
    Binding {
        keys: &[(KeyCode::KeyB, Action::ResetSimulation)],
        label: "B",
        help: "simulation back to rest (--simulate)",
    },
    Binding {
        keys: &[(KeyCode::F1, Action::Help)],
        label: "F1",
        help: "this help",
    },
    Binding {
        keys: &[(KeyCode::KeyO, Action::Overlay)],
        label: "O",
        help: "overlay on / off",
    },
    Binding {
        keys: &[(KeyCode::KeyK, Action::Screenshot)],
        label: "K",
        help: "screenshot (vkhair-<date>-<time>.png)",
    },
    Binding {
        keys: &[(KeyCode::Escape, Action::Quit)],
        label: "Esc",
        help: "quit",
    },
];

/// Mouse controls, shown after the keys.
pub const MOUSE_HELP: &[(&str, &str)] = &[
    ("drag", "look around (any mouse button)"),
    ("wheel", "fly speed"),
    ("Ctrl+drag", "move the head (--simulate)"),
];

/// The action bound to a physical key.
pub fn action_for(code: KeyCode) -> Option<Action> {
    BINDINGS
        .iter()
        .flat_map(|b| b.keys.iter())
        .find(|(k, _)| *k == code)
        .map(|&(_, a)| a)
}

/// The help panel's lines: `label  description`, aligned.
pub fn help_lines() -> Vec<String> {
    let rows = BINDINGS
        .iter()
        .map(|b| (b.label, b.help))
        .chain(MOUSE_HELP.iter().copied());
    let width = BINDINGS
        .iter()
        .map(|b| b.label.len())
        .chain(MOUSE_HELP.iter().map(|m| m.0.len()))
        .max()
        .unwrap_or(0);
    rows.map(|(label, help)| format!("{label:<width$}  {help}"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn no_key_is_bound_twice() {
        let mut seen = HashSet::new();
        for (key, _) in BINDINGS.iter().flat_map(|b| b.keys.iter()) {
            assert!(seen.insert(*key), "{key:?} is bound twice");
        }
    }

    #[test]
    fn every_action_has_a_key_and_a_help_line() {
        let all = [
            Action::Forward,
            Action::Back,
            Action::Left,
            Action::Right,
            Action::Down,
            Action::Up,
            Action::ResetCamera,
            Action::PauseLight,
            Action::Technique,
            Action::Shading,
            Action::Shadows,
            Action::Transparency,
            Action::Interpolation,
            Action::MoreStrands,
            Action::FewerStrands,
            Action::FewerSegments,
            Action::MoreSegments,
            Action::Wireframe,
            Action::Lod,
            Action::Wind,
            Action::ResetSimulation,
            Action::Help,
            Action::Overlay,
            Action::Screenshot,
            Action::Quit,
        ];
        for a in all {
            assert!(
                BINDINGS.iter().any(|b| b.keys.iter().any(|&(_, x)| x == a)),
                "{a:?} has no key"
            );
        }
        assert_eq!(help_lines().len(), BINDINGS.len() + MOUSE_HELP.len());
        assert_eq!(action_for(KeyCode::KeyK), Some(Action::Screenshot));
        assert_eq!(action_for(KeyCode::NumpadAdd), Some(Action::MoreStrands));
        assert_eq!(action_for(KeyCode::KeyZ), None);
    }

    #[test]
    fn help_lines_are_aligned() {
        let lines = help_lines();
        let col = lines[0].find("fly").unwrap();
        // Every description starts in the same column.
        assert!(
            lines
                .iter()
                .all(|l| l.as_bytes()[col - 1] == b' ' && l.as_bytes()[col] != b' '),
            "{lines:#?}"
        );
    }
}
