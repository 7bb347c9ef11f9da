//! Benchmark output: a table on stdout, CSV and JSON files, and an SVG plot of median GPU frame
//! time against the swept variable, one line per technique.

use super::{ConfigResult, Summary};
use crate::gpu::DeviceInfo;
use crate::render::Mark;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A finished run, ready to print and write.
pub struct Report<'a> {
    /// The device measured.
    pub device: &'a DeviceInfo,
    /// Every configuration's result, in the plan's order.
    pub results: &'a [ConfigResult],
    /// The command line, recorded in the JSON.
    pub command: String,
    /// Measured frames per configuration.
    pub frames: usize,
    /// Unmeasured frames first, per configuration.
    pub warmup: usize,
    /// Whether the configurations were measured frame by frame in turn.
    pub interleaved: bool,
}

fn gpu(r: &ConfigResult) -> Summary {
    Summary::of(&r.frames.iter().map(|f| f.gpu_ms).collect::<Vec<_>>()).unwrap_or(Summary {
        median: 0.0,
        p95: 0.0,
        p99: 0.0,
        min: 0.0,
        max: 0.0,
    })
}

fn cpu(r: &ConfigResult) -> Summary {
    Summary::of(&r.frames.iter().map(|f| f.cpu_ms).collect::<Vec<_>>()).unwrap_or(Summary {
        median: 0.0,
        p95: 0.0,
        p99: 0.0,
        min: 0.0,
        max: 0.0,
    })
}

fn pass_medians(r: &ConfigResult) -> Vec<f64> {
    (0..Mark::PASSES.len())
        .map(|p| {
            Summary::of(&r.frames.iter().map(|f| f.passes_ms[p]).collect::<Vec<_>>())
                .map_or(0.0, |s| s.median)
        })
        .collect()
}

impl Report<'_> {
    /// The stdout table: one row per configuration, with the ratio to the brute-force
    /// single-draw configuration when there is one.
    pub fn table(&self) -> String {
        self.table_shown(None)
    }

    /// The table of a run presented in a window (`vkhair bench --window`) with `present_mode`:
    /// its header says so, because its CPU times then include presentation.
    pub fn table_windowed(&self, present_mode: &str) -> String {
        self.table_shown(Some(present_mode))
    }

    fn table_shown(&self, present_mode: Option<&str>) -> String {
        // The brute-force single-draw configuration at the same swept value, if measured.
        let brute = |value: &str| {
            self.results
                .iter()
                .find(|r| {
                    r.config.settings.technique == crate::render::Technique::Brute
                        && (r.config.variable == "technique" || r.config.value == value)
                })
                .map(|r| gpu(r).median)
        };
        let mut out = String::new();
        writeln!(
            out,
            "device: {} ({}), Vulkan {}",
            self.device.name, self.device.driver_info, self.device.api_version
        )
        .unwrap();
        if let Some(mode) = present_mode {
            writeln!(out, "in a window, present mode {mode}: cpu includes acquire, blit, present and the wait for the frame").unwrap();
        }
        writeln!(
            out,
            "{:<34} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>9} {:>9} {:>7} {:>9}  light's hair",
            "configuration",
            "gpu med",
            "p95",
            "p99",
            "min",
            "max",
            "cpu med",
            "hair",
            "MiB",
            "x brute",
            "drawn",
        )
        .unwrap();
        for r in self.results {
            let (g, c) = (gpu(r), cpu(r));
            let ratio = brute(&r.config.value)
                .filter(|b| *b > 0.0)
                .map_or("-".to_string(), |b| format!("{:.2}", g.median / b));
            let mib = (r.buffer_bytes + r.image_bytes) as f64 / (1024.0 * 1024.0);
            writeln!(
                out,
                "{:<34} {:>9.2} {:>9.2} {:>9.2} {:>9.2} {:>9.2} {:>8.2} {:>9.2} {:>9.1} {:>7} {:>9}  {}",
                r.config.label,
                g.median,
                g.p95,
                g.p99,
                g.min,
                g.max,
                c.median,
                pass_medians(r)[Mark::Hair as usize - 1],
                mib,
                ratio,
                r.strands_drawn,
                r.light_hair.unwrap_or("-")
            )
            .unwrap();
        }
        out.push_str("(milliseconds; gpu = timestamps from the first to the last pass; hair = hair pass median; drawn = strands the main pass draws; light's hair = what draws it)\n");
        out
    }

    /// One row per configuration: settings, GPU and CPU time statistics, per-pass medians,
    /// the last frame's pipeline statistics and memory.
    pub fn csv(&self) -> String {
        let mut out = String::from("label,technique,light_hair,variable,value,width,height,groom_strands,strands_drawn,segments,gpu_median_ms,gpu_p95_ms,gpu_p99_ms,gpu_min_ms,gpu_max_ms,cpu_median_ms");
        for p in Mark::PASSES {
            write!(out, ",{p}_median_ms").unwrap();
        }
        out.push_str(",input_vertices,tess_control_patches,tess_evaluation_invocations,geometry_invocations,geometry_primitives,clipping_invocations,clipping_primitives,fragment_invocations,buffer_bytes,image_bytes,uploaded_bytes_per_frame,uploaded_bytes_at_setup\n");
        for r in self.results {
            let s = &r.config.settings;
            let (g, c) = (gpu(r), cpu(r));
            write!(
                out,
                "{},{},{},{},{},{},{},{},{},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4}",
                csv_field(&r.config.label),
                s.technique,
                r.light_hair.unwrap_or(""),
                csv_field(&r.config.variable),
                csv_field(&r.config.value),
                s.width,
                s.height,
                r.groom_strands,
                r.strands_drawn,
                s.strands.segments,
                g.median,
                g.p95,
                g.p99,
                g.min,
                g.max,
                c.median
            )
            .unwrap();
            for m in pass_medians(r) {
                write!(out, ",{m:.4}").unwrap();
            }
            let st = r
                .frames
                .last()
                .and_then(|f| f.statistics)
                .unwrap_or_default();
            writeln!(
                out,
                ",{},{},{},{},{},{},{},{},{},{},{:.1},{}",
                st.input_vertices,
                st.tess_control_patches,
                st.tess_evaluation_invocations,
                st.geometry_invocations,
                st.geometry_primitives,
                st.clipping_invocations,
                st.clipping_primitives,
                st.fragment_invocations,
                r.buffer_bytes,
                r.image_bytes,
                r.uploaded_per_frame,
                r.uploaded_at_setup
            )
            .unwrap();
        }
        out
    }

    /// Every setting and measured frame, with the device and the command line.
    pub fn json(&self) -> Value {
        self.json_shown(None)
    }

    /// `present_mode`: the frames were presented in a window with it (`None`: offscreen).
    fn json_shown(&self, present_mode: Option<&str>) -> Value {
        let results: Vec<Value> = self
            .results
            .iter()
            .map(|r| {
                let s = &r.config.settings;
                let summary = |x: Summary| json!({"median": x.median, "p95": x.p95, "p99": x.p99, "min": x.min, "max": x.max});
                let frames: Vec<Value> = r
                    .frames
                    .iter()
                    .map(|f| {
                        let st = f.statistics.map(|st| {
                            json!({
                                "input_vertices": st.input_vertices, "input_primitives": st.input_primitives,
                                "vertex_invocations": st.vertex_invocations,
                                "tess_control_patches": st.tess_control_patches,
                                "tess_evaluation_invocations": st.tess_evaluation_invocations,
                                "geometry_invocations": st.geometry_invocations, "geometry_primitives": st.geometry_primitives,
                                "clipping_invocations": st.clipping_invocations, "clipping_primitives": st.clipping_primitives,
                                "fragment_invocations": st.fragment_invocations,
                            })
                        });
                        let passes: serde_json::Map<String, Value> = Mark::PASSES.iter().zip(f.passes_ms).map(|(n, v)| (n.to_string(), json!(v))).collect();
                        json!({"cpu_ms": f.cpu_ms, "gpu_ms": f.gpu_ms, "passes_ms": passes, "statistics": st})
                    })
                    .collect();
                json!({
                    "label": r.config.label, "variable": r.config.variable, "value": r.config.value,
                    "settings": {
                        "technique": s.technique.to_string(), "width": s.width, "height": s.height, "time": s.time,
                        "samples": s.samples, "transparency": s.transparency.to_string(), "guides": s.guides.to_string(), "strands": s.strands.count, "segments": s.strands.segments,
                        "interpolation": s.strands.interpolation.to_string(), "mix_fraction": s.strands.mix_fraction,
                        "follow_radius": s.strands.follow.radius, "tip_spread": s.strands.follow.tip_spread,
                        "length_jitter": s.strands.follow.length_jitter,
                        "ribbon_width_scale": s.strands.ribbon.width_scale, "ribbon_taper": s.strands.ribbon.taper,
                        "lod": s.strands.lod.enabled, "lod_full_detail_distance": s.strands.lod.full_detail_distance,
                        "lod_min_fraction": s.strands.lod.min_fraction, "frustum_culling": s.strands.lod.cull,
                        "camera_distance": s.camera_distance,
                        "shading": s.shading.to_string(), "shading_rate": s.shading_rate.to_string(), "hair_light_gain": s.hair_light_gain,
                        "hair_color": s.hair_color.map(|c| c.to_array()),
                        "shadows": s.shadows.mode.to_string(), "shadow_map_size": s.shadows.size,
                        "pcf_radius": s.shadows.pcf_radius, "shadow_bias": s.shadows.bias,
                        "shadow_strands": s.shadows.strands, "shadow_segments": s.shadows.segments,
                        "wireframe": s.wireframe,
                    },
                    "groom_strands": r.groom_strands, "strands_drawn": r.strands_drawn,
                    "light_hair": r.light_hair,
                    "gpu_ms": summary(gpu(r)), "cpu_ms": summary(cpu(r)),
                    "memory": {"buffer_bytes": r.buffer_bytes, "image_bytes": r.image_bytes},
                    "uploaded_bytes_per_frame": r.uploaded_per_frame, "uploaded_bytes_at_setup": r.uploaded_at_setup,
                    "frames": frames,
                })
            })
            .collect();
        json!({
            "vkhair_version": env!("CARGO_PKG_VERSION"),
            "command": self.command,
            "device": {
                "name": self.device.name, "type": self.device.device_type, "vulkan": self.device.api_version,
                "driver": self.device.driver_name, "driver_info": self.device.driver_info,
                "timestamp_period_ns": self.device.timestamp_period_ns,
            },
            "frames": self.frames, "warmup": self.warmup, "interleaved": self.interleaved,
            "window": present_mode.is_some(), "present_mode": present_mode,
            "results": results,
        })
    }

    /// An SVG line plot of median GPU time (ms) over the swept values, one line per technique.
    pub fn svg(&self) -> String {
        let (w, h, margin) = (720.0, 420.0, 60.0);
        let values: Vec<String> = self.results.iter().fold(Vec::new(), |mut acc, r| {
            if !acc.contains(&r.config.value) {
                acc.push(r.config.value.clone());
            }
            acc
        });
        let numeric: Option<Vec<f64>> = values
            .iter()
            .map(|v| v.split('x').next().and_then(|x| x.parse().ok()))
            .collect();
        let xs: Vec<f64> = numeric
            .clone()
            .unwrap_or_else(|| (0..values.len()).map(|i| i as f64).collect());
        let (x0, x1) = xs
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        let y1 = self
            .results
            .iter()
            .map(|r| gpu(r).median)
            .fold(0.0, f64::max)
            .max(1e-3)
            * 1.1;
        let px =
            |x: f64| margin + if x1 > x0 { (x - x0) / (x1 - x0) } else { 0.5 } * (w - 2.0 * margin);
        let py = |y: f64| h - margin - y / y1 * (h - 2.0 * margin);
        let mut svg = format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
        let variable = self
            .results
            .first()
            .map_or("", |r| r.config.variable.as_str());
        writeln!(
            svg,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            w / 2.0,
            h - 15.0,
            xml(variable)
        )
        .unwrap();
        writeln!(svg, "<text x=\"15\" y=\"{}\" transform=\"rotate(-90 15 {})\" text-anchor=\"middle\">median GPU frame time (ms), {}</text>", h / 2.0, h / 2.0, xml(&self.device.name)).unwrap();
        writeln!(svg, "<line x1=\"{margin}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/><line x1=\"{margin}\" y1=\"{margin}\" x2=\"{margin}\" y2=\"{}\" stroke=\"black\"/>", h - margin, w - margin, h - margin, h - margin).unwrap();
        for k in 0..=4 {
            let y = y1 * k as f64 / 4.0;
            writeln!(
                svg,
                "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{y:.1}</text>",
                margin - 5.0,
                py(y) + 4.0
            )
            .unwrap();
        }
        for (v, &x) in values.iter().zip(&xs) {
            writeln!(
                svg,
                "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
                px(x),
                h - margin + 16.0,
                xml(v)
            )
            .unwrap();
        }
        let colors = [
            "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
        ];
        let techniques: Vec<String> = self.results.iter().fold(Vec::new(), |mut acc, r| {
            let t = r.config.settings.technique.to_string();
            if !acc.contains(&t) {
                acc.push(t);
            }
            acc
        });
        for (ti, t) in techniques.iter().enumerate() {
            let color = colors[ti % colors.len()];
            let points: Vec<String> = self
                .results
                .iter()
                .filter(|r| &r.config.settings.technique.to_string() == t)
                .filter_map(|r| {
                    values
                        .iter()
                        .position(|v| v == &r.config.value)
                        .map(|i| format!("{:.1},{:.1}", px(xs[i]), py(gpu(r).median)))
                })
                .collect();
            writeln!(
                svg,
                "<polyline fill=\"none\" stroke=\"{color}\" stroke-width=\"2\" points=\"{}\"/>",
                points.join(" ")
            )
            .unwrap();
            for p in &points {
                let (x, y) = p.split_once(',').unwrap();
                writeln!(
                    svg,
                    "<circle cx=\"{x}\" cy=\"{y}\" r=\"3\" fill=\"{color}\"/>"
                )
                .unwrap();
            }
            writeln!(
                svg,
                "<text x=\"{}\" y=\"{}\" fill=\"{color}\">{}</text>",
                w - margin - 110.0,
                margin + 16.0 * ti as f64,
                xml(t)
            )
            .unwrap();
        }
        svg.push_str("</svg>\n");
        svg
    }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Writes `bench.csv`, `bench.json` and `bench.svg` into `dir`; returns their paths.
pub fn write_reports(report: &Report, dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    write_files(report, dir, None)
}

impl Report<'_> {
    /// As [`write_reports`], for a run presented in a window with `present_mode`: bench.json
    /// records `"window": true` and the mode.
    pub fn write_windowed(&self, dir: &Path, present_mode: &str) -> std::io::Result<Vec<PathBuf>> {
        write_files(self, dir, Some(present_mode))
    }
}

fn write_files(
    report: &Report,
    dir: &Path,
    present_mode: Option<&str>,
) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let json = report.json_shown(present_mode);
    let files = [
        ("bench.csv", report.csv()),
        (
            "bench.json",
            serde_json::to_string_pretty(&json).unwrap_or_default() + "\n",
        ),
        ("bench.svg", report.svg()),
    ];
    let mut out = Vec::new();
    for (name, content) in files {
        let p = dir.join(name);
        std::fs::write(&p, content)?;
        out.push(p);
    }
    Ok(out)
}
