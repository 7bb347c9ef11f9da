//! Turns the bench command line (techniques, a sweep, presets) into configurations.

use super::BenchConfig;
use crate::render::{RenderSettings, ShadingModel, ShadowMode, Technique};

/// What is swept, parsed from `--sweep NAME=V1,V2,...`.
#[derive(Debug, Clone, PartialEq)]
pub enum Sweep {
    /// Follow strands (tess); for brute force on the built-in scene, the groom's strand count.
    Strands(Vec<u32>),
    Segments(Vec<u32>),
    Technique(Vec<Technique>),
    Resolution(Vec<(u32, u32)>),
    Shadows(Vec<ShadowMode>),
    Shading(Vec<ShadingModel>),
    /// Distance LOD off or on (tess).
    Lod(Vec<bool>),
}

impl Sweep {
    pub fn parse(spec: &str) -> Result<Sweep, String> {
        let (name, values) = spec
            .split_once('=')
            .ok_or_else(|| format!("--sweep `{spec}`: expected NAME=V1,V2,..."))?;
        let list: Vec<&str> = values
            .split(',')
            .map(str::trim)
            .filter(|v| !v.is_empty())
            .collect();
        if list.is_empty() {
            return Err(format!("--sweep `{spec}`: no values"));
        }
        let numbers = || -> Result<Vec<u32>, String> {
            list.iter()
                .map(|v| {
                    v.parse::<u32>()
                        .ok()
                        .filter(|&n| n > 0)
                        .ok_or_else(|| format!("--sweep {name}: `{v}` is not a positive integer"))
                })
                .collect()
        };
        match name {
            "strands" => Ok(Sweep::Strands(numbers()?)),
            "segments" => Ok(Sweep::Segments(numbers()?)),
            "technique" => Ok(Sweep::Technique(
                list.iter().map(|v| v.parse()).collect::<Result<_, _>>()?,
            )),
            "shadows" => Ok(Sweep::Shadows(
                list.iter().map(|v| v.parse()).collect::<Result<_, _>>()?,
            )),
            "lod" => Ok(Sweep::Lod(
                list.iter()
                    .map(|v| match *v {
                        "off" => Ok(false),
                        "on" => Ok(true),
                        _ => Err(format!("--sweep lod: `{v}` is not on or off")),
                    })
                    .collect::<Result<_, _>>()?,
            )),
            "shading" => Ok(Sweep::Shading(
                list.iter().map(|v| v.parse()).collect::<Result<_, _>>()?,
            )),
            "resolution" => Ok(Sweep::Resolution(
                list.iter()
                    .map(|v| {
                        let (w, h) = v
                            .split_once('x')
                            .ok_or_else(|| format!("--sweep resolution: `{v}` is not WxH"))?;
                        match (w.parse::<u32>(), h.parse::<u32>()) {
                            (Ok(w), Ok(h))
                                if (1..=16384).contains(&w) && (1..=16384).contains(&h) =>
                            {
                                Ok((w, h))
                            }
                            _ => Err(format!(
                                "--sweep resolution: `{v}` is not WxH with sides in 1..=16384"
                            )),
                        }
                    })
                    .collect::<Result<_, _>>()?,
            )),
            _ => Err(format!(
                "--sweep: unknown variable `{name}` (strands, segments, technique, resolution, shadows, \
                 shading or lod)"
            )),
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Sweep::Strands(_) => "strands",
            Sweep::Segments(_) => "segments",
            Sweep::Technique(_) => "technique",
            Sweep::Resolution(_) => "resolution",
            Sweep::Shadows(_) => "shadows",
            Sweep::Shading(_) => "shading",
            Sweep::Lod(_) => "lod",
        }
    }
}

/// The configurations of a run: every technique at every swept value (or once, unswept).
/// `scene_for_strands(n)` returns the scene index to use for a brute-force configuration
/// sweeping the groom to `n` strands (or 0 to keep the base scene).
pub fn plan(
    base: &RenderSettings,
    techniques: &[Technique],
    sweep: Option<&Sweep>,
    scene_for_strands: &mut dyn FnMut(u32) -> usize,
) -> Vec<BenchConfig> {
    let mut out = Vec::new();
    let config =
        |label: String, variable: &str, value: String, settings: RenderSettings, scene: usize| {
            BenchConfig {
                label,
                variable: variable.into(),
                value,
                settings,
                scene,
            }
        };
    match sweep {
        None => {
            for &t in techniques {
                out.push(config(
                    t.to_string(),
                    "technique",
                    t.to_string(),
                    RenderSettings {
                        technique: t,
                        ..base.clone()
                    },
                    0,
                ));
            }
        }
        Some(Sweep::Technique(list)) => {
            for &t in list {
                out.push(config(
                    t.to_string(),
                    "technique",
                    t.to_string(),
                    RenderSettings {
                        technique: t,
                        ..base.clone()
                    },
                    0,
                ));
            }
        }
        Some(s @ Sweep::Strands(values)) | Some(s @ Sweep::Segments(values)) => {
            for &v in values {
                for &t in techniques {
                    let mut settings = RenderSettings {
                        technique: t,
                        ..base.clone()
                    };
                    let mut scene = 0;
                    match s {
                        Sweep::Strands(_) => {
                            settings.tess.strands = v;
                            if matches!(t, Technique::Brute | Technique::BrutePerStrand) {
                                scene = scene_for_strands(v);
                            }
                        }
                        _ => settings.tess.segments = v,
                    }
                    out.push(config(
                        format!("{t} {}={v}", s.name()),
                        s.name(),
                        v.to_string(),
                        settings,
                        scene,
                    ));
                }
            }
        }
        Some(Sweep::Shadows(modes)) => {
            for &m in modes {
                for &t in techniques {
                    let mut settings = RenderSettings {
                        technique: t,
                        ..base.clone()
                    };
                    settings.shadows.mode = m;
                    out.push(config(
                        format!("{t} shadows={m}"),
                        "shadows",
                        m.to_string(),
                        settings,
                        0,
                    ));
                }
            }
        }
        Some(Sweep::Shading(models)) => {
            for &m in models {
                for &t in techniques {
                    let mut settings = RenderSettings {
                        technique: t,
                        shading: m,
                        ..base.clone()
                    };
                    settings.hair_light_gain = m.default_light_gain();
                    out.push(config(
                        format!("{t} shading={m}"),
                        "shading",
                        m.to_string(),
                        settings,
                        0,
                    ));
                }
            }
        }
        Some(Sweep::Lod(values)) => {
            for &on in values {
                for &t in techniques {
                    let mut settings = RenderSettings {
                        technique: t,
                        ..base.clone()
                    };
                    settings.tess.lod.enabled = on;
                    let v = if on { "on" } else { "off" };
                    out.push(config(
                        format!("{t} lod={v}"),
                        "lod",
                        v.to_string(),
                        settings,
                        0,
                    ));
                }
            }
        }
        Some(Sweep::Resolution(values)) => {
            for &(w, h) in values {
                for &t in techniques {
                    let settings = RenderSettings {
                        technique: t,
                        width: w,
                        height: h,
                        ..base.clone()
                    };
                    out.push(config(
                        format!("{t} {w}x{h}"),
                        "resolution",
                        format!("{w}x{h}"),
                        settings,
                        0,
                    ));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweeps_parse_and_reject_garbage() {
        assert_eq!(
            Sweep::parse("strands=1000,5000").unwrap(),
            Sweep::Strands(vec![1000, 5000])
        );
        assert_eq!(
            Sweep::parse("resolution=640x360").unwrap(),
            Sweep::Resolution(vec![(640, 360)])
        );
        assert_eq!(
            Sweep::parse("technique=brute,tess").unwrap(),
            Sweep::Technique(vec![Technique::Brute, Technique::Tess])
        );
        assert_eq!(
            Sweep::parse("shadows=none,dom").unwrap(),
            Sweep::Shadows(vec![ShadowMode::None, ShadowMode::Dom])
        );
        assert_eq!(
            Sweep::parse("shading=marschner").unwrap(),
            Sweep::Shading(vec![ShadingModel::Marschner])
        );
        for bad in [
            "strands",
            "strands=",
            "strands=-1",
            "segments=0",
            "resolution=640",
            "technique=magic",
            "fps=1",
            "shadows=soft",
            "lod=maybe",
        ] {
            assert!(Sweep::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn plan_crosses_techniques_and_values() {
        let base = RenderSettings::default();
        let mut scenes = 0;
        let configs = plan(
            &base,
            &[Technique::Brute, Technique::Tess],
            Some(&Sweep::Strands(vec![100, 200])),
            &mut |_| {
                scenes += 1;
                scenes
            },
        );
        assert_eq!(configs.len(), 4);
        assert_eq!(configs[1].settings.tess.strands, 100);
        assert_eq!(
            (configs[0].scene, configs[2].scene, configs[1].scene),
            (1, 2, 0)
        );
    }
}
