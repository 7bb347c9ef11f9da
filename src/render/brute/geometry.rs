//! The groom on the GPU as brute force draws it: every strand point a vertex, in groom order.

use crate::gpu::{vk, Buffer, Cmd, Context, Result};
use crate::hair::Groom;
use bytemuck::{Pod, Zeroable};

/// One strand point as the vertex shader reads it (20 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct StrandVertex {
    pub position: [f32; 3],
    /// Linear RGB and opacity (1 - transparency), 8-bit unorm.
    pub color: [u8; 4],
    /// Unit tangent toward the tip (the segment leaving the point; the last point takes the
    /// segment arriving), 8-bit snorm; w unused.
    pub tangent: [i8; 4],
}

/// The restart index that separates strands in the single-draw index buffer.
const RESTART: u32 = u32::MAX;

/// The groom's vertices, shared by the main pass and the light's passes.
pub struct StrandGeometry {
    vertices: Buffer,
    /// Index buffer for the single draw (`None`: one draw per strand).
    indices: Option<(Buffer, u32)>,
    /// `(first point, point count)` per strand, for the per-strand draws.
    strands: Vec<(u32, u32)>,
}

impl StrandGeometry {
    /// `per_strand`: drawn one draw call per strand, else in one indexed draw.
    pub fn new(ctx: &Context, groom: &Groom, per_strand: bool) -> Result<StrandGeometry> {
        let vertices = Buffer::with_data(
            ctx,
            "strand vertices",
            bytemuck::cast_slice(&strand_vertices(groom)),
            vk::BufferUsageFlags::VERTEX_BUFFER,
        )?;
        let indices = if per_strand {
            None
        } else {
            let idx = strip_indices(groom);
            let buffer = Buffer::with_data(
                ctx,
                "strand indices",
                bytemuck::cast_slice(&idx),
                vk::BufferUsageFlags::INDEX_BUFFER,
            )?;
            Some((buffer, idx.len() as u32))
        };
        let strands = (0..groom.strand_count())
            .map(|s| {
                let r = groom.strand_range(s);
                (r.start as u32, r.len() as u32)
            })
            .collect();
        Ok(StrandGeometry {
            vertices,
            indices,
            strands,
        })
    }

    /// Whether the strands are separated by primitive restart (one draw).
    pub fn restarts(&self) -> bool {
        self.indices.is_some()
    }

    pub fn strand_count(&self) -> u64 {
        self.strands.len() as u64
    }

    /// Binds the vertices and draws every strand.
    pub fn draw(&self, cmd: &Cmd) {
        cmd.bind_vertex_buffers(0, &[&self.vertices]);
        match &self.indices {
            Some((indices, count)) => {
                cmd.bind_index_buffer(indices);
                cmd.draw_indexed(*count, 0, 0);
            }
            None => {
                for &(first, count) in &self.strands {
                    cmd.draw(count, 1, first, 0);
                }
            }
        }
    }
}

fn unorm8(x: f32) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Vertices of every strand point, in groom order.
pub fn strand_vertices(groom: &Groom) -> Vec<StrandVertex> {
    let snorm8 = |x: f32| (x.clamp(-1.0, 1.0) * 127.0).round() as i8;
    let mut out = Vec::with_capacity(groom.point_count());
    for s in 0..groom.strand_count() {
        let r = groom.strand_range(s);
        for i in r.clone() {
            let (p, c) = (groom.points[i], groom.colors[i]);
            let (a, b) = if i + 1 < r.end {
                (p, groom.points[i + 1])
            } else {
                (groom.points[i - 1], p)
            };
            let t = (b - a).normalize_or_zero();
            out.push(StrandVertex {
                position: p.to_array(),
                color: [
                    unorm8(c.x),
                    unorm8(c.y),
                    unorm8(c.z),
                    unorm8(1.0 - groom.transparency[i]),
                ],
                tangent: [snorm8(t.x), snorm8(t.y), snorm8(t.z), 0],
            });
        }
    }
    out
}

/// Line-strip indices for all strands, separated by the restart index.
pub fn strip_indices(groom: &Groom) -> Vec<u32> {
    let mut out = Vec::with_capacity(groom.point_count() + groom.strand_count());
    for s in 0..groom.strand_count() {
        out.extend(groom.strand_range(s).map(|i| i as u32));
        out.push(RESTART);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn two_strands() -> Groom {
        Groom {
            points: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE],
            strand_offsets: vec![0, 2, 5],
            thickness: vec![1.0; 5],
            transparency: vec![0.0, 0.0, 0.5, 0.5, 1.0],
            colors: vec![Vec3::new(1.0, 0.5, 0.0); 5],
        }
    }

    #[test]
    fn strip_indices_separate_strands_with_restart() {
        assert_eq!(
            strip_indices(&two_strands()),
            vec![0, 1, RESTART, 2, 3, 4, RESTART]
        );
    }

    #[test]
    fn vertices_carry_color_and_opacity() {
        let v = strand_vertices(&two_strands());
        assert_eq!(std::mem::size_of::<StrandVertex>(), 20);
        assert_eq!(v[0].tangent, [127, 0, 0, 0]);
        assert_eq!(
            v[1].tangent,
            [127, 0, 0, 0],
            "the tip takes the arriving segment"
        );
        assert_eq!(v[0].color, [255, 128, 0, 255]);
        assert_eq!(v[2].color[3], 128);
        assert_eq!(v[4].color[3], 0);
    }
}
