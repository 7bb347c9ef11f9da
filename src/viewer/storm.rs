//! `--script-storm N`: a scripted run's resize storm. Each cycle resizes the window to the next
//! size of a fixed pseudo-random sequence (1x1 included), waits until a frame was drawn at that
//! size, then minimizes and restores it; the last cycle returns to the starting size, so the
//! run's final frame can be compared with `vkhair render`. One step per redraw, so the
//! swapchain is recreated, skipped while minimized and recreated again as fast as the window
//! system allows.

/// What the storm asks of the window before a redraw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StormStep {
    Resize(u32, u32),
    /// Minimize: the surface has zero size until `Restore`.
    Minimize,
    Restore,
    /// Waiting for the window (and so the swapchain) to reach the requested size.
    Wait,
    /// The storm is over; frames go on as usual.
    Done,
}

#[derive(Debug, Clone)]
pub struct Storm {
    cycles: u32,
    step: u32,
    home: (u32, u32),
    /// Resizes and minimize/restore cycles done so far.
    pub resizes: u32,
    pub minimizes: u32,
    /// Resizes whose size was reached (a frame drawn at it) before the storm went on.
    pub reached: u32,
    /// The size being waited for, and for how many redraws so far.
    waiting: Option<((u32, u32), u32)>,
}

/// Redraws to wait for a requested size before going on without it (the window system may
/// refuse a size, e.g. a window manager's minimum).
const MAX_WAIT: u32 = 30;

impl Storm {
    /// `cycles` resize + minimize/restore cycles ending at `home` (the starting window size).
    pub fn new(cycles: u32, home: (u32, u32)) -> Storm {
        Storm {
            cycles,
            step: 0,
            home,
            resizes: 0,
            minimizes: 0,
            reached: 0,
            waiting: None,
        }
    }

    pub fn done(&self) -> bool {
        self.step >= self.cycles * 3
    }

    /// The size of cycle `i`: the home size for the last one, else a hash of `i` spread over
    /// 1..=400 x 1..=300 pixels (every 16th cycle 1x1: the smallest surface).
    fn size(&self, i: u32) -> (u32, u32) {
        if i + 1 == self.cycles {
            return self.home;
        }
        if i % 16 == 7 {
            return (1, 1);
        }
        let h = i.wrapping_mul(0x9E37_79B9).rotate_left(13) ^ 0x85EB_CA6B;
        (1 + h % 400, 1 + (h >> 16) % 300)
    }

    /// The next step (call once per redraw); `drawn` is the size the last frame was drawn at.
    pub fn next_step(&mut self, drawn: (u32, u32)) -> StormStep {
        if let Some((size, waited)) = self.waiting {
            if drawn == size {
                self.reached += 1;
            } else if waited < MAX_WAIT {
                self.waiting = Some((size, waited + 1));
                return StormStep::Wait;
            }
            self.waiting = None;
        }
        if self.done() {
            return StormStep::Done;
        }
        let (cycle, phase) = (self.step / 3, self.step % 3);
        self.step += 1;
        match phase {
            0 => {
                self.resizes += 1;
                let (w, h) = self.size(cycle);
                self.waiting = Some(((w, h), 0));
                StormStep::Resize(w, h)
            }
            1 => {
                self.minimizes += 1;
                StormStep::Minimize
            }
            _ => StormStep::Restore,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cycles_resize_minimize_restore_and_end_at_home() {
        let mut s = Storm::new(20, (160, 120));
        // A window that reaches every size at once.
        let mut drawn = (160, 120);
        let steps: Vec<_> = std::iter::from_fn(|| match s.next_step(drawn) {
            StormStep::Done => None,
            step => {
                if let StormStep::Resize(w, h) = step {
                    drawn = (w, h);
                }
                Some(step)
            }
        })
        .collect();
        assert_eq!(steps.len(), 60);
        assert_eq!((s.resizes, s.minimizes, s.reached), (20, 20, 20));
        assert!(s.done());
        assert_eq!(steps[57], StormStep::Resize(160, 120));
        assert_eq!(steps[21], StormStep::Resize(1, 1)); // cycle 7
        for (i, step) in steps.iter().enumerate() {
            match (i % 3, step) {
                (0, StormStep::Resize(w, h)) => {
                    assert!((1..=400).contains(w) && (1..=300).contains(h))
                }
                (1, StormStep::Minimize) | (2, StormStep::Restore) => {}
                _ => panic!("step {i}: {step:?}"),
            }
        }
        let sizes: std::collections::HashSet<_> = steps
            .iter()
            .filter_map(|s| match s {
                StormStep::Resize(w, h) => Some((w, h)),
                _ => None,
            })
            .collect();
        assert!(sizes.len() > 15, "the sizes should vary: {sizes:?}");
    }

    #[test]
    fn waits_for_a_size_then_gives_up() {
        let mut s = Storm::new(2, (50, 40));
        let StormStep::Resize(w, h) = s.next_step((50, 40)) else {
            panic!("a storm starts with a resize");
        };
        assert_eq!(s.next_step((50, 40)), StormStep::Wait);
        assert_eq!(s.next_step((w, h)), StormStep::Minimize);
        assert_eq!(s.reached, 1);
        assert_eq!(s.next_step((0, 0)), StormStep::Restore);
        assert_eq!(s.next_step((w, h)), StormStep::Resize(50, 40));
        // A size never reached: MAX_WAIT waits, then the storm goes on.
        for _ in 0..MAX_WAIT {
            assert_eq!(s.next_step((w, h)), StormStep::Wait);
        }
        assert_eq!(s.next_step((w, h)), StormStep::Minimize);
        assert_eq!((s.resizes, s.reached), (2, 1));
    }
}
