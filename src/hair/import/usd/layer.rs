//! Walks one USD layer (as the `openusd` crate decoded it) for `BasisCurves` prims.
//!
//! Prims are visited depth-first in `primChildren` order (file order). Only defined prims count:
//! `class` prims and `over`s (opinions for prims defined elsewhere) are skipped with their
//! subtrees, as are prims with `active = false`, the way a USD stage's default traversal prunes
//! them. Each prim's `xformOpOrder` is composed onto its parent's transform; points and widths
//! of a `BasisCurves` prim go through its world transform, then through the stage's units and
//! up axis (see [`Units`]).

use std::borrow::Cow;

use glam::{DMat3, DMat4, DQuat, DVec3, Vec3};
use openusd::sdf::{self, AbstractData, Specifier, Value};

use super::prim::{CurvesPrim, Primvar};
use crate::hair::import::Imported;

/// Deepest prim nesting followed (a binary layer has no bracket nesting the text guard sees).
const MAX_PRIM_DEPTH: usize = 128;

/// The stage metadata that places the groom in the scene.
#[derive(Debug, Clone, Copy)]
pub(super) struct Units {
    /// Scene units (centimetres) per file unit: `metersPerUnit / 0.01`. Unauthored, USD's
    /// fallback is 0.01 (centimetres), so the factor is 1.
    pub(super) scale: f64,
    /// The layer says `upAxis = "Z"`: points are rotated to y-up.
    pub(super) z_up: bool,
    /// The layer authors `upAxis`, so the orientation is known and not guessed.
    pub(super) declared_up: bool,
}

pub(super) struct Walker<'a> {
    data: &'a dyn AbstractData,
    pub(super) units: Units,
}

type Res<T> = Result<T, String>;

impl<'a> Walker<'a> {
    pub(super) fn new(data: &'a dyn AbstractData) -> Res<Walker<'a>> {
        let root = sdf::Path::abs_root();
        let mut units = Units {
            scale: 1.0,
            z_up: false,
            declared_up: false,
        };
        let mut walker = Walker { data, units };
        if let Some(v) = walker.field(&root, "metersPerUnit")? {
            let m = scalar(&v).ok_or_else(|| format!("metersPerUnit is not a number: {v:?}"))?;
            if !(m.is_finite() && m > 0.0) {
                return Err(format!("metersPerUnit {m} must be finite and > 0"));
            }
            units.scale = m / 0.01;
        }
        if let Some(v) = walker.field(&root, "upAxis")? {
            match text(&v).as_deref() {
                Some("Y") => {}
                Some("Z") => units.z_up = true,
                other => return Err(format!("upAxis {other:?} is neither \"Y\" nor \"Z\"")),
            }
            units.declared_up = true;
        }
        walker.units = units;
        Ok(walker)
    }

    fn field(&self, path: &sdf::Path, name: &str) -> Res<Option<Cow<'a, Value>>> {
        self.data
            .try_field(path, name)
            .map_err(|e| format!("{}: {name}: {e}", path.as_str()))
    }

    fn children(&self, path: &sdf::Path) -> Res<Vec<sdf::Path>> {
        let Some(v) = self.field(path, "primChildren")? else {
            return Ok(Vec::new());
        };
        let names: Vec<String> = match v.as_ref() {
            Value::TokenVec(t) => t.iter().map(|t| t.as_str().to_owned()).collect(),
            Value::StringVec(s) => s.clone(),
            other => return Err(format!("{}: primChildren is {other:?}", path.as_str())),
        };
        let parent = path.as_str().trim_end_matches('/');
        names
            .iter()
            .map(|n| sdf::Path::new(&format!("{parent}/{n}")).map_err(|e| format!("{e:#}")))
            .collect()
    }

    /// Appends every `BasisCurves` prim under the pseudo-root to `out`.
    pub(super) fn walk(&self, out: &mut Imported) -> Res<()> {
        for child in self.children(&sdf::Path::abs_root())? {
            self.prim(&child, DMat4::IDENTITY, 0, out)?;
        }
        Ok(())
    }

    fn prim(&self, path: &sdf::Path, parent: DMat4, depth: usize, out: &mut Imported) -> Res<()> {
        if depth >= MAX_PRIM_DEPTH {
            return Err(format!("prims nested more than {MAX_PRIM_DEPTH} deep"));
        }
        let specifier = self.field(path, "specifier")?;
        if !matches!(specifier.as_deref(), Some(Value::Specifier(Specifier::Def))) {
            return Ok(());
        }
        if matches!(
            self.field(path, "active")?.as_deref(),
            Some(Value::Bool(false))
        ) {
            return Ok(());
        }
        let (local, reset) = self.local_transform(path)?;
        let world = if reset { local } else { parent * local };
        let type_name = self.field(path, "typeName")?.and_then(|v| text(&v));
        if type_name.as_deref() == Some("BasisCurves") {
            let prim = self.curves(path, &world)?;
            prim.append_to(out)?;
        }
        for child in self.children(path)? {
            self.prim(&child, world, depth + 1, out)?;
        }
        Ok(())
    }

    /// The `default` value of attribute `name` of `prim`, and its `interpolation` metadata.
    fn attribute(&self, prim: &sdf::Path, name: &str) -> Res<Option<(Cow<'a, Value>, bool)>> {
        let attr = prim.append_property(name).map_err(|e| format!("{e:#}"))?;
        match self.field(&attr, "default")? {
            Some(v) if !matches!(v.as_ref(), Value::ValueBlock) => Ok(Some((v, false))),
            _ => Ok(self.field(&attr, "timeSamples")?.map(|v| (v, true))),
        }
    }

    fn interpolation(&self, prim: &sdf::Path, name: &str) -> Res<Option<String>> {
        let attr = prim.append_property(name).map_err(|e| format!("{e:#}"))?;
        Ok(self.field(&attr, "interpolation")?.and_then(|v| text(&v)))
    }

    /// Reads what vkhair uses of one `BasisCurves` prim; points transformed by `world`, the
    /// stage units and up axis.
    fn curves(&self, path: &sdf::Path, world: &DMat4) -> Res<CurvesPrim> {
        let name = format!("BasisCurves <{}>", path.as_str());
        let bad = |attr: &str, v: &Value| format!("{name}: {attr}: unexpected value {}", kind(v));
        let units = self.units;
        // One 4x4 matrix for the whole chain: world transform, then units, then up axis.
        let mut m = DMat4::from_scale(DVec3::splat(units.scale)) * *world;
        if units.z_up {
            m = DMat4::from_cols_array_2d(&[
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 0.0, -1.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ]) * m;
        }
        let identity = m == DMat4::IDENTITY;
        // Widths are lengths: the geometric mean of the axis scales (exact for uniform ones).
        let det = DMat3::from_mat4(m).determinant().abs();
        let mut prim = CurvesPrim {
            name: name.clone(),
            width_scale: det.cbrt() as f32,
            ..CurvesPrim::default()
        };
        if let Some((v, sampled)) = self.attribute(path, "points")? {
            if sampled {
                prim.animated_points = true;
            } else {
                let pts = vec3s(&v).ok_or_else(|| bad("points", &v))?;
                // Skipped for the identity so an untransformed file reads bit-exactly.
                prim.points = Some(if identity {
                    pts
                } else {
                    let to = |p: Vec3| m.transform_point3(p.as_dvec3()).as_vec3();
                    pts.into_iter().map(to).collect()
                });
            }
        }
        if let Some((v, false)) = self.attribute(path, "curveVertexCounts")? {
            prim.counts = Some(ints(&v).ok_or_else(|| bad("curveVertexCounts", &v))?);
        }
        for attr in ["type", "basis", "wrap"] {
            if let Some((v, false)) = self.attribute(path, attr)? {
                prim.tokens
                    .push((attr, text(&v).ok_or_else(|| bad(attr, &v))?));
            }
        }
        let floats_of = |attr: &str| -> Res<Option<Primvar<f32>>> {
            let Some((v, false)) = self.attribute(path, attr)? else {
                return Ok(None);
            };
            let values = floats(&v).ok_or_else(|| bad(attr, &v))?;
            let interpolation = self.interpolation(path, attr)?;
            Ok(Some(Primvar {
                values,
                interpolation,
            }))
        };
        prim.widths = floats_of("widths")?;
        prim.primvar_widths = floats_of("primvars:widths")?;
        prim.opacity = floats_of("primvars:displayOpacity")?;
        let attr = "primvars:displayColor";
        if let Some((v, false)) = self.attribute(path, attr)? {
            prim.colors = Some(Primvar {
                values: vec3s(&v).ok_or_else(|| bad(attr, &v))?,
                interpolation: self.interpolation(path, attr)?,
            });
        }
        for base in [
            "widths",
            "primvars:widths",
            "primvars:displayColor",
            "primvars:displayOpacity",
        ] {
            let attr = format!("{base}:indices");
            if let Some((v, false)) = self.attribute(path, &attr)? {
                let idx = ints(&v).ok_or_else(|| bad(&attr, &v))?;
                prim.indices.push((base.to_owned(), idx));
            }
        }
        Ok(prim)
    }

    /// The prim's `xformOpOrder` composed into one matrix (column vectors: the last op listed
    /// applies first), and whether it starts with `!resetXformStack!`.
    fn local_transform(&self, path: &sdf::Path) -> Res<(DMat4, bool)> {
        let Some((order, _)) = self.attribute(path, "xformOpOrder")? else {
            return Ok((DMat4::IDENTITY, false));
        };
        let order: Vec<String> = match order.as_ref() {
            Value::TokenVec(t) => t.iter().map(|t| t.as_str().to_owned()).collect(),
            Value::StringVec(s) => s.clone(),
            v => return Err(format!("{}: xformOpOrder: {}", path.as_str(), kind(v))),
        };
        let mut m = DMat4::IDENTITY;
        let mut reset = false;
        for (i, op) in order.iter().enumerate() {
            if op == "!resetXformStack!" {
                reset |= i == 0;
                continue;
            }
            let (invert, attr) = match op.strip_prefix("!invert!") {
                Some(a) => (true, a),
                None => (false, op.as_str()),
            };
            let at = || format!("{}.{attr}", path.as_str());
            let Some((v, sampled)) = self.attribute(path, attr)? else {
                return Err(format!("{}: xformOpOrder names no authored value", at()));
            };
            if sampled {
                return Err(format!(
                    "{}: only timeSamples; animated transforms are not supported",
                    at()
                ));
            }
            let op_m = op_matrix(attr, &v)
                .ok_or_else(|| format!("{}: unsupported xformOp value {}", at(), kind(&v)))?;
            let op_m = if invert {
                if op_m.determinant() == 0.0 {
                    return Err(format!("{}: !invert! of a singular transform", at()));
                }
                op_m.inverse()
            } else {
                op_m
            };
            m *= op_m;
        }
        if !m.is_finite() {
            return Err(format!("{}: the transform is not finite", path.as_str()));
        }
        Ok((m, reset))
    }
}

/// The matrix of one `xformOp:<kind>[:suffix]` with value `v` (angles in degrees).
fn op_matrix(attr: &str, v: &Value) -> Option<DMat4> {
    let kind = attr.strip_prefix("xformOp:")?.split(':').next()?;
    let axis = |k: &str| match k {
        "X" => Some(DVec3::X),
        "Y" => Some(DVec3::Y),
        "Z" => Some(DVec3::Z),
        _ => None,
    };
    let rot = |a: DVec3, deg: f64| DMat4::from_axis_angle(a, deg.to_radians());
    Some(match kind {
        "translate" => DMat4::from_translation(vec3d(v)?),
        "scale" => DMat4::from_scale(vec3d(v)?),
        "orient" => DMat4::from_quat(quat(v)?),
        "transform" => match v {
            // USD's rows are glam's columns: USD multiplies row vectors from the left.
            Value::Matrix4d(m) => DMat4::from_cols_slice(&m.0),
            _ => return None,
        },
        k if k.len() == 7 && k.starts_with("rotate") => rot(axis(&k[6..])?, scalar(v)?),
        k if k.len() == 9 && k.starts_with("rotate") => {
            // `rotateXYZ`: X applies first, so it is the rightmost factor.
            let angles = vec3d(v)?;
            let mut m = DMat4::IDENTITY;
            for (i, c) in k[6..].char_indices() {
                let a = axis(&c.to_string())?;
                let deg = angles[i];
                m = rot(a, deg) * m;
            }
            m
        }
        k if k.len() == 10 && k.starts_with("translate") => {
            DMat4::from_translation(axis(&k[9..])? * scalar(v)?)
        }
        k if k.len() == 6 && k.starts_with("scale") => {
            DMat4::from_scale(DVec3::ONE + axis(&k[5..])? * (scalar(v)? - 1.0))
        }
        _ => return None,
    })
}

fn kind(v: &Value) -> String {
    let s = format!("{v:?}");
    // The variant name, not a million-element dump.
    s.split(['(', ' ', '{']).next().unwrap_or("?").to_owned()
}

fn text(v: &Value) -> Option<String> {
    match v {
        Value::Token(t) => Some(t.as_str().to_owned()),
        Value::String(s) => Some(s.clone()),
        _ => None,
    }
}

fn scalar(v: &Value) -> Option<f64> {
    Some(match v {
        Value::Double(d) => *d,
        Value::Float(f) => f64::from(*f),
        Value::Half(h) => h.to_f64(),
        Value::Int(i) => f64::from(*i),
        Value::Int64(i) => *i as f64,
        _ => return None,
    })
}

fn vec3d(v: &Value) -> Option<DVec3> {
    Some(match v {
        Value::Vec3d(a) => DVec3::new(a.x, a.y, a.z),
        Value::Vec3f(a) => DVec3::new(a.x.into(), a.y.into(), a.z.into()),
        Value::Vec3h(a) => DVec3::new(a.x.to_f64(), a.y.to_f64(), a.z.to_f64()),
        _ => return None,
    })
}

fn quat(v: &Value) -> Option<DQuat> {
    let (w, x, y, z) = match v {
        Value::Quatd(q) => (q.w, q.x, q.y, q.z),
        Value::Quatf(q) => (q.w.into(), q.x.into(), q.y.into(), q.z.into()),
        Value::Quath(q) => (q.w.to_f64(), q.x.to_f64(), q.y.to_f64(), q.z.to_f64()),
        _ => return None,
    };
    let q = DQuat::from_xyzw(x, y, z, w);
    (q.length() > 0.0).then(|| q.normalize())
}

fn ints(v: &Value) -> Option<Vec<i64>> {
    Some(match v {
        Value::IntVec(v) => v.iter().map(|&i| i64::from(i)).collect(),
        Value::Int64Vec(v) => v.clone(),
        Value::UintVec(v) => v.iter().map(|&i| i64::from(i)).collect(),
        _ => return None,
    })
}

fn floats(v: &Value) -> Option<Vec<f32>> {
    Some(match v {
        Value::FloatVec(v) => v.clone(),
        Value::DoubleVec(v) => v.iter().map(|&d| d as f32).collect(),
        Value::HalfVec(v) => v.iter().map(|h| h.to_f32()).collect(),
        _ => return None,
    })
}

fn vec3s(v: &Value) -> Option<Vec<Vec3>> {
    Some(match v {
        Value::Vec3fVec(v) => v.iter().map(|a| Vec3::new(a.x, a.y, a.z)).collect(),
        Value::Vec3dVec(v) => v
            .iter()
            .map(|a| Vec3::new(a.x as f32, a.y as f32, a.z as f32))
            .collect(),
        Value::Vec3hVec(v) => v
            .iter()
            .map(|a| Vec3::new(a.x.to_f32(), a.y.to_f32(), a.z.to_f32()))
            .collect(),
        _ => return None,
    })
}
