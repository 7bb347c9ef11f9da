//! The shading probe (`glsl/probes/shading.comp`): hair shading evaluated on the GPU for a
//! list of cases, and the comparison with the f64 CPU reference (`tests/shading.rs`,
//! `tests/scattering.rs`).
//!
//! GPU vs CPU: per channel |gpu - cpu| <= 1e-3 * max(|cpu|, 1e-3), i.e. 0.1% relative with an
//! absolute floor of 1e-6 where the value is ~0. Both sides evaluate the same f32 inputs.

use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Vec4};
use vkhair::gpu::{shaders, vk, Binding, BindingResource, Buffer, Context, DescriptorSet};
use vkhair::gpu::{MemoryLocation, Pipeline};
use vkhair::render::shading::scattering;
use vkhair::render::shading::volume_color::{self, VolumeTable};
use vkhair::render::shading::{self, HairShadingParams, ShadingModel};

pub const REL_TOL: f64 = 1e-3;
pub const FLOOR: f64 = 1e-3;

/// Mirrors `ProbeCase` in the probe shader (std430, 96 bytes): T (w: strand shift), N, L, V and
/// color, then (model index, params index, 1 for `marschner_scattered`, 0); a scattered case
/// carries the fibers toward the light in N.w and the direct fraction of the light in L.w.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct ProbeCase(pub [Vec4; 5], pub [u32; 4]);

/// One evaluation of `model` with `params[params]` on T, N, L, V, color and a strand shift.
pub fn case(model: ShadingModel, params: u32, vectors: [DVec3; 5], shift: f64) -> ProbeCase {
    let mut v = vectors.map(|d| d.as_vec3().extend(0.0));
    v[0].w = shift as f32;
    ProbeCase(v, [model.index(), params, 0, 0])
}

/// One evaluation of `marschner_scattered` with `params[params]` on T, L, V and color, with
/// `hairs` fibers toward the light and the fraction `direct` of the light unblocked.
pub fn scattered_case(
    params: u32,
    [t, l, v, color]: [DVec3; 4],
    hairs: f64,
    direct: f64,
) -> ProbeCase {
    let mut c = case(
        ShadingModel::Marschner,
        params,
        [t, DVec3::ZERO, l, v, color],
        0.0,
    );
    c.0[1].w = hairs as f32;
    c.0[2].w = direct as f32;
    c.1[2] = 1;
    c
}

/// One lookup of the fiber color whose volume has color `color` in `params[params]`'s table
/// (`HAIR_FIBER_COLOR`, `volume_color::fiber_color`).
pub fn fiber_color_case(params: u32, color: DVec3) -> ProbeCase {
    let mut c = case(ShadingModel::Marschner, params, [DVec3::ZERO; 5], 0.0);
    c.0[4] = color.as_vec3().extend(0.0);
    c.1[2] = 2;
    c
}

impl ProbeCase {
    /// The CPU reference on exactly the f32 values the GPU gets.
    pub fn cpu(&self, params: &[HairShadingParams]) -> DVec3 {
        if self.1[2] == 2 {
            let table = volume_color::table(&params[self.1[1] as usize]);
            let c = self.0[4].truncate().as_dvec3();
            return volume_color::fiber_color(&table, c);
        }
        self.cpu_with(params, &[])
    }

    /// [`ProbeCase::cpu`] with `tables[i]` = `volume_color::table(&params[i])` made once by
    /// the caller (a lookup case would otherwise invert the model again).
    pub fn cpu_with(&self, params: &[HairShadingParams], tables: &[VolumeTable]) -> DVec3 {
        let [t, n, l, v, c] = self.0.map(|v| v.truncate().as_dvec3());
        if self.1[2] == 2 {
            return volume_color::fiber_color(&tables[self.1[1] as usize], c);
        }
        if self.1[2] == 1 {
            let (hairs, direct) = (self.0[1].w as f64, self.0[2].w as f64);
            let p = &params[self.1[1] as usize];
            return scattering::marschner_scattered(p, t, l, v, c, hairs, direct);
        }
        let model = ShadingModel::ALL[self.1[0] as usize];
        shading::shade(
            model,
            &params[self.1[1] as usize],
            t,
            n,
            l,
            v,
            c,
            self.0[0].w as f64,
        )
    }
}

/// Runs the probe shader over `cases`.
pub fn gpu(ctx: &Context, params: &[HairShadingParams], cases: &[ProbeCase]) -> Vec<DVec3> {
    let usage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let input = Buffer::with_data(ctx, "probe cases", bytemuck::cast_slice(cases), usage).unwrap();
    let p = Buffer::with_data(ctx, "probe params", bytemuck::cast_slice(params), usage).unwrap();
    let tables: Vec<_> = params.iter().map(volume_color::table).collect();
    let t = Buffer::with_data(ctx, "probe tables", bytemuck::cast_slice(&tables), usage).unwrap();
    let size = cases.len() as u64 * 16;
    let out = Buffer::new(ctx, "probe results", size, usage, MemoryLocation::GpuToCpu).unwrap();
    let stages = vk::ShaderStageFlags::COMPUTE;
    let bind = |binding, buf| Binding {
        binding,
        stages,
        resource: BindingResource::StorageBuffer(buf),
    };
    let bindings = [bind(0, &input), bind(1, &p), bind(2, &out), bind(3, &t)];
    let set = DescriptorSet::new(ctx, &bindings).unwrap();
    let pipeline = Pipeline::compute(ctx, shaders::PROBES_SHADING_COMP, &[&set], 4).unwrap();
    let count = cases.len() as u32;
    ctx.submit_and_wait(|cmd| {
        cmd.bind_pipeline(&pipeline);
        cmd.bind_descriptor_set(&pipeline, 0, &set);
        cmd.push_constants(&pipeline, bytemuck::bytes_of(&count));
        cmd.dispatch(count.div_ceil(64), 1, 1);
        cmd.buffer_writes_barrier();
        Ok(())
    })
    .unwrap();
    let bytes = out.read().unwrap();
    let rgb = |c: &[u8]| {
        bytemuck::pod_read_unaligned::<Vec4>(c)
            .truncate()
            .as_dvec3()
    };
    bytes[..size as usize].chunks_exact(16).map(rgb).collect()
}

pub fn rel_err(g: DVec3, c: DVec3) -> f64 {
    ((g - c).abs() / c.abs().max(DVec3::splat(FLOOR))).max_element()
}

/// Checks GPU against CPU (and both finite) on every case; returns the largest relative error.
pub fn check(what: &str, p: &[HairShadingParams], cases: &[ProbeCase], gpu: &[DVec3]) -> f64 {
    let tables: Vec<_> = p.iter().map(volume_color::table).collect();
    let mut worst = (0.0, 0);
    for (i, (c, g)) in cases.iter().zip(gpu).enumerate() {
        let cpu = c.cpu_with(p, &tables);
        assert!(
            g.is_finite() && cpu.is_finite(),
            "{what}: {c:?}: gpu {g}, cpu {cpu}"
        );
        let e = rel_err(*g, cpu);
        if e > worst.0 {
            worst = (e, i);
        }
    }
    let ((e, i), n) = (worst, cases.len());
    eprintln!("{what}: {n} cases, max relative error {e:.3e}");
    let (c, g, cpu) = (&cases[i], gpu[i], cases[i].cpu_with(p, &tables));
    assert!(
        e <= REL_TOL,
        "{what}: gpu {g} vs cpu {cpu} (error {e:.3e}) for {c:?}"
    );
    e
}
