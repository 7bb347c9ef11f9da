//! The fixed benchmark suite (`vkhair bench --suite`): the same grooms, techniques and frame
//! sizes on every machine, recorded with the machine (device, driver, Vulkan version, OS, CPU,
//! build profile, git revision), so that results from different machines can be set side by
//! side (`vkhair bench compare A.json B.json …`).

use std::fmt::Write as _;

use serde_json::{json, Value};

use super::{BenchConfig, Report};
use crate::gpu::DeviceInfo;
use crate::render::{RenderSettings, ShadingModel, ShadowMode, Technique};
use crate::scene::GuideSource;

/// The suite's grooms, by name: the thesis scene (the built-in groom, 418 guides, 12,500
/// follow strands × 30 segments), AMD's TressFX ponytail and bear (from `../shared`, skipped
/// without it), and a generated 100,000-strand groom drawn at 16 segments.
pub const GROOMS: [&str; 4] = ["thesis", "ponytail", "bear", "100k"];

/// The suite's frame sizes.
pub const RESOLUTIONS: [(u32, u32); 2] = [(1280, 720), (1920, 1080)];

/// The settings every suite configuration starts from: the thesis's shading (Marschner, PCF),
/// one sample; `groom` sets the thesis scene's and the 100k groom's strand counts.
pub fn base_settings(groom: &str, (width, height): (u32, u32)) -> RenderSettings {
    let mut s = RenderSettings {
        width,
        height,
        samples: 1,
        shading: ShadingModel::Marschner,
        ..RenderSettings::default()
    };
    s.hair_light_gain = s.shading.default_light_gain();
    s.shadows.mode = ShadowMode::Pcf;
    match groom {
        "thesis" => {
            s.guides = GuideSource::Auto(Some(418));
            s.strands.count = Some(12_500);
            s.strands.segments = 30;
        }
        "100k" => {
            s.strands.count = Some(100_000);
            s.strands.segments = 16;
        }
        _ => {}
    }
    s
}

/// Every configuration of the suite over `grooms` (`(scene index, name)`), each technique at
/// each frame size. Labels are `groom WxH technique`.
pub fn configs(grooms: &[(usize, &str)], techniques: &[Technique]) -> Vec<BenchConfig> {
    let mut out = Vec::new();
    for &(scene, name) in grooms {
        for size in RESOLUTIONS {
            for &t in techniques {
                let settings = RenderSettings {
                    technique: t,
                    ..base_settings(name, size)
                };
                out.push(BenchConfig {
                    label: format!("{name} {}x{} {t}", size.0, size.1),
                    variable: "suite".into(),
                    value: format!("{name} {}x{}", size.0, size.1),
                    settings,
                    scene,
                });
            }
        }
    }
    out
}

/// What the figures were measured on: the device, its driver and Vulkan version, the OS, the
/// CPU, the build profile and the git revision (`VKHAIR_GIT_REVISION` at build time, else the
/// checkout's `git describe --always --dirty`, else `unknown`).
pub fn machine(device: &DeviceInfo) -> Value {
    let os_release = std::fs::read_to_string("/etc/os-release").ok();
    let pretty = os_release.as_deref().and_then(|t| {
        t.lines()
            .find_map(|l| l.strip_prefix("PRETTY_NAME="))
            .map(|v| v.trim_matches('"').to_string())
    });
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let cpu = cpuinfo
        .lines()
        .find_map(|l| {
            l.strip_prefix("model name")
                .map(|v| v.trim_start_matches([' ', '\t', ':']))
        })
        .unwrap_or(std::env::consts::ARCH)
        .to_string();
    let threads = std::thread::available_parallelism().map_or(0, |n| n.get());
    json!({
        "device": device.name, "device_type": device.device_type, "vulkan": device.api_version,
        "driver": device.driver_name, "driver_info": device.driver_info,
        "os": pretty.unwrap_or_else(|| std::env::consts::OS.to_string()),
        "cpu": cpu, "cpu_threads": threads,
        "profile": if cfg!(debug_assertions) { "debug" } else { "release" },
        "revision": revision(),
        "vkhair_version": env!("CARGO_PKG_VERSION"),
    })
}

fn revision() -> String {
    if let Some(r) = option_env!("VKHAIR_GIT_REVISION") {
        return r.to_string();
    }
    let git = std::process::Command::new("git")
        .args([
            "-C",
            env!("CARGO_MANIFEST_DIR"),
            "describe",
            "--always",
            "--dirty",
            "--abbrev=12",
        ])
        .output();
    match git {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).trim().to_string(),
        _ => "unknown".into(),
    }
}

/// The suite's record: the machine, a compact table (`label` → GPU and CPU medians, strands
/// drawn) for comparing, and the grooms left out and why. (The run's full report, every frame
/// and setting, is the benchmark's own `bench.json` beside it.)
pub fn record(report: &Report, machine: Value, skipped: &[(String, String)]) -> Value {
    let rows: Vec<Value> = report
        .results
        .iter()
        .map(|r| {
            let median = |v: Vec<f64>| super::Summary::of(&v).map_or(0.0, |s| s.median);
            json!({
                "label": r.config.label,
                "gpu_median_ms": median(r.frames.iter().map(|f| f.gpu_ms).collect()),
                "cpu_median_ms": median(r.frames.iter().map(|f| f.cpu_ms).collect()),
                "strands_drawn": r.strands_drawn,
            })
        })
        .collect();
    let skipped: Vec<Value> = skipped
        .iter()
        .map(|(g, why)| json!({"groom": g, "why": why}))
        .collect();
    json!({"suite": 1, "command": report.command, "frames": report.frames, "warmup": report.warmup,
           "machine": machine, "rows": rows, "skipped": skipped})
}

/// One suite record's name (its file) and content.
pub type Run = (String, Value);

/// `vkhair bench compare`: the table of every row of the first run with each run's median GPU
/// time and its ratio to the first's, and an SVG of the ratios (one bar per run and row).
pub fn compare(runs: &[Run]) -> Result<(String, String), String> {
    let rows = |v: &Value| -> Result<Vec<(String, f64)>, String> {
        let list = v["rows"]
            .as_array()
            .ok_or("not a `bench --suite` record (no rows)")?;
        Ok(list
            .iter()
            .filter_map(|r| {
                Some((
                    r["label"].as_str()?.to_string(),
                    r["gpu_median_ms"].as_f64()?,
                ))
            })
            .collect())
    };
    let tables: Vec<Vec<(String, f64)>> = runs
        .iter()
        .map(|(name, v)| rows(v).map_err(|e| format!("{name}: {e}")))
        .collect::<Result<_, _>>()?;
    let Some(first) = tables.first() else {
        return Err("no record to compare".into());
    };
    let mut out = String::new();
    for (i, (name, v)) in runs.iter().enumerate() {
        let m = &v["machine"];
        let line = format!(
            "[{}] {name}: {} ({}), Vulkan {}, {}, {}, {} build, revision {}",
            i + 1,
            m["device"].as_str().unwrap_or("?"),
            m["driver_info"].as_str().unwrap_or("?"),
            m["vulkan"].as_str().unwrap_or("?"),
            m["os"].as_str().unwrap_or("?"),
            m["cpu"].as_str().unwrap_or("?"),
            m["profile"].as_str().unwrap_or("?"),
            m["revision"].as_str().unwrap_or("?")
        );
        writeln!(out, "{line}").unwrap();
    }
    write!(out, "{:<40}", "configuration (gpu median ms)").unwrap();
    for i in 0..runs.len() {
        write!(out, " {:>10}", format!("[{}]", i + 1)).unwrap();
        if i > 0 {
            write!(out, " {:>7}", format!("/[1]")).unwrap();
        }
    }
    out.push('\n');
    let mut bars: Vec<(String, Vec<Option<f64>>)> = Vec::new();
    for (label, base) in first {
        write!(out, "{label:<40} {base:>10.2}").unwrap();
        let mut ratios = vec![Some(1.0)];
        for t in &tables[1..] {
            match t.iter().find(|(l, _)| l == label) {
                Some((_, ms)) => {
                    let ratio = (*base > 0.0).then(|| ms / base);
                    let shown = ratio.map_or("-".into(), |r| format!("{r:.2}"));
                    write!(out, " {ms:>10.2} {shown:>7}").unwrap();
                    ratios.push(ratio);
                }
                None => {
                    write!(out, " {:>10} {:>7}", "-", "-").unwrap();
                    ratios.push(None);
                }
            }
        }
        out.push('\n');
        bars.push((label.clone(), ratios));
    }
    Ok((out, svg(&bars, runs.len())))
}

/// Horizontal bars of each run's time over the first run's, a row per configuration.
fn svg(bars: &[(String, Vec<Option<f64>>)], runs: usize) -> String {
    let (label_w, plot_w, bar_h) = (260.0, 420.0, 6.0);
    let row_h = bar_h * runs as f64 + 6.0;
    let h = 50.0 + row_h * bars.len() as f64;
    let max = bars
        .iter()
        .flat_map(|(_, r)| r.iter().flatten())
        .fold(1.0f64, |a, &b| a.max(b));
    let colors = [
        "#4477aa", "#ee6677", "#228833", "#ccbb44", "#66ccee", "#aa3377",
    ];
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{h}\" \
         font-family=\"sans-serif\" font-size=\"10\">\n<rect width=\"100%\" height=\"100%\" \
         fill=\"white\"/>\n<text x=\"8\" y=\"16\" font-size=\"12\">GPU median time over \
         run [1] (1 = the same; the line)</text>\n",
        label_w + plot_w + 20.0
    );
    let x = |v: f64| label_w + v / max * plot_w;
    writeln!(
        s,
        "<line x1=\"{0}\" y1=\"30\" x2=\"{0}\" y2=\"{h}\" stroke=\"#888\"/>",
        x(1.0)
    )
    .unwrap();
    for (i, (label, ratios)) in bars.iter().enumerate() {
        let y0 = 36.0 + i as f64 * row_h;
        let label = label.replace('&', "&amp;").replace('<', "&lt;");
        writeln!(s, "<text x=\"8\" y=\"{}\">{label}</text>", y0 + row_h / 2.0).unwrap();
        for (k, r) in ratios.iter().enumerate() {
            if let Some(r) = r {
                writeln!(
                    s,
                    "<rect x=\"{label_w}\" y=\"{}\" width=\"{:.1}\" height=\"{bar_h}\" fill=\"{}\"/>",
                    y0 + k as f64 * bar_h,
                    x(*r) - label_w,
                    colors[k % colors.len()]
                )
                .unwrap();
            }
        }
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(rows: &[(&str, f64)]) -> Value {
        let rows: Vec<Value> = rows
            .iter()
            .map(|(l, ms)| json!({"label": l, "gpu_median_ms": ms}))
            .collect();
        json!({"machine": {"device": "d"}, "rows": rows})
    }

    #[test]
    fn compare_sets_runs_side_by_side() {
        let a = run(&[
            ("thesis 1280x720 tess", 100.0),
            ("thesis 1280x720 raster", 20.0),
        ]);
        let b = run(&[("thesis 1280x720 tess", 50.0)]);
        let (table, svg) = compare(&[("a.json".into(), a), ("b.json".into(), b)]).unwrap();
        let tess = table
            .lines()
            .find(|l| l.starts_with("thesis 1280x720 tess"))
            .unwrap();
        assert!(tess.contains("100.00") && tess.contains("50.00") && tess.contains("0.50"));
        let raster = table.lines().find(|l| l.contains("raster")).unwrap();
        assert!(raster.trim_end().ends_with('-'), "{raster}");
        assert_eq!(svg.matches("<rect x=").count(), 3);
        assert!(compare(&[("x".into(), json!({}))])
            .unwrap_err()
            .contains("x: not a"));
    }

    #[test]
    fn the_suite_covers_every_groom_size_and_technique() {
        let grooms: Vec<(usize, &str)> = GROOMS.iter().copied().enumerate().collect();
        let c = configs(&grooms, &Technique::ALL);
        assert_eq!(c.len(), 4 * 2 * Technique::ALL.len());
        let thesis = &c[0].settings;
        assert_eq!(
            (thesis.strands.count, thesis.strands.segments),
            (Some(12_500), 30)
        );
        let big = c
            .iter()
            .find(|c| c.label.starts_with("100k 1920x1080"))
            .unwrap();
        assert_eq!(
            (big.settings.width, big.settings.strands.count),
            (1920, Some(100_000))
        );
    }
}
