//! What the viewer shows besides the frame: smoothed frame time, status messages, the help
//! panel (as overlay text) and the window title; plus screenshot file names.

use super::keys;
use crate::render::overlay::{TextLine, TextPanel};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// Weight of the newest frame in the exponential moving average of the frame time.
const EMA_WEIGHT: f32 = 0.1;
/// How long a status message stays on screen.
const MESSAGE_TIME: Duration = Duration::from_secs(4);

const WHITE: [f32; 4] = [1.0, 1.0, 1.0, 1.0];
const GREY: [f32; 4] = [0.6, 0.6, 0.6, 1.0];
const YELLOW: [f32; 4] = [1.0, 0.85, 0.2, 1.0];
const PANEL: [f32; 4] = [0.0, 0.0, 0.0, 0.6];

/// Frame time smoothed with an exponential moving average.
#[derive(Debug, Default, Clone, Copy)]
pub struct FrameTimer {
    /// Seconds; `None` before the first frame.
    ema: Option<f32>,
}

impl FrameTimer {
    /// Adds one frame that took `dt` seconds (wall clock, present to present).
    pub fn push(&mut self, dt: f32) {
        self.ema = Some(match self.ema {
            Some(e) => e + EMA_WEIGHT * (dt - e),
            None => dt,
        });
    }

    /// Smoothed milliseconds per frame (0 before the first frame).
    pub fn ms(&self) -> f32 {
        self.ema.unwrap_or(0.0) * 1000.0
    }

    /// Smoothed frames per second (0 before the first frame).
    pub fn fps(&self) -> f32 {
        self.ema.filter(|&e| e > 0.0).map_or(0.0, |e| 1.0 / e)
    }

    /// `12.3 ms  81.3 fps`.
    pub fn text(&self) -> String {
        format!("{:.1} ms  {:.1} fps", self.ms(), self.fps())
    }
}

/// The overlay's state between frames.
#[derive(Debug, Default)]
pub struct Hud {
    pub timer: FrameTimer,
    pub show_help: bool,
    message: Option<(String, Instant)>,
}

/// Facts about the current frame, for the overlay's status panel.
pub struct Status<'a> {
    pub modes: &'a str,
    pub width: u32,
    pub height: u32,
    pub present_mode: &'a str,
    pub time: f32,
    pub light_paused: bool,
    pub speed: f32,
    /// `--budget-ms`: what the frame gave up (see `Session::budget_line`).
    pub budget: Option<&'a str>,
    /// Strands drawn and the groom they come from.
    pub hair: &'a str,
}

impl Hud {
    /// Shows `text` for a few seconds and logs it.
    pub fn message(&mut self, text: impl Into<String>) {
        let text = text.into();
        log::info!("{text}");
        self.message = Some((text, Instant::now()));
    }

    fn current_message(&self) -> Option<&str> {
        self.message
            .as_ref()
            .filter(|(_, at)| at.elapsed() < MESSAGE_TIME)
            .map(|(m, _)| m.as_str())
    }

    /// The status panel (top-left) and, with F1, the help panel below it.
    pub fn panels(&self, s: &Status) -> Vec<TextPanel> {
        let mut lines = vec![
            TextLine::new(self.timer.text(), WHITE),
            TextLine::new(s.modes, WHITE),
            TextLine::new(
                format!(
                    "{}x{} {}  t {:.1} s{}  speed {}/s",
                    s.width,
                    s.height,
                    s.present_mode,
                    s.time,
                    if s.light_paused { " (paused)" } else { "" },
                    three_digits(s.speed)
                ),
                GREY,
            ),
        ];
        lines.push(TextLine::new(s.hair, GREY));
        if let Some(b) = s.budget {
            lines.push(TextLine::new(b, GREY));
        }
        if let Some(m) = self.current_message() {
            lines.push(TextLine::new(m, YELLOW));
        }
        if !self.show_help {
            lines.push(TextLine::new("F1: keys", GREY));
        }
        let status = TextPanel {
            x: 8.0,
            y: 8.0,
            scale: 1,
            lines,
            background: PANEL,
        };
        let mut panels = vec![status];
        if self.show_help {
            let (_, h) = crate::render::overlay::panel_size(&panels[0]);
            let lines = keys::help_lines()
                .into_iter()
                .map(|l| TextLine::new(l, WHITE))
                .collect();
            panels.push(TextPanel {
                x: 8.0,
                y: 8.0 + h + 6.0,
                scale: 1,
                lines,
                background: PANEL,
            });
        }
        panels
    }

    /// `vkhair | 12.3 ms (81 fps) | brute`.
    pub fn title(&self, modes: &str) -> String {
        format!(
            "vkhair | {:.1} ms ({:.0} fps) | {modes}",
            self.timer.ms(),
            self.timer.fps()
        )
    }
}

/// About three significant digits: `28.3`, `0.0123`, `1520`.
fn three_digits(v: f32) -> String {
    let decimals = (2 - v.abs().max(1e-6).log10().floor() as i32).clamp(0, 6) as usize;
    format!("{v:.decimals$}")
}

/// `vkhair-YYYYMMDD-HHMMSS-mmm.png` for the current UTC time.
pub fn screenshot_name() -> String {
    let now = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap_or_default();
    screenshot_name_at(now)
}

fn screenshot_name_at(since_epoch: Duration) -> String {
    let secs = since_epoch.as_secs();
    let (y, m, d) = civil_from_days((secs / 86_400) as i64);
    let t = secs % 86_400;
    format!(
        "vkhair-{y:04}{m:02}{d:02}-{:02}{:02}{:02}-{:03}.png",
        t / 3600,
        t / 60 % 60,
        t % 60,
        since_epoch.subsec_millis()
    )
}

/// Days since 1970-01-01 to a proleptic Gregorian (year, month, day); Howard Hinnant's
/// `civil_from_days`.
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + (m <= 2) as i64;
    (y, m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_average_follows_the_frame_time() {
        let mut t = FrameTimer::default();
        assert_eq!(t.fps(), 0.0);
        t.push(0.020);
        assert!((t.ms() - 20.0).abs() < 1e-4);
        for _ in 0..200 {
            t.push(0.010);
        }
        assert!((t.ms() - 10.0).abs() < 0.01, "{}", t.ms());
        assert!((t.fps() - 100.0).abs() < 0.1);
        // One slow frame moves the average by a tenth of the difference only.
        t.push(0.110);
        assert!((t.ms() - 20.0).abs() < 0.02);
        assert!(t.text().contains("ms") && t.text().contains("fps"));
    }

    #[test]
    fn speeds_show_three_digits() {
        assert_eq!(three_digits(28.285), "28.3");
        assert_eq!(three_digits(0.012345), "0.0123");
        assert_eq!(three_digits(1520.4), "1520");
        assert_eq!(three_digits(1.0), "1.00");
    }

    #[test]
    fn screenshot_names_carry_the_utc_date_and_time() {
        assert_eq!(
            screenshot_name_at(Duration::from_millis(0)),
            "vkhair-19700101-000000-000.png"
        );
        // 2024-02-29 13:45:07.089 UTC (a leap day).
        assert_eq!(
            screenshot_name_at(Duration::from_millis(1_709_214_307_089)),
            "vkhair-20240229-134507-089.png"
        );
        assert!(screenshot_name().starts_with("vkhair-2"));
    }

    #[test]
    fn help_panel_appears_below_the_status() {
        let mut hud = Hud::default();
        let s = Status {
            modes: "brute",
            width: 640,
            height: 480,
            present_mode: "fifo",
            time: 1.0,
            light_paused: true,
            speed: 1.0,
            budget: Some("budget 33 ms, moving: 1x MSAA"),
            hair: "3420 strands drawn; groom 3420 strands",
        };
        let one = hud.panels(&s);
        assert_eq!(one.len(), 1);
        assert!(one[0]
            .lines
            .iter()
            .any(|l| l.text.contains("3420 strands drawn")));
        assert!(one[0].lines.iter().any(|l| l.text.contains("(paused)")));
        assert!(one[0]
            .lines
            .iter()
            .any(|l| l.text.contains("moving: 1x MSAA")));
        hud.show_help = true;
        hud.message("technique: tess");
        let two = hud.panels(&s);
        assert_eq!(two.len(), 2);
        assert!(two[1].y > two[0].y);
        assert_eq!(two[1].lines.len(), keys::help_lines().len());
        assert!(two[0].lines.iter().any(|l| l.text == "technique: tess"));
        assert!(hud.title("brute").starts_with("vkhair | "));
    }
}
