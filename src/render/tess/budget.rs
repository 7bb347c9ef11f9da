//! Whether the tessellated hair of a `--strands` count fits the device and the host, checked
//! from the plan (a few numbers per guide) before any strand is made or any memory allocated,
//! so a huge count is a one-line error naming the resource, its size and the limit instead of
//! an abort, an out-of-memory kill or a driver failure halfway through.

use crate::gpu::{vk, Context, GpuError, MemoryLimits};
use crate::hair::follow::GuideSet;
use crate::hair::follow_groom::FollowStrands;
use crate::render::strands::StrandSettings;
use crate::render::tess::layout::{tess_plan, PatchOutput, TessPlan, LAVAPIPE_MAX_TES_VERTICES};

/// Bytes of one patch-table entry (`[u32; 4]`).
const PATCH_BYTES: u64 = 16;

/// Host memory lavapipe itself takes per tessellated follow-strand segment while it draws
/// (the evaluation and geometry stages' outputs and the binned ribbon triangles), from Mesa
/// 22.3's peak resident memory at two strand counts less vkhair's own buffers
/// (`docs/performance.md`, memory), rounded up. Other drivers keep this on the GPU, inside
/// their own memory; nothing is estimated for them.
const LAVAPIPE_BYTES_PER_SEGMENT: u64 = 320;

/// What building a plan of `strands` takes, bytes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TessFootprint {
    pub strands: u64,
    /// Device buffers that grow with the strand count (offsets, colors, patch tables).
    pub device: u64,
    /// The largest one-off staging copy made while uploading them.
    pub staging: u64,
    /// CPU copies: the encoded strands and the patch tables (kept for recording).
    pub host: u64,
    /// The driver's own memory while drawing (lavapipe only).
    pub driver: u64,
}

/// Checks the hair that `params` asks for against `ctx`'s limits and the host's free memory.
pub fn check(ctx: &Context, guides: &GuideSet, params: &StrandSettings) -> Result<(), GpuError> {
    // Shaded ribbons cut strands into the most patches: the largest patch table.
    let plan = tess_plan(guides, params, PatchOutput::Ribbons);
    let info = ctx.info();
    let lavapipe = max_tes_vertices(ctx) != u64::MAX;
    let (buffers, images, _) = ctx.memory_stats();
    check_plan(
        &plan,
        guides.points_per_guide,
        &info.memory,
        lavapipe,
        buffers + images,
        host_available(),
    )
}

/// [`check`] on plain numbers: `in_use` device bytes already allocated, `host` bytes of host
/// memory available (`None`: unknown, not checked).
pub fn check_plan(
    plan: &TessPlan,
    points_per_guide: usize,
    limits: &MemoryLimits,
    lavapipe: bool,
    in_use: u64,
    host: Option<u64>,
) -> Result<(), GpuError> {
    let strands: u64 = plan
        .each()
        .iter()
        .flat_map(|(_, l)| l.iter())
        .map(|&l| l as u64)
        .sum();
    let per_strand = FollowStrands::bytes_per_strand(points_per_guide);
    let groom: u64 = plan.groom.iter().map(|&l| l as u64).sum();
    // How many strands would fit a limit of `limit` bytes at `bytes_per` each.
    let fits = |limit: u64, bytes_per: u64| limit / bytes_per.max(1);
    let too_large =
        |what: &str, bytes: u64, limit: u64, limit_name: &str, max: u64| GpuError::TooLarge {
            what: format!("{strands} follow strands: {what}"),
            bytes,
            limit,
            limit_name: limit_name.to_string(),
            hint: format!("; this limit allows at most about {max} follow strands (--strands)"),
        };
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let offsets = groom * (points_per_guide as u64 + 2) * 8;
    let mut buffers = vec![
        ("buffer `follow strand offsets`", offsets, groom),
        ("buffer `follow strand colors`", groom * 4, groom),
    ];
    let mut patches_total = 0;
    for (_, lines) in plan.each() {
        let patches = plan.patches(lines);
        patches_total += patches;
        let n: u64 = lines.iter().map(|&l| l as u64).sum();
        buffers.push(("buffer `patch table`", patches * PATCH_BYTES, n));
        // vkCmdDraw takes u32 vertex counts and first vertices: one per patch.
        let vertices = patches;
        if vertices > u32::MAX as u64 {
            let max = fits(u32::MAX as u64, vertices / n.max(1));
            return Err(too_large(
                "the patch vertices of one table",
                vertices,
                u32::MAX as u64,
                "u32 range of vkCmdDraw's vertex index",
                max,
            ));
        }
    }
    for &(name, bytes, n) in &buffers {
        if let Err(GpuError::TooLarge {
            limit, limit_name, ..
        }) = limits.check_buffer(name, bytes, storage)
        {
            let max = fits(limit, bytes / n.max(1));
            return Err(too_large(name, bytes, limit, &limit_name, max));
        }
    }
    let device: u64 = buffers.iter().map(|b| b.1).sum();
    let staging = buffers.iter().map(|b| b.1).max().unwrap_or(0);
    let usable = limits.device_local.saturating_sub(in_use);
    let heap = if limits.budget {
        "device-local memory budget left"
    } else {
        "device-local memory heap left"
    };
    let device_per_strand = (device + staging) / strands.max(1);
    if device + staging > usable {
        let max = fits(usable, device_per_strand);
        return Err(too_large(
            "the hair buffers",
            device + staging,
            usable,
            heap,
            max,
        ));
    }
    let footprint = TessFootprint {
        strands,
        device,
        staging,
        host: groom * per_strand + 2 * patches_total * PATCH_BYTES,
        driver: if lavapipe && limits.host_is_device {
            strands * plan.shape.strand_segments() as u64 * LAVAPIPE_BYTES_PER_SEGMENT
        } else {
            0
        },
    };
    let on_host = footprint.host
        + footprint.driver
        + if limits.host_is_device {
            device + staging
        } else {
            0
        };
    if let Some(available) = host.filter(|&a| on_host > a) {
        let max = fits(available, on_host / strands.max(1));
        let what = if footprint.driver > 0 {
            "the strands, their buffers and the driver's tessellation memory"
        } else {
            "the strands and their patch tables"
        };
        return Err(too_large(
            what,
            on_host,
            available,
            "host memory available",
            max,
        ));
    }
    Ok(())
}

/// The largest tessellated draw the device renders correctly.
pub fn max_tes_vertices(ctx: &Context) -> u64 {
    let info = ctx.info();
    let lavapipe = [&info.name, &info.driver_name]
        .iter()
        .any(|s| s.to_lowercase().contains("llvmpipe"));
    if lavapipe {
        LAVAPIPE_MAX_TES_VERTICES
    } else {
        u64::MAX
    }
}

/// Host memory this process may still take, bytes: `MemAvailable` of `/proc/meminfo`, or less
/// where a cgroup limit leaves less. `None` where neither can be read (not Linux).
pub fn host_available() -> Option<u64> {
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kib = |key: &str| -> Option<u64> {
        let line = meminfo.lines().find(|l| l.starts_with(key))?;
        line.split_whitespace().nth(1)?.parse::<u64>().ok()
    };
    let available = kib("MemAvailable:")? * 1024;
    let read = |p: &str| -> Option<u64> { std::fs::read_to_string(p).ok()?.trim().parse().ok() };
    // cgroup v2, then v1 ("max" or a huge number: no limit).
    let cgroup = [
        ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current"),
        (
            "/sys/fs/cgroup/memory/memory.limit_in_bytes",
            "/sys/fs/cgroup/memory/memory.usage_in_bytes",
        ),
    ]
    .iter()
    .find_map(|(max, current)| Some(read(max)?.saturating_sub(read(current)?)));
    Some(cgroup.map_or(available, |c| c.min(available)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::tess::patch_shape::PatchShape;

    fn lavapipe_limits() -> MemoryLimits {
        MemoryLimits {
            max_storage_buffer_range: 128 << 20,
            max_uniform_buffer_range: 64 << 10,
            max_texel_buffer_elements: 1 << 16,
            max_allocation: 2 << 30,
            device_local: 2 << 30,
            budget: false,
            host_is_device: true,
        }
    }

    fn groom_plan(strands: u32, guides: u32) -> TessPlan {
        TessPlan {
            groom: vec![strands / guides; guides as usize],
            single: Vec::new(),
            multi: Vec::new(),
            // 16-point guides, 30 segments a strand.
            shape: PatchShape::new(16, 30, 64),
        }
    }

    #[test]
    fn a_feasible_count_passes_and_a_huge_one_names_the_binding_limit() {
        let l = lavapipe_limits();
        let ok = check_plan(&groom_plan(400_000, 400), 16, &l, true, 0, Some(16 << 30));
        assert!(ok.is_ok(), "{ok:?}");
        let e = check_plan(&groom_plan(50_000_000, 500), 16, &l, true, 0, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("maxStorageBufferRange") && e.contains("follow strand offsets"));
        // 144 bytes a strand of 18 control points: 932067 fit 128 MiB.
        assert!(e.contains("at most about 932067 follow strands"), "{e}");
    }

    #[test]
    fn the_heap_and_the_host_bound_what_the_ranges_allow() {
        let mut l = lavapipe_limits();
        l.max_storage_buffer_range = u32::MAX as u64;
        l.device_local = 256 << 20;
        let plan = groom_plan(2_000_000, 500);
        let e = check_plan(&plan, 16, &l, true, 0, None).unwrap_err();
        assert!(
            e.to_string().contains("device-local memory heap left"),
            "{e}"
        );
        l.device_local = 8 << 30;
        let e = check_plan(&plan, 16, &l, true, 0, Some(1 << 30)).unwrap_err();
        assert!(e.to_string().contains("host memory available"), "{e}");
        assert!(
            e.to_string().contains("driver's tessellation memory"),
            "{e}"
        );
    }
}
