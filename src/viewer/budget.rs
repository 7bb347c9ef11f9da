//! The viewer's frame-time budget (`--budget-ms`): while the camera moves, frames are drawn at
//! a cheaper rung of a quality ladder picked from measured frame times; when it stops, the full
//! frame is drawn again.
//!
//! The ladder gives up, in order: MSAA, resolution, then follow strands and segments (the
//! remaining strands widened so the hair keeps its coverage). A rung's cost is measured the first
//! time it is drawn; until then it is predicted from a measured rung by [`Quality::work`].

use crate::render::RenderSettings;

/// Default `--budget-ms`: 30 frames a second while moving, the thesis's interactive bar.
pub const DEFAULT_BUDGET_MS: f32 = 33.0;

/// Frames at a rung well under budget before the next better rung is tried.
const CALM_FRAMES: u32 = 8;
/// "Well under": the frame time below this fraction of the budget.
const CALM_MARGIN: f32 = 0.6;
/// Weight of the newest frame in a rung's smoothed cost.
const SMOOTHING: f32 = 0.5;
/// Per refused climb, a known over-budget cost of the rung above is forgotten by this factor,
/// so a view that became cheaper (zoomed out, fewer pixels of hair) is retried eventually.
const FORGET: f32 = 0.85;

/// What one rung draws, relative to the still frame's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quality {
    /// MSAA samples (1 or the still frame's count).
    pub samples: u32,
    /// Scale of each side of the frame (the rung's targets are blitted up to the window).
    pub resolution: f32,
    /// Fraction of the follow strands drawn (every n-th, widened n times).
    pub strands: f32,
    /// Fraction of the segments per strand.
    pub segments: f32,
}

impl Quality {
    /// The still frame: nothing given up.
    pub fn full(samples: u32) -> Quality {
        Quality {
            samples,
            resolution: 1.0,
            strands: 1.0,
            segments: 1.0,
        }
    }

    /// Relative cost, a prior used only until the rung is measured: half fill (pixels ×
    /// samples, a 4× MSAA pixel counted as two) and half geometry (strands × segments): about
    /// llvmpipe's split on the thesis scene (`docs/performance.md`), and a reasonable guess for
    /// a small GPU.
    pub fn work(&self) -> f32 {
        let samples = if self.samples > 1 { 2.0 } else { 1.0 };
        let fill = self.resolution * self.resolution * samples;
        0.5 * fill + 0.5 * self.strands * self.segments
    }

    /// `still` at this rung: MSAA, follow strands and segments lowered (strands widened to
    /// keep their coverage), and the frame size scaled.
    pub fn apply(&self, still: &RenderSettings, groom_strands: u32) -> RenderSettings {
        let mut s = still.clone();
        s.samples = self.samples;
        (s.width, s.height) = self.extent(still.width, still.height);
        if self.strands < 1.0 {
            let all = still.strands.count.unwrap_or(groom_strands).max(1);
            let kept = ((all as f32 * self.strands).round() as u32).max(1);
            s.strands.count = Some(kept);
            s.strands.ribbon.width_scale *= all as f32 / kept as f32;
        }
        if self.segments < 1.0 {
            s.strands.segments =
                ((still.strands.segments as f32 * self.segments).round() as u32).max(1);
        }
        s
    }

    /// Whether drawing this rung needs a renderer of its own: anything but the resolution
    /// differs from the still frame (a resolution rung draws with the still renderer into
    /// smaller targets, sharing its state, e.g. the guide simulation).
    pub fn needs_renderer(&self, still_samples: u32) -> bool {
        self.samples != still_samples || self.strands < 1.0 || self.segments < 1.0
    }

    /// The rung's frame size for a window of `width` × `height` pixels.
    pub fn extent(&self, width: u32, height: u32) -> (u32, u32) {
        let scale = |v: u32| ((v as f32 * self.resolution).round() as u32).max(1);
        (scale(width), scale(height))
    }

    /// For the overlay: what this rung gives up, e.g. `1x MSAA, 75% res, 50% strands`.
    pub fn describe(&self, still_samples: u32) -> String {
        let mut parts = Vec::new();
        if self.samples != still_samples {
            parts.push(format!("{}x MSAA", self.samples));
        }
        let percent = |f: f32| (f * 100.0).round() as u32;
        if self.resolution < 1.0 {
            parts.push(format!("{}% res", percent(self.resolution)));
        }
        if self.strands < 1.0 {
            parts.push(format!("{}% strands", percent(self.strands)));
        }
        if self.segments < 1.0 {
            parts.push(format!("{}% segments", percent(self.segments)));
        }
        if parts.is_empty() {
            "full quality".into()
        } else {
            parts.join(", ")
        }
    }
}

/// The rungs for `still`, from full quality to the cheapest. Strands and segments are lowered
/// only for techniques that draw follow strands (brute force draws the input as it is).
/// `resolution_only`: only rungs the still renderer can draw (see
/// [`Quality::needs_renderer`]), for a renderer whose state a second one would not share.
pub fn ladder(still: &RenderSettings, resolution_only: bool) -> Vec<Quality> {
    let follow = still.technique.draws_follow_strands() && !resolution_only;
    let mut q = Quality::full(still.samples);
    let mut rungs = vec![q];
    let mut push = |q: Quality| {
        if rungs.last() != Some(&q) {
            rungs.push(q);
        }
    };
    if !resolution_only {
        q.samples = 1;
        push(q);
    }
    q.resolution = 0.75;
    push(q);
    if follow {
        q.strands = 0.5;
        push(q);
    }
    q.resolution = 0.5;
    push(q);
    if follow {
        // Not fewer: each kept strand is drawn 4x as wide, and wider ones read as flat cards.
        q.strands = 0.25;
        q.segments = 0.5;
        push(q);
    }
    q.resolution = 0.35;
    push(q);
    rungs
}

/// Picks the rung of moving frames from measured frame times.
#[derive(Debug, Clone)]
pub struct Budget {
    budget_ms: f32,
    ladder: Vec<Quality>,
    /// The rung moving frames are drawn at.
    rung: usize,
    /// Smoothed frame time of each rung, ms; `None` until it has been drawn.
    cost: Vec<Option<f32>>,
    /// Consecutive measured moving frames well under budget.
    calm: u32,
}

impl Budget {
    /// `budget_ms` > 0; `ladder` starts with full quality (see [`ladder`]).
    pub fn new(budget_ms: f32, ladder: Vec<Quality>) -> Budget {
        assert!(budget_ms > 0.0 && !ladder.is_empty());
        Budget {
            budget_ms,
            cost: vec![None; ladder.len()],
            ladder,
            rung: 0,
            calm: 0,
        }
    }

    pub fn budget_ms(&self) -> f32 {
        self.budget_ms
    }

    pub fn ladder(&self) -> &[Quality] {
        &self.ladder
    }

    /// The rung to draw: the moving rung while the camera moves, full quality otherwise.
    pub fn rung_for(&self, moving: bool) -> usize {
        if moving {
            self.rung
        } else {
            0
        }
    }

    /// Smoothed measured frame time of `rung`, ms.
    pub fn cost(&self, rung: usize) -> Option<f32> {
        self.cost[rung]
    }

    /// A frame drawn at `rung` took `ms` (frames that rebuilt a renderer are not reported).
    /// Moves the moving rung: down as soon as a frame is over budget, to the first rung
    /// predicted to fit; up one rung after [`CALM_FRAMES`] frames well under budget when that
    /// rung is predicted to fit and is not known to be over budget.
    pub fn record(&mut self, rung: usize, ms: f32) {
        let smoothed = match self.cost[rung] {
            Some(c) => c + SMOOTHING * (ms - c),
            None => ms,
        };
        self.cost[rung] = Some(smoothed);
        // A still frame informs the moving rung before the first movement; afterwards only
        // the moving rung's own frames move it.
        if rung != self.rung && !(rung == 0 && self.cost[self.rung].is_none()) {
            return;
        }
        if smoothed > self.budget_ms {
            self.calm = 0;
            self.rung = self.first_fitting(rung, smoothed);
        } else if smoothed < CALM_MARGIN * self.budget_ms && self.rung > 0 {
            self.calm += 1;
            if self.calm >= CALM_FRAMES {
                self.calm = 0;
                let up = self.rung - 1;
                let predicted = smoothed * self.ladder[up].work() / self.ladder[rung].work();
                match self.cost[up] {
                    _ if predicted > self.budget_ms => {}
                    Some(c) if c > self.budget_ms => self.cost[up] = Some(c * FORGET),
                    _ => self.rung = up,
                }
            }
        } else {
            self.calm = 0;
        }
    }

    /// The best rung below `from` (which took `ms`) whose cost, measured or predicted from
    /// `from`'s, fits the budget; the cheapest when none does.
    fn first_fitting(&self, from: usize, ms: f32) -> usize {
        let per_work = ms / self.ladder[from].work();
        (from + 1..self.ladder.len())
            .find(|&r| {
                let cost = self.cost[r].unwrap_or(per_work * self.ladder[r].work());
                cost <= self.budget_ms
            })
            .unwrap_or(self.ladder.len() - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::Technique;

    fn settings(technique: Technique, samples: u32) -> RenderSettings {
        RenderSettings {
            technique,
            samples,
            ..RenderSettings::default()
        }
    }

    #[test]
    fn the_ladder_gets_cheaper_and_skips_what_the_technique_cannot_lower() {
        let tess = ladder(&settings(Technique::Tess, 4), false);
        assert_eq!(tess[0], Quality::full(4));
        assert!(
            tess.windows(2).all(|w| w[1].work() < w[0].work()),
            "{tess:?}"
        );
        assert!(tess.last().unwrap().strands < 1.0);
        let brute = ladder(&settings(Technique::Brute, 1), false);
        assert!(brute.iter().all(|q| q.strands == 1.0 && q.segments == 1.0));
        assert!(brute.windows(2).all(|w| w[1].work() < w[0].work()));
        // 1x MSAA already: no rung that changes nothing.
        assert_eq!(brute[1].resolution, 0.75);
        assert!(!brute.iter().any(|q| q.needs_renderer(1)));
        assert!(tess.iter().skip(1).any(|q| q.needs_renderer(4)));
        // A simulating renderer: resolution only, all drawn by the still renderer.
        let shared = ladder(&settings(Technique::Tess, 4), true);
        assert!(shared.len() > 2 && shared.iter().all(|q| !q.needs_renderer(4)));
    }

    #[test]
    fn a_rung_widens_the_strands_it_keeps() {
        let still = settings(Technique::Ribbons, 4);
        let q = Quality {
            samples: 1,
            resolution: 0.5,
            strands: 0.25,
            segments: 0.5,
        };
        let s = q.apply(&still, 1000);
        assert_eq!((s.samples, s.width, s.height), (1, 640, 360));
        assert_eq!(s.strands.count, Some(250));
        assert_eq!(s.strands.segments, 15);
        assert!(
            (s.strands.ribbon.width_scale - 4.0 * still.strands.ribbon.width_scale).abs() < 1e-5
        );
        assert_eq!(q.describe(4), "1x MSAA, 50% res, 25% strands, 50% segments");
        assert_eq!(Quality::full(4).describe(4), "full quality");
    }

    /// A made-up device whose frame time is `ms_per_work` × the rung's work.
    fn run(budget: &mut Budget, ms_per_work: f32, frames: usize, moving: bool) -> Vec<usize> {
        (0..frames)
            .map(|_| {
                let r = budget.rung_for(moving);
                budget.record(r, ms_per_work * budget.ladder()[r].work());
                r
            })
            .collect()
    }

    #[test]
    fn moving_frames_settle_on_the_best_rung_within_budget_and_still_frames_are_full() {
        let rungs = ladder(&settings(Technique::Tess, 4), false);
        let ms_per_work = 100.0;
        let mut b = Budget::new(33.0, rungs.clone());
        // Still frames first: the full frame's cost already picks the moving rung.
        assert_eq!(run(&mut b, ms_per_work, 3, false), vec![0, 0, 0]);
        let best = (0..rungs.len())
            .find(|&r| ms_per_work * rungs[r].work() <= 33.0)
            .unwrap();
        let moving = run(&mut b, ms_per_work, 40, true);
        assert!(moving.iter().all(|&r| r == best), "{moving:?}, best {best}");
        assert_eq!(b.rung_for(false), 0);
    }

    #[test]
    fn a_device_that_speeds_up_climbs_back_and_one_that_cannot_fit_takes_the_cheapest() {
        let rungs = ladder(&settings(Technique::Lines, 4), false);
        let mut b = Budget::new(33.0, rungs.clone());
        run(&mut b, 200.0, 5, true);
        let low = b.rung_for(true);
        assert!(low > 0);
        // Much faster (e.g. the view zoomed out), so that the 1x rung is well under budget:
        // climbs back to full quality, one rung per calm streak, without oscillating. Full
        // quality's old over-budget cost is forgotten on the way.
        let climb = run(&mut b, 12.0, 400, true);
        assert!(climb.windows(2).all(|w| w[1] <= w[0]), "{climb:?}");
        assert_eq!(b.rung_for(true), 0);
        // 20 ms per work unit: 1x MSAA takes 20 ms, not "well under" 33, so the rung holds
        // there rather than probing 4x (30 ms predicted) every few frames.
        let mut held = Budget::new(33.0, ladder(&settings(Technique::Lines, 4), false));
        run(&mut held, 200.0, 5, true);
        run(&mut held, 20.0, 400, true);
        assert_eq!(held.rung_for(true), 1);
        let mut hopeless = Budget::new(1.0, rungs.clone());
        run(&mut hopeless, 1000.0, 3, true);
        assert_eq!(hopeless.rung_for(true), rungs.len() - 1);
    }

    #[test]
    fn a_known_over_budget_rung_is_retried_only_after_it_is_forgotten() {
        let rungs = ladder(&settings(Technique::Tess, 1), false);
        let mut b = Budget::new(33.0, rungs);
        b.record(0, 100.0);
        let r = b.rung_for(true);
        assert!(r > 1);
        // The rung above was drawn once and took 60 ms, more than its prior predicts.
        b.record(r - 1, 60.0);
        assert_eq!(b.rung_for(true), r);
        // Frames at a tenth of the budget: the prior says the rung above fits, its measured
        // cost says no, so the climb is refused and the cost forgotten a little.
        for _ in 0..CALM_FRAMES {
            b.record(r, 3.3);
        }
        assert_eq!(b.rung_for(true), r);
        let forgotten = b.cost(r - 1).unwrap();
        assert!(forgotten < 60.0 && forgotten > 33.0, "{forgotten}");
        // Forgotten below the budget after enough calm streaks: retried.
        for _ in 0..CALM_FRAMES * 8 {
            b.record(r, 3.3);
        }
        assert!(b.rung_for(true) < r);
    }
}
