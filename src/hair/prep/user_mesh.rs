//! The thesis workflow (chapter 5.1): guide strands for a user-made growth mesh.

use std::time::Instant;

use glam::Vec3;

use super::kdtree::KdTree;
use super::{
    bounds_diagonal, check_groom, growth_hint, guides, quality::summarize, GrowthMesh, Guide,
    PrepError, PrepParams, Prepared,
};
use crate::geometry::mesh::Mesh;
use crate::hair::Groom;

/// The thesis workflow: guides for a user-made growth mesh (e.g. an OBJ edited in Blender).
///
/// The mesh is used as written or turned between z-up and y-up (Blender's OBJ export turns a
/// z-up scene y-up; the groom may have been turned on import), whichever puts its vertices
/// nearest the roots. Vertices closer than `params.weld_epsilon` × the mesh diagonal are merged
/// (OBJ loaders repeat vertices), triangles are remapped and collapsed ones dropped. Each
/// distinct vertex, in order, takes its nearest strand not taken by an earlier vertex (kd-tree
/// search that skips taken strands). A hand-made mesh floats a little off the scalp, so a
/// vertex within the tolerance (`params.max_root_distance` × the groom diagonal) of its strand
/// moves onto the strand's root (the guide is the strand itself); a farther one keeps its
/// place and gets the strand translated onto it. Strands may have any segment count.
/// Normals are area-weighted from the triangles; if they mostly point against the hair growth
/// the whole mesh's winding is flipped (it stays consistent). A vertex in no triangle gets its
/// guide's growth direction.
pub fn guides_from_growth_mesh(
    groom: &Groom,
    mesh_positions: &[Vec3],
    mesh_triangles: &[[u32; 3]],
    params: &PrepParams,
    progress: Option<&dyn Fn(f32)>,
) -> Result<Prepared, PrepError> {
    let start = Instant::now();
    let report = |x: f32| {
        if let Some(p) = progress {
            p(x)
        }
    };
    check_groom(groom)?;
    if mesh_positions.is_empty() {
        return Err(PrepError::InvalidMesh("no vertices".into()));
    }
    if let Some(i) = mesh_positions.iter().position(|p| !p.is_finite()) {
        return Err(PrepError::InvalidMesh(format!("vertex {i} is not finite")));
    }
    if let Some(t) = mesh_triangles
        .iter()
        .find(|t| t.iter().any(|&i| i as usize >= mesh_positions.len()))
    {
        return Err(PrepError::InvalidMesh(format!(
            "triangle {t:?} indexes past the {} vertices",
            mesh_positions.len()
        )));
    }
    let roots = guides::roots(groom);
    let tree = KdTree::new(&roots);
    let mesh_positions = &oriented_like_roots(mesh_positions, &tree);
    let mesh_diag = bounds_diagonal(mesh_positions);
    let (mut positions, triangles) = guides::weld(
        mesh_positions,
        mesh_triangles,
        params.weld_epsilon * mesh_diag,
    );
    if positions.len() > roots.len() {
        return Err(PrepError::MoreVerticesThanStrands {
            vertices: positions.len(),
            strands: roots.len(),
        });
    }
    report(0.1);
    let mut near: Vec<f32> = positions
        .iter()
        .map(|&v| tree.nearest(v).map_or(f32::INFINITY, |(_, d2)| d2.sqrt()))
        .collect();
    let groom_diag = bounds_diagonal(&groom.points);
    let tolerance = params.max_root_distance * groom_diag;
    let mid = near.len() / 2;
    let median = *near.select_nth_unstable_by(mid, f32::total_cmp).1;
    if median > tolerance {
        return Err(PrepError::MeshFarFromRoots {
            median_distance: median,
            tolerance,
        });
    }
    let matches = guides::match_unused(&tree, &positions);
    let mut warnings = Vec::new();
    let far = matches.iter().filter(|m| m.1 > tolerance).count();
    if far > 0 {
        let w =
            format!("{far} growth-mesh vertices got a strand rooted more than {tolerance:.4} away");
        log::warn!("{w}");
        warnings.push(w);
    }
    if triangles.is_empty() {
        let w = "the growth mesh has no triangles: only single-strand interpolation is possible";
        log::warn!("{w}");
        warnings.push(w.to_string());
    }
    for (v, &(strand, distance)) in positions.iter_mut().zip(&matches) {
        if distance <= tolerance {
            *v = roots[strand];
        }
    }
    report(0.4);
    let mut guide_list: Vec<Guide> = matches
        .iter()
        .zip(&positions)
        .map(|(&(s, _), &v)| guides::make_guide(groom, s, v, params))
        .collect();
    let growth: Vec<Vec3> = matches
        .iter()
        .map(|&(s, _)| growth_hint(groom.strand(s)))
        .collect();
    let mut growth_mesh = GrowthMesh {
        positions,
        normals: Vec::new(),
        triangles,
    };
    let mut acc = area_weighted_normals(&growth_mesh);
    let vote: f32 = acc.iter().zip(&growth).map(|(n, g)| n.dot(*g)).sum();
    if vote < 0.0 {
        for t in &mut growth_mesh.triangles {
            t.swap(1, 2);
        }
        acc.iter_mut().for_each(|n| *n = -*n);
    }
    let centroid =
        growth_mesh.positions.iter().copied().sum::<Vec3>() / growth_mesh.positions.len() as f32;
    growth_mesh.normals = acc
        .iter()
        .zip(&growth)
        .zip(&growth_mesh.positions)
        .map(|((n, g), p)| {
            n.try_normalize()
                .or_else(|| g.try_normalize())
                .or_else(|| (*p - centroid).try_normalize())
                .unwrap_or(Vec3::Y)
        })
        .collect();
    for (g, &n) in guide_list.iter_mut().zip(&growth_mesh.normals) {
        g.normal = n;
    }
    report(0.6);
    let summary = summarize(
        groom,
        &roots,
        &guide_list,
        &growth_mesh,
        params,
        mesh_positions.len(),
        warnings,
        start,
    );
    report(1.0);
    Ok(Prepared {
        guides: guide_list,
        growth_mesh,
        summary,
    })
}

/// [`guides_from_growth_mesh`] for a loaded [`Mesh`] (e.g. from [`Mesh::load_obj`]).
pub fn guides_from_mesh(
    groom: &Groom,
    mesh: &Mesh,
    params: &PrepParams,
    progress: Option<&dyn Fn(f32)>,
) -> Result<Prepared, PrepError> {
    if mesh.indices.len() % 3 != 0 {
        return Err(PrepError::InvalidMesh(format!(
            "{} indices is not a triangle list",
            mesh.indices.len()
        )));
    }
    let tris: Vec<[u32; 3]> = mesh
        .indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect();
    guides_from_growth_mesh(groom, &mesh.positions, &tris, params, progress)
}

/// `positions` as written, turned z-up → y-up, or y-up → z-up: whichever has the smallest
/// median distance from a vertex to its nearest root.
fn oriented_like_roots(positions: &[Vec3], roots: &KdTree) -> Vec<Vec3> {
    let turns: [fn(Vec3) -> Vec3; 3] = [
        |p| p,
        crate::hair::orient::z_up_to_y_up,
        |p| Vec3::new(p.x, -p.z, p.y),
    ];
    let median_distance = |f: fn(Vec3) -> Vec3| {
        let mut d: Vec<f32> = positions
            .iter()
            .map(|&p| roots.nearest(f(p)).map_or(f32::INFINITY, |(_, d2)| d2))
            .collect();
        let mid = d.len() / 2;
        *d.select_nth_unstable_by(mid, f32::total_cmp).1
    };
    let best = turns
        .iter()
        .min_by(|a, b| median_distance(**a).total_cmp(&median_distance(**b)))
        .copied()
        .unwrap_or(turns[0]);
    positions.iter().map(|&p| best(p)).collect()
}

fn area_weighted_normals(mesh: &GrowthMesh) -> Vec<Vec3> {
    let mut acc = vec![Vec3::ZERO; mesh.positions.len()];
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        let f = (b - a).cross(c - a);
        for &i in t {
            acc[i as usize] += f;
        }
    }
    acc
}
