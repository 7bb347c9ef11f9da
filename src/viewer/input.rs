//! Keyboard and mouse state between frames: held fly keys, mouse-look drags and scrolling.

use super::keys::Action;
use glam::Vec3;
use std::collections::HashSet;

#[derive(Debug, Default)]
pub struct Input {
    /// Movement actions whose key is down.
    held: HashSet<Action>,
    /// Mouse buttons down; looking while any is.
    buttons: u32,
    /// Last cursor position, window pixels.
    cursor: Option<(f64, f64)>,
    /// Cursor travel while dragging since the last `take_look`, pixels.
    look: (f64, f64),
    /// Ctrl is down: a drag moves the simulated head instead of the camera.
    pub ctrl: bool,
    /// Cursor travel while Ctrl-dragging since the last `take_head_drag`, pixels.
    head: (f64, f64),
    /// Scroll since the last `take_scroll`, in wheel notches (lines).
    scroll: f32,
}

impl Input {
    /// A key bound to a movement action went down or up.
    pub fn key(&mut self, action: Action, pressed: bool) {
        if !action.is_held() {
            return;
        }
        if pressed {
            self.held.insert(action);
        } else {
            self.held.remove(&action);
        }
    }

    /// Unit-free direction in camera space from the held keys: x right, y up, z forward.
    /// Opposite keys cancel; the result is not normalized (diagonals are faster, as in most
    /// fly cameras, which keeps the math obvious).
    pub fn movement(&self) -> Vec3 {
        let axis = |pos: Action, neg: Action| {
            self.held.contains(&pos) as i32 as f32 - self.held.contains(&neg) as i32 as f32
        };
        Vec3::new(
            axis(Action::Right, Action::Left),
            axis(Action::Up, Action::Down),
            axis(Action::Forward, Action::Back),
        )
    }

    pub fn mouse_button(&mut self, pressed: bool) {
        self.buttons = if pressed {
            self.buttons + 1
        } else {
            self.buttons.saturating_sub(1)
        };
    }

    pub fn cursor_moved(&mut self, x: f64, y: f64) {
        if let Some((px, py)) = self.cursor {
            if self.buttons > 0 && self.ctrl {
                self.head.0 += x - px;
                self.head.1 += y - py;
            } else if self.buttons > 0 {
                self.look.0 += x - px;
                self.look.1 += y - py;
            }
        }
        self.cursor = Some((x, y));
    }

    /// Wheel notches, positive away from the user.
    pub fn scrolled(&mut self, notches: f32) {
        self.scroll += notches;
    }

    /// Drag distance (pixels right, pixels down) since the last call.
    pub fn take_look(&mut self) -> (f32, f32) {
        let l = std::mem::take(&mut self.look);
        (l.0 as f32, l.1 as f32)
    }

    /// Ctrl-drag distance (pixels right, pixels down) since the last call.
    pub fn take_head_drag(&mut self) -> (f32, f32) {
        let h = std::mem::take(&mut self.head);
        (h.0 as f32, h.1 as f32)
    }

    pub fn take_scroll(&mut self) -> f32 {
        std::mem::take(&mut self.scroll)
    }

    /// Focus lost: key and button releases will not arrive, so forget what is held.
    pub fn clear(&mut self) {
        self.held.clear();
        self.buttons = 0;
        self.cursor = None;
        self.look = (0.0, 0.0);
        self.head = (0.0, 0.0);
        self.ctrl = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_keys_combine_and_cancel() {
        let mut i = Input::default();
        i.key(Action::Forward, true);
        i.key(Action::Left, true);
        assert_eq!(i.movement(), Vec3::new(-1.0, 0.0, 1.0));
        i.key(Action::Back, true);
        assert_eq!(i.movement().z, 0.0);
        i.key(Action::Forward, false);
        i.key(Action::Back, false);
        i.key(Action::Technique, true); // not a movement action: ignored
        assert_eq!(i.movement(), Vec3::new(-1.0, 0.0, 0.0));
        i.clear();
        assert_eq!(i.movement(), Vec3::ZERO);
    }

    #[test]
    fn the_mouse_looks_only_while_a_button_is_held() {
        let mut i = Input::default();
        i.cursor_moved(10.0, 10.0);
        i.cursor_moved(20.0, 15.0);
        assert_eq!(i.take_look(), (0.0, 0.0));
        i.mouse_button(true);
        i.cursor_moved(25.0, 5.0);
        assert_eq!(i.take_look(), (5.0, -10.0));
        assert_eq!(i.take_look(), (0.0, 0.0));
        i.mouse_button(false);
        i.cursor_moved(0.0, 0.0);
        assert_eq!(i.take_look(), (0.0, 0.0));
        // With Ctrl, a drag moves the head, not the camera.
        i.mouse_button(true);
        i.ctrl = true;
        i.cursor_moved(4.0, 3.0);
        assert_eq!(
            (i.take_look(), i.take_head_drag()),
            ((0.0, 0.0), (4.0, 3.0))
        );
        i.mouse_button(false);
        i.scrolled(1.0);
        i.scrolled(2.0);
        assert_eq!(i.take_scroll(), 3.0);
        assert_eq!(i.take_scroll(), 0.0);
    }
}
