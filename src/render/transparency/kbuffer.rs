//! The k-buffer transparency mode's memory (TressFX's per-pixel linked lists): a head-pointer
//! image (R32UI, one list head per pixel, `KBUFFER_END` when empty), a pool of nodes (16 bytes:
//! rgb and alpha as half floats, the window depth, the next node) and a counter of the nodes
//! asked for. The hair pass's fragment shaders take a node with an atomic add on the counter
//! and push it onto their pixel's list with an atomic exchange on the head
//! (`glsl/common/kbuffer.glsl`); `render::oit_pass` resolves the lists. A fragment that finds
//! the pool used up is dropped: the counter still counts it, so `asked - capacity` fragments
//! were lost ([`KBufferStats`]).
//!
//! The bindings join the renderer's frame set (binding 5 on, [`KBuffer::bindings`]), so every
//! hair pipeline reads them at the same set whatever its own sets are. The lists are rebuilt
//! each frame: [`KBuffer::clear`] empties the heads and the counter after the previous frame's
//! resolve has read them.

use crate::gpu::{
    vk, Binding, BindingResource, Buffer, Cmd, Context, Image, ImageDesc, ImageUse, MemoryLocation,
    Result,
};

/// Fragments per pixel the resolve sorts and blends exactly, nearest first (the rest are
/// blended order-independently under them). Mirrors `KBUFFER_K` in `glsl/common/kbuffer.glsl`.
pub const KBUFFER_K: usize = 8;
/// Bytes of one node (`uvec4` in the shaders).
pub const NODE_BYTES: u64 = 16;
/// The node pool's default size: nodes per pixel of the frame (about TressFX's average).
pub const DEFAULT_NODES_PER_PIXEL: u32 = 8;
/// The most nodes per pixel a pool may have (`--kbuffer-nodes`).
pub const MAX_NODES_PER_PIXEL: u32 = 64;
/// The head of an empty list (`KBUFFER_END` in the shaders).
pub const KBUFFER_END: u32 = u32::MAX;
/// The frame-set binding of the heads; the nodes and the counter follow it.
pub const FIRST_BINDING: u32 = 5;

/// What a frame put into the k-buffer (read back after it completed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KBufferStats {
    /// Nodes the hair fragments asked for (one per fragment that passed the depth test).
    pub asked: u64,
    /// Nodes in the pool.
    pub capacity: u64,
    /// Bytes of the heads, the nodes and the counter.
    pub bytes: u64,
}

impl KBufferStats {
    /// Fragments dropped because the pool was used up.
    pub fn dropped(&self) -> u64 {
        self.asked.saturating_sub(self.capacity)
    }
}

/// The k-buffer's per-pixel lists: heads, node pool and counter.
pub struct KBuffer {
    heads: Image,
    nodes: Buffer,
    /// One u32: the nodes asked for this frame. Host visible, for [`KBuffer::stats`].
    counter: Buffer,
    capacity: u64,
}

impl KBuffer {
    /// Lists for frames up to `width` x `height` with `nodes_per_pixel` nodes per pixel in the
    /// pool (an error naming the limit when the pool is larger than the device binds).
    pub fn new(ctx: &Context, width: u32, height: u32, nodes_per_pixel: u32) -> Result<KBuffer> {
        let heads = Image::new(
            ctx,
            "k-buffer heads",
            ImageDesc::new(
                width,
                height,
                vk::Format::R32_UINT,
                vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_DST,
            ),
        )?;
        let capacity = width as u64 * height as u64 * nodes_per_pixel.max(1) as u64;
        let nodes = Buffer::new(
            ctx,
            "k-buffer nodes",
            capacity * NODE_BYTES,
            vk::BufferUsageFlags::STORAGE_BUFFER,
            MemoryLocation::GpuOnly,
        )?;
        let counter = Buffer::new(
            ctx,
            "k-buffer counter",
            4,
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        log::info!(
            "k-buffer: {width} x {height} heads, {capacity} nodes ({nodes_per_pixel} per pixel), \
             {:.1} MiB",
            bytes(width, height, capacity) as f64 / (1 << 20) as f64
        );
        Ok(KBuffer {
            heads,
            nodes,
            counter,
            capacity,
        })
    }

    /// The largest frame the heads cover (fragments outside it are dropped).
    pub fn extent(&self) -> vk::Extent2D {
        self.heads.extent()
    }

    /// Frame-set bindings 5 (heads), 6 (nodes), 7 (counter), fragment stage.
    pub fn bindings(&self) -> [Binding<'_>; 3] {
        let stages = vk::ShaderStageFlags::FRAGMENT;
        [
            Binding {
                binding: FIRST_BINDING,
                stages,
                resource: BindingResource::StorageImage(&self.heads),
            },
            Binding {
                binding: FIRST_BINDING + 1,
                stages,
                resource: BindingResource::StorageBuffer(&self.nodes),
            },
            Binding {
                binding: FIRST_BINDING + 2,
                stages,
                resource: BindingResource::StorageBuffer(&self.counter),
            },
        ]
    }

    /// Empties the lists for a new frame (outside any rendering scope): after the previous
    /// frame's fragment shaders (its hair pass and resolve) are done with the heads, nodes and
    /// counter, the heads are set to `KBUFFER_END` and the counter to 0, visible to this
    /// frame's hair fragments.
    pub fn clear(&self, cmd: &Cmd) {
        use vk::{AccessFlags2 as A, PipelineStageFlags2 as S};
        let storage = A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE;
        // The nodes and the counter (buffers) are in no layout: a memory barrier orders the
        // previous frame's reads and atomics before this frame's fill and node writes.
        cmd.memory_barrier(
            (S::FRAGMENT_SHADER, storage),
            (
                S::ALL_TRANSFER | S::FRAGMENT_SHADER,
                A::TRANSFER_WRITE | storage,
            ),
        );
        cmd.discard(&self.heads, ImageUse::Storage, ImageUse::TransferDst);
        cmd.clear_color_u32(&self.heads, KBUFFER_END);
        cmd.fill_buffer(&self.counter, 0, 4, 0);
        cmd.transition(&self.heads, ImageUse::TransferDst, ImageUse::Storage);
        cmd.memory_barrier(
            (S::ALL_TRANSFER, A::TRANSFER_WRITE),
            (S::FRAGMENT_SHADER, storage),
        );
    }

    /// Between the hair pass and the resolve (outside rendering): the lists the hair
    /// fragments wrote are visible to the resolve's reads, and the counter to the host.
    pub fn written(&self, cmd: &Cmd) {
        use vk::{AccessFlags2 as A, PipelineStageFlags2 as S};
        cmd.memory_barrier(
            (S::FRAGMENT_SHADER, A::SHADER_STORAGE_WRITE),
            (
                S::FRAGMENT_SHADER | S::HOST,
                A::SHADER_STORAGE_READ | A::HOST_READ,
            ),
        );
    }

    /// The last completed frame's use of the pool (the GPU must be idle or past that frame).
    pub fn stats(&self) -> Result<KBufferStats> {
        let bytes_read = self.counter.read()?;
        let asked = u32::from_le_bytes(bytes_read[..4].try_into().expect("4-byte counter"));
        let e = self.extent();
        Ok(KBufferStats {
            asked: asked as u64,
            capacity: self.capacity,
            bytes: bytes(e.width, e.height, self.capacity),
        })
    }

    /// Bytes of the heads, the nodes and the counter.
    pub fn bytes(&self) -> u64 {
        let e = self.extent();
        bytes(e.width, e.height, self.capacity)
    }
}

fn bytes(width: u32, height: u32, capacity: u64) -> u64 {
    width as u64 * height as u64 * 4 + capacity * NODE_BYTES + 4
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_is_the_heads_the_pool_and_the_counter() {
        // 1280 x 720 at 8 nodes a pixel: 3.5 MiB of heads, 112.5 MiB of nodes.
        let b = bytes(1280, 720, 1280 * 720 * 8);
        assert_eq!(b, 1280 * 720 * (4 + 8 * 16) + 4);
        let s = KBufferStats {
            asked: 10,
            capacity: 4,
            bytes: 0,
        };
        assert_eq!(s.dropped(), 6);
        assert_eq!(KBufferStats { asked: 3, ..s }.dropped(), 0);
    }
}
