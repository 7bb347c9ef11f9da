//! A render-test manifest: TOML with optional `goldens` (a folder, relative to the manifest),
//! a `[defaults]` table and `[[case]]` tables. A case is a `name`, an optional `groom` (the
//! built-in one without it), and any option of `vkhair render` by its long flag name (`head`,
//! `growth-mesh`, `technique`, `shadows`, `width`, …), plus the comparison's own keys
//! (`tolerance-mean`, `tolerance-p99`, `min-block-iou`). Paths are relative to the manifest.
//! Each case's options are parsed by the same clap definitions as the command line's, so a
//! key means there what its flag means, with the same checks.

use clap::FromArgMatches;
use std::path::{Path, PathBuf};
use vkhair::cli::{GroomArgs, RenderOptions};
use vkhair::metrics::image_diff::{Tolerance, GOLDEN_TOLERANCE};
use vkhair::render::RenderSettings;

/// What makes a manifest unusable: one line naming the file, the case and the key.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {what}")]
pub struct ManifestError {
    file: String,
    what: String,
}

/// One case, parsed and checked.
pub struct Case {
    /// The case's name: its golden is `<goldens>/<name>.png`.
    pub name: String,
    /// The groom and its import options (`hair` is the case's `groom`).
    pub groom: GroomArgs,
    /// The settings the case renders with.
    pub settings: RenderSettings,
    /// The comparison's bounds.
    pub tolerance: Tolerance,
    /// The least block IoU of the silhouettes, when the case asks for the check.
    pub min_block_iou: Option<f32>,
    /// The case's options as written (after the defaults), for the report.
    pub options: Vec<(String, String)>,
}

/// A parsed manifest.
pub struct Manifest {
    /// The manifest's path, as given.
    pub path: PathBuf,
    /// Where the goldens are.
    pub goldens: PathBuf,
    /// The cases, in the file's order.
    pub cases: Vec<Case>,
}

/// Keys of a case that are the comparison's, not `vkhair render`'s.
const COMPARISON_KEYS: [&str; 3] = ["tolerance-mean", "tolerance-p99", "min-block-iou"];

/// `vkhair render`'s options that a case takes (the output and the device are the command's).
#[derive(clap::Parser)]
#[command(no_binary_name = true)]
struct CaseArgs {
    #[command(flatten)]
    groom: GroomArgs,
    #[command(flatten)]
    render: RenderOptions,
}

impl Manifest {
    /// Reads and checks `path`: every case's keys, values and files.
    pub fn load(path: &Path) -> Result<Manifest, ManifestError> {
        let error = |what: String| ManifestError {
            file: path.display().to_string(),
            what,
        };
        let bytes = vkhair::geometry::input::read(path).map_err(|e| error(e.to_string()))?;
        let text = String::from_utf8(bytes).map_err(|_| error("not UTF-8 text".into()))?;
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            let line = e
                .span()
                .map(|s| text[..s.start].lines().count().max(1))
                .unwrap_or(1);
            let message: Vec<&str> = e.message().lines().map(str::trim).collect();
            error(format!("line {line}: {}", message.join("; ")))
        })?;
        let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
        let mut goldens = dir.join("golden");
        let mut defaults = toml::Table::new();
        let mut cases = Vec::new();
        for (key, value) in &table {
            match (key.as_str(), value) {
                ("goldens", toml::Value::String(s)) => goldens = dir.join(s),
                ("defaults", toml::Value::Table(t)) => defaults = t.clone(),
                ("case", toml::Value::Array(a)) => cases = a.clone(),
                ("goldens" | "defaults" | "case", _) => {
                    return Err(error(format!(
                        "`{key}` has the wrong type ({})",
                        value.type_str()
                    )))
                }
                _ => {
                    return Err(error(format!(
                        "unknown key `{key}` (a manifest has goldens, [defaults] and [[case]])"
                    )))
                }
            }
        }
        if defaults.contains_key("name") {
            return Err(error("[defaults]: `name` belongs to each case".into()));
        }
        if cases.is_empty() {
            return Err(error("no [[case]]".into()));
        }
        let mut parsed: Vec<Case> = Vec::new();
        for (i, case) in cases.iter().enumerate() {
            let toml::Value::Table(case) = case else {
                return Err(error(format!("case {}: not a table", i + 1)));
            };
            let mut merged = defaults.clone();
            merged.extend(case.iter().map(|(k, v)| (k.clone(), v.clone())));
            let name = match merged.remove("name") {
                Some(toml::Value::String(s)) if valid_name(&s) => s,
                Some(v) => {
                    return Err(error(format!(
                        "case {}: `name` must be letters, digits, `-`, `_` or `.` ({})",
                        i + 1,
                        v
                    )))
                }
                None => return Err(error(format!("case {}: no `name`", i + 1))),
            };
            if parsed.iter().any(|c| c.name == name) {
                return Err(error(format!("case `{name}`: the name is used twice")));
            }
            let case = parse_case(name.clone(), merged, &dir)
                .map_err(|what| error(format!("case `{name}`: {what}")))?;
            parsed.push(case);
        }
        Ok(Manifest {
            path: path.to_path_buf(),
            goldens,
            cases: parsed,
        })
    }

    /// The manifest's name without its extension (the JUnit suite's name).
    pub fn stem(&self) -> String {
        self.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "vkhair".into())
    }

    /// The golden of `case`.
    pub fn golden(&self, case: &Case) -> PathBuf {
        self.goldens.join(format!("{}.png", case.name))
    }
}

/// Golden file names stay plain: no folders, no spaces.
fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

/// One case's keys (the defaults merged in) as `vkhair render`'s arguments, parsed.
fn parse_case(name: String, mut keys: toml::Table, dir: &Path) -> Result<Case, String> {
    let number = |key: &str, keys: &mut toml::Table| -> Result<Option<f64>, String> {
        match keys.remove(key) {
            None => Ok(None),
            Some(toml::Value::Float(f)) if f.is_finite() && f >= 0.0 => Ok(Some(f)),
            Some(toml::Value::Integer(n)) if n >= 0 => Ok(Some(n as f64)),
            Some(v) => Err(format!("`{key}` must be a number ≥ 0 (got {v})")),
        }
    };
    let mean = number(COMPARISON_KEYS[0], &mut keys)?.unwrap_or(GOLDEN_TOLERANCE.mean);
    let p99 = match number(COMPARISON_KEYS[1], &mut keys)? {
        None => GOLDEN_TOLERANCE.p99,
        Some(p) if p <= 255.0 && p.fract() == 0.0 => p as u8,
        Some(p) => {
            return Err(format!(
                "`tolerance-p99` must be a whole number 0..=255 (got {p})"
            ))
        }
    };
    let min_block_iou = match number(COMPARISON_KEYS[2], &mut keys)? {
        Some(v) if v > 1.0 => return Err(format!("`min-block-iou` must be at most 1 (got {v})")),
        v => v.map(|v| v as f32),
    };
    if let Some(v) = keys.remove("groom") {
        keys.insert("hair".into(), v);
    } else if keys.contains_key("hair") {
        return Err("unknown key `hair` (the case's groom is `groom`)".into());
    }
    let command = <CaseArgs as clap::CommandFactory>::command();
    let mut argv: Vec<String> = Vec::new();
    let mut options = Vec::new();
    for (key, value) in &keys {
        let shown = if key == "hair" { "groom" } else { key.as_str() };
        let arg = command
            .get_arguments()
            .find(|a| a.get_long() == Some(key.as_str()) && !a.is_hide_set())
            .ok_or_else(|| {
                format!(
                    "unknown key `{shown}` (keys are `vkhair render`'s long options, `groom`, {})",
                    COMPARISON_KEYS.map(|k| format!("`{k}`")).join(", ")
                )
            })?;
        let is_path = arg.get_value_parser().type_id() == std::any::TypeId::of::<PathBuf>();
        let flag = matches!(arg.get_action(), clap::ArgAction::SetTrue);
        let values: Vec<String> = match value {
            toml::Value::Boolean(b) if flag => {
                if *b {
                    argv.push(format!("--{key}"));
                }
                options.push((shown.to_string(), b.to_string()));
                continue;
            }
            _ if flag => return Err(format!("`{shown}` is true or false (got {value})")),
            toml::Value::Array(items) => items.iter().map(scalar).collect::<Result<_, _>>(),
            v => scalar(v).map(|s| vec![s]),
        }
        .map_err(|what| format!("`{shown}`: {what}"))?;
        let values: Vec<String> = if is_path {
            values
                .into_iter()
                .map(|v| {
                    let p = dir.join(&v);
                    if p.exists() {
                        Ok(p.display().to_string())
                    } else {
                        Err(format!("`{shown}`: {} does not exist", p.display()))
                    }
                })
                .collect::<Result<_, _>>()?
        } else {
            values
        };
        options.push((shown.to_string(), values.join(" ")));
        // `--key=value`, so that a negative number is a value, not a flag.
        match values.as_slice() {
            [one] => argv.push(format!("--{key}={one}")),
            _ => {
                argv.push(format!("--{key}"));
                argv.extend(values);
            }
        }
    }
    let matches = command
        .try_get_matches_from(&argv)
        .map_err(|e| clap_line(&e))?;
    let args = CaseArgs::from_arg_matches(&matches).map_err(|e| clap_line(&e))?;
    let settings = args.render.settings()?;
    settings.validate().map_err(|e| e.to_string())?;
    Ok(Case {
        name,
        groom: args.groom,
        settings,
        tolerance: Tolerance { mean, p99 },
        min_block_iou,
        options,
    })
}

/// A TOML value as one command-line value.
fn scalar(value: &toml::Value) -> Result<String, String> {
    match value {
        toml::Value::String(s) => Ok(s.clone()),
        toml::Value::Integer(n) => Ok(n.to_string()),
        toml::Value::Float(f) => Ok(f.to_string()),
        toml::Value::Boolean(b) => Ok(b.to_string()),
        v => Err(format!("a {} is not an option's value", v.type_str())),
    }
}

/// The first line of a clap error, without its `error: ` prefix, with the values a choice
/// takes.
fn clap_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let mut lines = text.lines();
    let first = lines
        .next()
        .unwrap_or("invalid option")
        .trim_start_matches("error: ");
    match lines
        .map(str::trim)
        .find(|l| l.starts_with("[possible values:"))
    {
        Some(values) => format!("{first} {values}"),
        None => first.to_string(),
    }
}
