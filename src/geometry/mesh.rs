//! Indexed triangle meshes (the head and any user-supplied OBJ), with Wavefront OBJ load/save.
//!
//! Conventions: a triangle list, counter-clockwise front faces seen from outside, one unit
//! normal per vertex. Units are those of the file (the default scene uses centimetres, y up).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use glam::Vec3;

/// An indexed triangle mesh.
///
/// Invariants (guaranteed by [`Mesh::load_obj`] and the procedural head): `normals.len() ==
/// positions.len()`, every normal has unit length, `indices.len()` is a multiple of 3 and every
/// index is `< positions.len()`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Vertex positions, in the file's units.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, one per position, pointing out of the surface.
    pub normals: Vec<Vec3>,
    /// Optional per-vertex linear RGB albedo (`v x y z r g b` in OBJ); empty = the renderer's
    /// default skin. When present, one per position.
    pub colors: Vec<Vec3>,
    /// Triangle list: `indices[3 * t..3 * t + 3]` are the corners of triangle `t`, CCW from outside.
    pub indices: Vec<u32>,
}

/// Why an OBJ file could not be read or written. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be read or written.
    #[error("{path}: {error}")]
    Io {
        /// The OBJ file.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// tobj rejected the file's contents.
    #[error("{path}: OBJ parse error: {error}")]
    Parse {
        /// The OBJ file.
        path: PathBuf,
        /// tobj's description of the problem.
        error: tobj::LoadError,
    },
    /// The file parsed but holds no face, so there is no surface to render or grow hair from.
    #[error("{path}: the file contains no triangles")]
    NoTriangles {
        /// The OBJ file.
        path: PathBuf,
    },
    /// A vertex has a NaN or infinite coordinate.
    #[error("{path}: vertex {vertex} has a non-finite position or normal")]
    NonFinite {
        /// The OBJ file.
        path: PathBuf,
        /// Index of the offending vertex in the loaded mesh (0-based).
        vertex: usize,
    },
    /// A face or line index names no element: 0, a relative index before the first element, or
    /// one larger than the file could hold.
    #[error("{path}:{line}: face index {index} refers to no vertex, texture coordinate or normal")]
    ImpossibleIndex {
        /// The OBJ file.
        path: PathBuf,
        /// 1-based line of the face or line element.
        line: usize,
        /// The index as written in the file (1-based, negative for relative).
        index: i128,
    },
    /// A triangle corner refers past the end of its model's vertices.
    #[error("{path}: index {index} is out of range ({vertex_count} vertices)")]
    IndexOutOfRange {
        /// The OBJ file.
        path: PathBuf,
        /// The offending index, 0-based within its model.
        index: u32,
        /// Number of vertices in that model.
        vertex_count: usize,
    },
}

/// Rejects face and line indices that refer to no element: 0, a relative (negative) index
/// reaching before the first element defined so far, or one larger than the file could hold
/// elements for. tobj 4 turns those into indices near `usize::MAX` and checks them with
/// unchecked `index * 3 + 2` arithmetic, which overflows (a panic in debug builds, a wrapped
/// bounds check in release). Valid files are unaffected. Found by `fuzz/run.sh obj`.
fn check_face_indices(bytes: &[u8], path: &Path) -> Result<(), MeshError> {
    // Elements defined so far: positions, texture coordinates, normals (tobj's relative base).
    let mut defined = [0u128; 3];
    for (n, line) in bytes.split(|&b| b == b'\n').enumerate() {
        // tobj reads lines as UTF-8 and fails on anything else by itself.
        let Ok(line) = std::str::from_utf8(line) else {
            continue;
        };
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => defined[0] += 1,
            Some("vt") => defined[1] += 1,
            Some("vn") => defined[2] += 1,
            Some("f" | "l") => {
                for word in words {
                    for (kind, part) in word.split('/').enumerate().take(3) {
                        let Ok(index) = part.parse::<i128>() else {
                            continue; // empty (`1//3`) or not a number: tobj's own error
                        };
                        let impossible = index == 0
                            || (index < 0 && index.unsigned_abs() > defined[kind])
                            || index.unsigned_abs() > bytes.len() as u128;
                        if impossible {
                            return Err(MeshError::ImpossibleIndex {
                                path: path.to_owned(),
                                line: n + 1,
                                index,
                            });
                        }
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

impl Mesh {
    /// Number of vertices (positions).
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles (a third of the indices).
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Loads every model of an OBJ file into one mesh (polygons triangulated, one index per
    /// vertex). Normals come from the file when every model has them; otherwise smooth
    /// area-weighted normals are computed for the whole mesh. Materials are ignored.
    pub fn load_obj(path: impl AsRef<Path>) -> Result<Mesh, MeshError> {
        let path = path.as_ref();
        // Read the file ourselves so an I/O failure keeps its `std::io::Error` (tobj would
        // collapse it into `OpenFileFailed`).
        let bytes = crate::geometry::input::read(path).map_err(|error| MeshError::Io {
            path: path.to_owned(),
            error,
        })?;
        Self::parse_obj(&bytes, path)
    }

    /// Parses the OBJ text in `bytes` as [`Mesh::load_obj`] does; `path` only labels errors.
    pub fn parse_obj(bytes: &[u8], path: &Path) -> Result<Mesh, MeshError> {
        check_face_indices(bytes, path)?;
        let options = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        };
        // Materials are irrelevant to the head mesh: answer every `mtllib` with an error, which
        // tobj records in the (ignored) material result instead of failing the load.
        let (models, _materials) = tobj::load_obj_buf(&mut &bytes[..], &options, |_| {
            Err(tobj::LoadError::OpenFileFailed)
        })
        .map_err(|error| MeshError::Parse {
            path: path.to_owned(),
            error,
        })?;

        let mut mesh = Mesh::default();
        let mut all_have_normals = true;
        for model in &models {
            let m = &model.mesh;
            let base = mesh.positions.len();
            let count = m.positions.len() / 3;
            mesh.positions
                .extend(m.positions.chunks_exact(3).map(Vec3::from_slice));
            // Vertex colors are kept only when every model has them (else none are).
            if m.vertex_color.len() == m.positions.len() {
                mesh.colors
                    .extend(m.vertex_color.chunks_exact(3).map(Vec3::from_slice));
            }
            if m.normals.len() == m.positions.len() {
                mesh.normals
                    .extend(m.normals.chunks_exact(3).map(Vec3::from_slice));
            } else {
                all_have_normals = false;
                mesh.normals.resize(base + count, Vec3::ZERO);
            }
            for &i in &m.indices {
                if i as usize >= count {
                    return Err(MeshError::IndexOutOfRange {
                        path: path.to_owned(),
                        index: i,
                        vertex_count: count,
                    });
                }
                mesh.indices.push((base + i as usize) as u32);
            }
        }
        // Triangulated output is always a multiple of 3; drop a stray remainder defensively.
        mesh.indices.truncate(mesh.indices.len() / 3 * 3);
        if mesh.indices.is_empty() {
            return Err(MeshError::NoTriangles {
                path: path.to_owned(),
            });
        }
        let bad = |v: usize| MeshError::NonFinite {
            path: path.to_owned(),
            vertex: v,
        };
        if mesh.colors.len() != mesh.positions.len() {
            mesh.colors.clear();
        }
        if let Some(v) = mesh.positions.iter().position(|p| !p.is_finite()) {
            return Err(bad(v));
        }
        if all_have_normals {
            if let Some(v) = mesh.normals.iter().position(|n| !n.is_finite()) {
                return Err(bad(v));
            }
            // File normals need not be unit; a zero normal means "unknown", so recompute then.
            for n in &mut mesh.normals {
                *n = n.normalize_or_zero();
            }
            if mesh.normals.contains(&Vec3::ZERO) {
                mesh.compute_normals();
            }
        } else {
            mesh.compute_normals();
        }
        Ok(mesh)
    }

    /// Writes `v`, `vn` and `f a//a b//b c//c` lines (1-based indices, 6 decimals: sub-micron
    /// in centimetres). Positions and normals share indices, so a reload gives the same mesh.
    pub fn write_obj(&self, path: impl AsRef<Path>) -> Result<(), MeshError> {
        let path = path.as_ref();
        // About 35 bytes per v/vn line and 36 per face line.
        let mut text = String::with_capacity(70 * self.positions.len() + 40 * self.indices.len());
        let _ = writeln!(
            text,
            "# vkhair mesh: {} vertices, {} triangles",
            self.vertex_count(),
            self.triangle_count()
        );
        for (i, p) in self.positions.iter().enumerate() {
            match self.colors.get(i) {
                Some(c) => {
                    let _ = writeln!(
                        text,
                        "v {:.6} {:.6} {:.6} {:.4} {:.4} {:.4}",
                        p.x, p.y, p.z, c.x, c.y, c.z
                    );
                }
                None => {
                    let _ = writeln!(text, "v {:.6} {:.6} {:.6}", p.x, p.y, p.z);
                }
            }
        }
        for n in &self.normals {
            let _ = writeln!(text, "vn {:.6} {:.6} {:.6}", n.x, n.y, n.z);
        }
        for t in self.indices.chunks_exact(3) {
            let (a, b, c) = (t[0] + 1, t[1] + 1, t[2] + 1);
            let _ = writeln!(text, "f {a}//{a} {b}//{b} {c}//{c}");
        }
        std::fs::write(path, text).map_err(|error| MeshError::Io {
            path: path.to_owned(),
            error,
        })
    }

    /// Axis-aligned bounds `(min, max)` of the positions; `(ZERO, ZERO)` for an empty mesh.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        match self.positions.first() {
            None => (Vec3::ZERO, Vec3::ZERO),
            Some(&first) => self
                .positions
                .iter()
                .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))),
        }
    }

    /// Replaces the normals with smooth, area-weighted vertex normals: each triangle adds its
    /// unnormalised cross product (twice its area times its unit normal) to its corners.
    /// Vertices touched by no (non-degenerate) triangle get +Y so every normal stays unit.
    pub fn compute_normals(&mut self) {
        let mut acc = vec![Vec3::ZERO; self.positions.len()];
        for t in self.indices.chunks_exact(3) {
            let [a, b, c] = [t[0] as usize, t[1] as usize, t[2] as usize];
            let (pa, pb, pc) = (self.positions[a], self.positions[b], self.positions[c]);
            let n = (pb - pa).cross(pc - pa);
            acc[a] += n;
            acc[b] += n;
            acc[c] += n;
        }
        self.normals = acc
            .into_iter()
            .map(|n| n.try_normalize().unwrap_or(Vec3::Y))
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetrahedron() -> Mesh {
        let mut m = Mesh {
            positions: vec![
                Vec3::new(1.0, 1.0, 1.0),
                Vec3::new(1.0, -1.0, -1.0),
                Vec3::new(-1.0, 1.0, -1.0),
                Vec3::new(-1.0, -1.0, 1.0),
            ],
            normals: vec![],
            colors: vec![],
            // CCW seen from outside.
            indices: vec![0, 2, 3, 0, 3, 1, 0, 1, 2, 1, 3, 2],
        };
        m.compute_normals();
        m
    }

    #[test]
    fn normals_point_outward_and_are_unit() {
        let m = tetrahedron();
        for (p, n) in m.positions.iter().zip(&m.normals) {
            assert!((n.length() - 1.0).abs() < 1e-6);
            assert!(n.dot(*p) > 0.9 * p.length());
        }
    }

    #[test]
    fn obj_round_trip_and_errors() {
        let dir = std::env::temp_dir().join(format!("vkhair-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut m = tetrahedron();
        m.colors = vec![Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE];
        let path = dir.join("tet.obj");
        m.write_obj(&path).unwrap();
        let back = Mesh::load_obj(&path).unwrap();
        // tobj renumbers vertices in order of first use, so compare triangle corners.
        assert_eq!(back.indices.len(), m.indices.len());
        for (&i, &j) in back.indices.iter().zip(&m.indices) {
            let (i, j) = (i as usize, j as usize);
            assert!(back.positions[i].distance(m.positions[j]) < 1e-5);
            assert!(back.normals[i].distance(m.normals[j]) < 1e-5);
            assert!(
                back.colors[i].distance(m.colors[j]) < 1e-4,
                "vertex colors survive"
            );
        }
        assert_eq!(m.bounds(), (Vec3::splat(-1.0), Vec3::splat(1.0)));

        // No normals in the file: they are computed.
        let quad = dir.join("quad.obj");
        std::fs::write(&quad, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").unwrap();
        let q = Mesh::load_obj(&quad).unwrap();
        assert_eq!(q.triangle_count(), 2);
        assert!(q.normals.iter().all(|n| n.distance(Vec3::Z) < 1e-6));

        let empty = dir.join("empty.obj");
        std::fs::write(&empty, "v 0 0 0\n").unwrap();
        assert!(matches!(
            Mesh::load_obj(&empty),
            Err(MeshError::NoTriangles { .. })
        ));
        let nan = dir.join("nan.obj");
        std::fs::write(&nan, "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n").unwrap();
        let err = Mesh::load_obj(&nan);
        assert!(
            matches!(
                err,
                Err(MeshError::NonFinite { vertex: 2, .. }) | Err(MeshError::Parse { .. })
            ),
            "{err:?}"
        );
        let bad = dir.join("bad.obj");
        std::fs::write(&bad, "v 0 0 0\nf 1 2 3\n").unwrap();
        assert!(Mesh::load_obj(&bad).is_err());
        let missing = Mesh::load_obj(dir.join("missing.obj")).unwrap_err();
        assert!(matches!(missing, MeshError::Io { .. }));
        assert!(missing.to_string().contains("missing.obj"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
