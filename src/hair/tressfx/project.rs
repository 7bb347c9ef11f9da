//! TressFX 3 project files (`.tfxproj`, AMD's viewer `TFXProjectFile::Read`): lines of words
//! split on spaces; `#` in the first column comments a line out. The lines read here:
//!
//! | line | meaning |
//! |---|---|
//! | `FILE.tfx FOLLOW RADIUS TIPSEP [FILE.tfxsim [NAME]]` | a section: its guides, follow hairs per guide, their root radius and tip separation |
//! | `MESH.sdkmesh` | the character mesh (DirectX SDK mesh, not read here) |
//! | `collision_sphere X Y Z R` | a collision sphere, file units |
//! | `lengthConstraintIterations N`, `localShapeMatchingIterations N` | simulation iterations |
//!
//! Other keys of the format (`project_name`, `version`, shading and simulation constants,
//! `.tfxskin`, `.dds`) are accepted and not used. Paths are relative to the project.

use std::path::{Path, PathBuf};

use glam::Vec4;

/// Whether `path` names a TressFX project (by its extension, `.tfxproj`).
pub fn is_project(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("tfxproj"))
}

/// One section: a `.tfx` file and its follow hairs.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// The `.tfx` file, resolved against the project's folder.
    pub file: PathBuf,
    /// The section's name (the `.tfx` file's stem when the line has none).
    pub name: String,
    /// Follow hairs per guide.
    pub per_guide: u32,
    /// The follow hairs' root radius, the file's units.
    pub radius: f32,
    /// The tip separation factor.
    pub tip_separation: f32,
}

/// A parsed `.tfxproj`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Project {
    /// The sections, in the file's order.
    pub sections: Vec<Section>,
    /// The character mesh the project names (`.sdkmesh`), if any.
    pub mesh: Option<PathBuf>,
    /// Collision spheres `(centre, radius)`, the file's units and axes.
    pub collision_spheres: Vec<Vec4>,
    /// `lengthConstraintIterations`.
    pub length_iterations: Option<u32>,
    /// `localShapeMatchingIterations`.
    pub local_iterations: Option<u32>,
}

/// Parses `text`, the project at `path` (which resolves its files and labels errors). `Err` is
/// one line: the line number and what is wrong.
pub fn parse(text: &str, path: &Path) -> Result<Project, String> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut p = Project::default();
    for (n, line) in text.lines().enumerate() {
        let at = |what: String| format!("line {}: {what}", n + 1);
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let words: Vec<&str> = line.split_whitespace().collect();
        let key = words[0];
        let lower = key.to_ascii_lowercase();
        let number = |i: usize, what: &str| -> Result<f32, String> {
            let w = words
                .get(i)
                .ok_or_else(|| at(format!("`{key}` needs {what}")))?;
            match w.parse::<f32>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(at(format!("`{w}` is not a number ({what})"))),
            }
        };
        let count = |i: usize, what: &str| -> Result<u32, String> {
            let v = number(i, what)?;
            if v >= 0.0 && v.fract() == 0.0 && v <= 1024.0 {
                Ok(v as u32)
            } else {
                Err(at(format!(
                    "{what} must be a whole number 0..=1024 (got {v})"
                )))
            }
        };
        if lower.ends_with(".tfx") {
            let per_guide = count(1, "follow hairs per guide")?;
            let radius = number(2, "the follow hairs' radius")?;
            let tip_separation = number(3, "the tip separation factor")?;
            if radius < 0.0 || tip_separation < 0.0 {
                return Err(at("radius and tip separation must be ≥ 0".into()));
            }
            let name = words.get(5).map_or_else(
                || {
                    Path::new(key)
                        .file_stem()
                        .map_or(key.to_string(), |s| s.to_string_lossy().into_owned())
                },
                |s| s.to_string(),
            );
            p.sections.push(Section {
                file: dir.join(key),
                name,
                per_guide,
                radius,
                tip_separation,
            });
        } else if lower.ends_with(".sdkmesh") {
            p.mesh = Some(dir.join(key));
        } else if key == "collision_sphere" {
            let v = (0..4)
                .map(|i| number(i + 1, "x y z radius"))
                .collect::<Result<Vec<_>, _>>()?;
            if v[3] <= 0.0 {
                return Err(at("a collision sphere's radius must be > 0".into()));
            }
            p.collision_spheres.push(Vec4::new(v[0], v[1], v[2], v[3]));
        } else if key == "lengthConstraintIterations" {
            p.length_iterations = Some(count(1, "iterations")?);
        } else if key == "localShapeMatchingIterations" {
            p.local_iterations = Some(count(1, "iterations")?);
        }
    }
    if p.sections.is_empty() {
        return Err("no section (a `FILE.tfx FOLLOW RADIUS TIPSEP` line)".into());
    }
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_project_reads_its_sections_mesh_spheres_and_iterations() {
        let text = "version 3.0\n# a comment\nproject_name P\n\
                    front_top.tfx 4 0.2 10.0 front_top.tfxsim front-and-top\n\
                    tail.tfx 2 0.5 1\n\
                    ponytail.sdkmesh\n\
                    lengthConstraintIterations 3\nlocalShapeMatchingIterations 2\n\
                    collision_sphere -0.095 92.000 9.899 26.5\n";
        let p = parse(text, Path::new("dir/p.tfxproj")).unwrap();
        assert_eq!(p.sections.len(), 2);
        assert_eq!(p.sections[0].file, Path::new("dir/front_top.tfx"));
        assert_eq!(p.sections[0].name, "front-and-top");
        assert_eq!((p.sections[0].per_guide, p.sections[0].radius), (4, 0.2));
        assert_eq!(p.sections[0].tip_separation, 10.0);
        assert_eq!(p.sections[1].name, "tail");
        assert_eq!(p.mesh.as_deref(), Some(Path::new("dir/ponytail.sdkmesh")));
        assert_eq!(
            p.collision_spheres,
            vec![Vec4::new(-0.095, 92.0, 9.899, 26.5)]
        );
        assert_eq!(
            (p.length_iterations, p.local_iterations),
            (Some(3), Some(2))
        );
    }

    #[test]
    fn malformed_projects_are_one_line_errors() {
        let bad = |text: &str, expect: &str| {
            let e = parse(text, Path::new("p.tfxproj")).unwrap_err();
            assert!(e.contains(expect) && !e.contains('\n'), "{e}");
        };
        bad("a.tfx x 0.2 1\n", "line 1: `x` is not a number");
        bad("a.tfx 4 0.2\n", "`a.tfx` needs the tip separation factor");
        bad("a.tfx -1 0.2 1\n", "whole number");
        bad("a.tfx 4 nan 1\n", "not a number");
        bad(
            "collision_sphere 1 2 3 0\na.tfx 1 1 1\n",
            "radius must be > 0",
        );
        bad("project_name P\n", "no section");
    }
}
