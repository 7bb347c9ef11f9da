//! Turns the bench command line (techniques, a sweep, presets) into configurations.

use super::BenchConfig;
use crate::render::{RenderSettings, ShadingModel, ShadowMode, Technique, Transparency};

/// What is swept, parsed from `--sweep NAME=V1,V2,...`.
#[derive(Debug, Clone, PartialEq)]
pub enum Sweep {
    /// Follow strands (tess); for brute force on the built-in scene, the groom's strand count.
    Strands(Vec<u32>),
    /// Segments per follow strand.
    Segments(Vec<u32>),
    /// Techniques (`technique=brute,tess`).
    Technique(Vec<Technique>),
    /// Frame sizes, `WxH` each.
    Resolution(Vec<(u32, u32)>),
    /// Shadow modes.
    Shadows(Vec<ShadowMode>),
    /// Shading models.
    Shading(Vec<ShadingModel>),
    /// Distance LOD off or on (tess).
    Lod(Vec<bool>),
    /// Follow strands and segments together (`detail=12500x30,100000x16`): how cost grows
    /// with the generated geometry.
    Detail(Vec<(u32, u32)>),
    /// Transparency modes (`transparency=opaque,wboit,kbuffer`); each at its own sample count
    /// (the coverage modes draw one sample whatever `--msaa` says; the MiB column includes the
    /// k-buffer's lists).
    Transparency(Vec<Transparency>),
}

impl Sweep {
    /// Parses `NAME=V1,V2,...`; an unknown name or value is an error naming it.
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
        // `AxB` pairs of positive integers up to `max_a` and `max_b`.
        let pairs = |what: &str, max_a: u32, max_b: u32| -> Result<Vec<(u32, u32)>, String> {
            list.iter()
                .map(|v| {
                    let (a, b) = v
                        .split_once('x')
                        .ok_or_else(|| format!("--sweep {name}: `{v}` is not {what}"))?;
                    match (a.parse::<u32>(), b.parse::<u32>()) {
                        (Ok(a), Ok(b)) if (1..=max_a).contains(&a) && (1..=max_b).contains(&b) => {
                            Ok((a, b))
                        }
                        _ => Err(format!(
                            "--sweep {name}: `{v}` is not {what} with values in 1..={max_a} and 1..={max_b}"
                        )),
                    }
                })
                .collect()
        };
        // Values of a choice, by their command-line names.
        fn choices<T: clap::ValueEnum>(name: &str, list: &[&str]) -> Result<Vec<T>, String> {
            list.iter()
                .map(|v| {
                    T::from_str(v, false).map_err(|_| {
                        let names: Vec<String> = T::value_variants()
                            .iter()
                            .filter_map(|t| t.to_possible_value())
                            .map(|p| p.get_name().to_string())
                            .collect();
                        format!(
                            "--sweep {name}: unknown value `{v}` (expected one of: {})",
                            names.join(", ")
                        )
                    })
                })
                .collect()
        }
        match name {
            "strands" => Ok(Sweep::Strands(numbers()?)),
            "detail" => Ok(Sweep::Detail(pairs(
                "STRANDSxSEGMENTS",
                64 * 1024 * 1024,
                4096,
            )?)),
            "segments" => Ok(Sweep::Segments(numbers()?)),
            "technique" => Ok(Sweep::Technique(choices(name, &list)?)),
            "shadows" => Ok(Sweep::Shadows(choices(name, &list)?)),
            "lod" => Ok(Sweep::Lod(
                list.iter()
                    .map(|v| match *v {
                        "off" => Ok(false),
                        "on" => Ok(true),
                        _ => Err(format!("--sweep lod: `{v}` is not on or off")),
                    })
                    .collect::<Result<_, _>>()?,
            )),
            "shading" => Ok(Sweep::Shading(choices(name, &list)?)),
            "resolution" => Ok(Sweep::Resolution(pairs("WxH", 16384, 16384)?)),
            "transparency" => Ok(Sweep::Transparency(choices(name, &list)?)),
            _ => Err(format!(
                "--sweep: unknown variable `{name}` (strands, segments, detail, technique, \
                 resolution, shadows, shading, lod or transparency)"
            )),
        }
    }

    /// The sweep's variable name, as `--sweep` spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Sweep::Strands(_) => "strands",
            Sweep::Segments(_) => "segments",
            Sweep::Technique(_) => "technique",
            Sweep::Resolution(_) => "resolution",
            Sweep::Shadows(_) => "shadows",
            Sweep::Shading(_) => "shading",
            Sweep::Lod(_) => "lod",
            Sweep::Detail(_) => "detail",
            Sweep::Transparency(_) => "transparency",
        }
    }
}

/// How one swept value changes the base settings.
type Apply = Box<dyn Fn(&mut RenderSettings)>;

/// Each value of a sweep as its label and the change it makes.
fn each<T: Copy + 'static>(
    values: &[T],
    label: impl Fn(T) -> String,
    apply: fn(&mut RenderSettings, T),
) -> Vec<(String, Apply)> {
    values
        .iter()
        .map(|&v| {
            (
                label(v),
                Box::new(move |s: &mut RenderSettings| apply(s, v)) as Apply,
            )
        })
        .collect()
}

/// The values of a sweep (none for a technique sweep: the techniques are the values).
fn points(sweep: &Sweep) -> Vec<(String, Apply)> {
    match sweep {
        Sweep::Technique(_) => Vec::new(),
        Sweep::Strands(v) => each(v, |n| n.to_string(), |s, n| s.strands.count = Some(n)),
        Sweep::Segments(v) => each(v, |n| n.to_string(), |s, n| s.strands.segments = n),
        Sweep::Resolution(v) => each(
            v,
            |(w, h)| format!("{w}x{h}"),
            |s, (w, h)| (s.width, s.height) = (w, h),
        ),
        Sweep::Shadows(v) => each(v, |m| m.to_string(), |s, m| s.shadows.mode = m),
        Sweep::Shading(v) => each(
            v,
            |m| m.to_string(),
            |s, m| {
                s.shading = m;
                s.hair_light_gain = m.default_light_gain();
            },
        ),
        Sweep::Lod(v) => each(
            v,
            |on| if on { "on" } else { "off" }.to_string(),
            |s, on| s.strands.lod.enabled = on,
        ),
        Sweep::Detail(v) => each(
            v,
            |(n, k)| format!("{n}x{k}"),
            |s, (n, k)| (s.strands.count, s.strands.segments) = (Some(n), k),
        ),
        Sweep::Transparency(v) => each(v, |t| t.to_string(), |s, t| s.transparency = t),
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
    let with = |t: Technique| RenderSettings {
        technique: t,
        ..base.clone()
    };
    let (techniques, values) = match sweep {
        None => (techniques.to_vec(), Vec::new()),
        Some(Sweep::Technique(list)) => (list.clone(), Vec::new()),
        Some(s) => (techniques.to_vec(), points(s)),
    };
    if values.is_empty() {
        let config = |t: Technique| BenchConfig {
            label: t.to_string(),
            variable: "technique".into(),
            value: t.to_string(),
            settings: with(t),
            scene: 0,
        };
        return techniques.into_iter().map(config).collect();
    }
    let variable = sweep.map_or("technique", Sweep::name);
    let mut out = Vec::new();
    for (i, (value, apply)) in values.iter().enumerate() {
        for &t in &techniques {
            let mut settings = with(t);
            apply(&mut settings);
            // Brute force draws the groom itself: a strand sweep regenerates it.
            let scene = match sweep {
                Some(Sweep::Strands(n))
                    if matches!(t, Technique::Brute | Technique::BrutePerStrand) =>
                {
                    scene_for_strands(n[i])
                }
                _ => 0,
            };
            out.push(BenchConfig {
                label: format!("{t} {variable}={value}"),
                variable: variable.into(),
                value: value.clone(),
                settings,
                scene,
            });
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
        assert_eq!(
            Sweep::parse("transparency=opaque,wboit,kbuffer").unwrap(),
            Sweep::Transparency(Transparency::ALL.to_vec())
        );
        for bad in [
            "transparency=glass",
            "strands",
            "strands=",
            "strands=-1",
            "segments=0",
            "resolution=640",
            "technique=magic",
            "fps=1",
            "shadows=soft",
            "lod=maybe",
            "detail=100000",
            "detail=0x16",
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
        assert_eq!(configs[1].settings.strands.count, Some(100));
        assert_eq!(
            (configs[0].scene, configs[2].scene, configs[1].scene),
            (1, 2, 0)
        );
    }

    #[test]
    fn every_sweep_changes_its_setting() {
        let base = RenderSettings::default();
        let one = |spec: &str| {
            let sweep = Sweep::parse(spec).unwrap();
            let c = plan(&base, &[Technique::Tess], Some(&sweep), &mut |_| 0);
            assert_eq!(c.len(), 1);
            assert_eq!(c[0].label, format!("tess {spec}"));
            c[0].settings.clone()
        };
        assert_eq!(one("segments=8").strands.segments, 8);
        assert_eq!(
            (
                one("resolution=320x200").width,
                one("resolution=320x200").height
            ),
            (320, 200)
        );
        assert_eq!(one("shadows=vsm").shadows.mode, ShadowMode::Vsm);
        let m = one("shading=marschner");
        assert_eq!(
            (m.shading, m.hair_light_gain),
            (
                ShadingModel::Marschner,
                ShadingModel::Marschner.default_light_gain()
            )
        );
        assert!(one("lod=on").strands.lod.enabled);
        assert_eq!(one("transparency=wboit").transparency, Transparency::Wboit);
        assert_eq!(
            one("transparency=kbuffer").transparency,
            Transparency::KBuffer
        );
        let d = one("detail=100000x16");
        assert_eq!((d.strands.count, d.strands.segments), (Some(100_000), 16));
        let t = plan(
            &base,
            &[],
            Some(&Sweep::parse("technique=guides,brute").unwrap()),
            &mut |_| 0,
        );
        assert_eq!(
            t.iter().map(|c| c.settings.technique).collect::<Vec<_>>(),
            [Technique::Guides, Technique::Brute]
        );
    }
}
