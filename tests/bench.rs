//! The benchmark's mechanics (never its speed): counts match the scene, timestamps are
//! monotonic, and the CSV, JSON and SVG outputs are well formed.

mod common;

use vkhair::scene::GuideSource;

use common::*;
use vkhair::bench::{self, BenchOptions, Report, Sweep};
use vkhair::hair::generate::HairStyle;
use vkhair::render::tess::budget::max_tes_vertices;
use vkhair::render::tess::layout::{tess_tables, PatchOutput};
use vkhair::render::{RenderSettings, ShadowMode, ShadowSettings, StrandSettings, Technique};

#[test]
fn bench_counts_timestamps_and_reports() {
    let ctx = context();
    let scene = small_scene(HairStyle::Straight, 600, 8);
    let base = RenderSettings {
        width: 96,
        height: 64,
        guides: GuideSource::Auto(Some(40)),
        strands: StrandSettings {
            count: Some(900),
            segments: 14,
            ..StrandSettings::default()
        },
        shadows: ShadowSettings {
            mode: ShadowMode::None,
            ..ShadowSettings::default()
        },
        ..RenderSettings::default()
    };
    let sweep = Sweep::parse("segments=7,14").unwrap();
    let configs = bench::plan(&base, &Technique::ALL, Some(&sweep), &mut |_| 0);
    assert_eq!(configs.len(), 2 * Technique::ALL.len());
    let options = BenchOptions {
        frames: 3,
        warmup: 1,
        interleave: true,
    };
    let mut calls = 0;
    let results = bench::run(
        &ctx,
        std::slice::from_ref(&scene),
        &configs,
        &options,
        &mut |_, _| calls += 1,
    )
    .unwrap();
    assert_eq!(calls, configs.len() * 4);

    let guides = scene.guides(40).unwrap();
    for r in &results {
        assert_eq!(r.frames.len(), 3);
        for f in &r.frames {
            // Marks are written in order: every pass is non-negative and within the frame.
            let sum: f64 = f.passes_ms.iter().sum();
            assert!(
                f.passes_ms
                    .iter()
                    .all(|&p| p >= 0.0 && p <= f.gpu_ms + 1e-6),
                "{:?}",
                f.passes_ms
            );
            assert!((sum - f.gpu_ms).abs() < 1e-3 && f.gpu_ms > 0.0 && f.cpu_ms > 0.0);
        }
        let s = &r.config.settings;
        let Some(stats) = r.frames[0].statistics else {
            continue;
        };
        match s.technique {
            Technique::Tess | Technique::TessLines => {
                // The main pass's patches: shaded ribbons for tess, lines for tess-lines.
                let output = match s.technique {
                    Technique::Tess => PatchOutput::Ribbons,
                    _ => PatchOutput::Lines,
                };
                let tables =
                    tess_tables(&guides, &s.strands, output, max_tes_vertices(&ctx)).unwrap();
                let shape = tables.shape;
                let tes: u64 = tables
                    .each()
                    .iter()
                    .map(|(_, t)| t.tes_vertices_total(&shape))
                    .sum();
                assert_eq!(stats.tess_evaluation_invocations, tes, "{}", r.config.label);
                assert_eq!(
                    stats.tess_control_patches,
                    tables
                        .each()
                        .iter()
                        .map(|(_, t)| t.patches.len() as u64)
                        .sum::<u64>()
                );
                assert_eq!(r.strands_drawn, 900);
            }
            Technique::Brute | Technique::BrutePerStrand => {
                // Every groom point plus the head's indexed vertices enter the pipeline.
                assert!(stats.input_vertices >= scene.groom.point_count() as u64);
                assert_eq!(stats.tess_control_patches, 0);
            }
            Technique::Guides => {
                assert_eq!(stats.tess_control_patches, 0);
                assert!(stats.geometry_invocations > 0);
            }
            Technique::Lines | Technique::Ribbons | Technique::Raster => {
                // Generated in compute (raster also rasterized there): no tessellation, no
                // geometry shader.
                assert_eq!(stats.tess_control_patches, 0);
                assert_eq!(stats.geometry_invocations, 0);
                assert_eq!(r.strands_drawn, 900);
            }
        }
        assert!(r.buffer_bytes > 0 && r.image_bytes > 0);
        // Per frame only the frame uniforms travel to the GPU.
        assert_eq!(
            r.uploaded_per_frame,
            std::mem::size_of::<vkhair::render::FrameUniforms>() as f64
        );
    }

    let report = Report {
        device: ctx.info(),
        results: &results,
        command: "test".into(),
        frames: 3,
        warmup: 1,
        interleaved: true,
    };
    let csv = report.csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), results.len() + 1);
    let columns = lines[0].split(',').count();
    assert!(
        lines.iter().all(|l| l.split(',').count() == columns),
        "ragged CSV:\n{csv}"
    );
    let dir = manifest_dir().join("target/bench-test");
    let files = bench::write_reports(&report, &dir).unwrap();
    assert_eq!(files.len(), 3);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("bench.json")).unwrap()).unwrap();
    assert_eq!(json["results"].as_array().unwrap().len(), results.len());
    assert_eq!(json["device"]["name"].as_str().unwrap(), ctx.info().name);
    assert_eq!(json["results"][0]["frames"].as_array().unwrap().len(), 3);
    assert!(json["results"][0]["settings"]["technique"].is_string());
    let svg = std::fs::read_to_string(dir.join("bench.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<polyline").count(), Technique::ALL.len());
    print!("{}", report.table());
    assert_validation_clean(&ctx);
}

/// `bench --suite` writes one record holding the machine and a row per configuration;
/// `bench compare` of two records prints them side by side and writes the plot.
#[test]
fn the_suite_records_the_machine_and_compare_sets_records_side_by_side() {
    let dir = common::manifest_dir().join("target/bench-suite-test");
    let _ = std::fs::remove_dir_all(&dir);
    let bin = env!("CARGO_BIN_EXE_vkhair");
    let out = std::process::Command::new(bin)
        .args([
            "bench",
            "--suite",
            "--suite-grooms",
            "thesis",
            "--techniques",
            "brute,lines",
        ])
        .args([
            "--frames",
            "1",
            "--warmup",
            "0",
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let path = dir.join("suite.json");
    let record: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    let m = &record["machine"];
    for key in [
        "device",
        "driver_info",
        "vulkan",
        "os",
        "cpu",
        "profile",
        "revision",
    ] {
        assert!(
            m[key].as_str().is_some_and(|s| !s.is_empty()),
            "machine.{key}: {m}"
        );
    }
    let rows = record["rows"].as_array().unwrap();
    let labels: Vec<&str> = rows.iter().map(|r| r["label"].as_str().unwrap()).collect();
    assert_eq!(
        labels,
        [
            "thesis 1280x720 brute",
            "thesis 1280x720 lines",
            "thesis 1920x1080 brute",
            "thesis 1920x1080 lines"
        ]
    );
    assert!(rows
        .iter()
        .all(|r| r["gpu_median_ms"].as_f64().unwrap() > 0.0));
    let plot = dir.join("compare.svg");
    let out = std::process::Command::new(bin)
        .args([
            "bench",
            "compare",
            path.to_str().unwrap(),
            path.to_str().unwrap(),
        ])
        .args(["--plot", plot.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    let row = table
        .lines()
        .find(|l| l.starts_with("thesis 1920x1080 lines"))
        .unwrap();
    assert!(row.trim_end().ends_with("1.00"), "{row}");
    assert!(std::fs::read_to_string(&plot).unwrap().starts_with("<svg"));
}
