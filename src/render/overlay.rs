//! A text overlay drawn over the finished frame, before it is blitted to the window: a
//! built-in 8x8 bitmap font in a storage buffer and one instanced quad per glyph.
//!
//! Screenshots taken with the overlay on include it; comparisons with offscreen renders must
//! turn it off (`vkhair view --no-overlay`).

use crate::gpu::{
    shaders, vk, Attachment, Binding, BindingResource, BlendMode, Buffer, Cmd, Context,
    DescriptorSet, GraphicsPipelineDesc, Image, ImageUse, Load, MemoryLocation, Pipeline, Result,
    ShaderStage,
};
use bytemuck::{Pod, Zeroable};

/// Printable ASCII, `' '` to `'~'`, from font8x8 by Daniel Hepper (public domain, after the IBM
/// PC BIOS font). Each glyph is 8 rows, row r in byte r (top row in the low byte), bit 7 of a
/// row is its leftmost pixel.
const FONT: [u64; 95] = [
    0x0000000000000000,
    0x00180018183c3c18,
    0x0000000000006c6c,
    0x006c6cfe6cfe6c6c,
    0x0030f80c78c07c30,
    0x00c6663018ccc600,
    0x0076ccdc76386c38,
    0x0000000000c06060,
    0x0018306060603018,
    0x0060301818183060,
    0x0000663cff3c6600,
    0x00003030fc303000,
    0x6030300000000000,
    0x00000000fc000000,
    0x0030300000000000,
    0x0080c06030180c06,
    0x007ce6f6decec67c,
    0x00fc303030307030,
    0x00fccc60380ccc78,
    0x0078cc0c380ccc78,
    0x001e0cfecc6c3c1c,
    0x0078cc0c0cf8c0fc,
    0x0078ccccf8c06038,
    0x00303030180cccfc,
    0x0078cccc78cccc78,
    0x0070180c7ccccc78,
    0x0030300000303000,
    0x6030300000303000,
    0x00183060c0603018,
    0x0000fc0000fc0000,
    0x006030180c183060,
    0x00300030180ccc78,
    0x0078c0dededec67c,
    0x00ccccfccccc7830,
    0x00fc66667c6666fc,
    0x003c66c0c0c0663c,
    0x00f86c6666666cf8,
    0x00fe6268786862fe,
    0x00f06068786862fe,
    0x003e66cec0c0663c,
    0x00ccccccfccccccc,
    0x0078303030303078,
    0x0078cccc0c0c0c1e,
    0x00e6666c786c66e6,
    0x00fe6662606060f0,
    0x00c6c6d6fefeeec6,
    0x00c6c6cedef6e6c6,
    0x00386cc6c6c66c38,
    0x00f060607c6666fc,
    0x001c78dccccccc78,
    0x00e6666c7c6666fc,
    0x0078cc1c70e0cc78,
    0x007830303030b4fc,
    0x00fccccccccccccc,
    0x003078cccccccccc,
    0x00c6eefed6c6c6c6,
    0x00c66c38386cc6c6,
    0x0078303078cccccc,
    0x00fe6632188cc6fe,
    0x0078606060606078,
    0x0002060c183060c0,
    0x0078181818181878,
    0x00000000c66c3810,
    0xff00000000000000,
    0x0000000000183030,
    0x0076cc7c0c780000,
    0x00dc66667c6060e0,
    0x0078ccc0cc780000,
    0x0076cccc7c0c0c1c,
    0x0078c0fccc780000,
    0x00f06060f0606c38,
    0xf80c7ccccc760000,
    0x00e66666766c60e0,
    0x0078303030700030,
    0x78cccc0c0c0c000c,
    0x00e66c786c6660e0,
    0x0078303030303070,
    0x00c6d6fefecc0000,
    0x00ccccccccf80000,
    0x0078cccccc780000,
    0xf0607c6666dc0000,
    0x1e0c7ccccc760000,
    0x00f0606676dc0000,
    0x00f80c78c07c0000,
    0x00183430307c3010,
    0x0076cccccccc0000,
    0x003078cccccc0000,
    0x006cfefed6c60000,
    0x00c66c386cc60000,
    0xf80c7ccccccc0000,
    0x00fc643098fc0000,
    0x001c3030e030301c,
    0x0018181800181818,
    0x00e030301c3030e0,
    0x000000000000dc76,
];

/// Glyph cell size in pixels at scale 1 (glyphs touch: the font has its own spacing).
pub const GLYPH_PX: u32 = 8;
/// `Quad::glyph` of a solid box (panel backgrounds).
const SOLID: u32 = u32::MAX;
/// Quads the per-frame buffer holds; text beyond it is dropped.
pub const MAX_QUADS: usize = 8192;

/// One quad as `glsl/overlay/text.vert` reads it (std430, 32 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Quad {
    /// Top-left corner, pixels from the target's top-left.
    pub pos: [f32; 2],
    /// Pixels.
    pub size: [f32; 2],
    /// Character - 32, or `SOLID`.
    pub glyph: u32,
    /// Linear RGBA8, r in the low byte.
    pub color: u32,
    pub _pad: [u32; 2],
}

/// One line of text and its linear RGBA color.
#[derive(Debug, Clone, PartialEq)]
pub struct TextLine {
    pub text: String,
    pub color: [f32; 4],
}

impl TextLine {
    pub fn new(text: impl Into<String>, color: [f32; 4]) -> TextLine {
        TextLine {
            text: text.into(),
            color,
        }
    }
}

/// A block of lines on a translucent background box.
#[derive(Debug, Clone, PartialEq)]
pub struct TextPanel {
    /// Top-left corner, pixels.
    pub x: f32,
    pub y: f32,
    /// Integer pixel scale of the 8x8 glyphs (1 = 8 px).
    pub scale: u32,
    pub lines: Vec<TextLine>,
    /// Linear RGBA; alpha 0 draws no box.
    pub background: [f32; 4],
}

fn pack(c: [f32; 4]) -> u32 {
    let b = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u32;
    b(c[0]) | b(c[1]) << 8 | b(c[2]) << 16 | b(c[3]) << 24
}

/// Padding around a panel's text and extra space between lines, in glyph pixels (× scale).
const PAD: f32 = 4.0;
const LINE_GAP: f32 = 2.0;

/// Pixel size (width, height) of a panel, background included.
pub fn panel_size(panel: &TextPanel) -> (f32, f32) {
    let s = panel.scale.max(1) as f32;
    let cols = panel
        .lines
        .iter()
        .map(|l| l.text.chars().count())
        .max()
        .unwrap_or(0) as f32;
    let rows = panel.lines.len() as f32;
    let w = cols * GLYPH_PX as f32 * s + 2.0 * PAD * s;
    let h = rows * (GLYPH_PX as f32 + LINE_GAP) * s - LINE_GAP * s + 2.0 * PAD * s;
    (w, h.max(2.0 * PAD * s))
}

/// The quads of `panels`, background boxes before their text; spaces draw nothing and
/// characters outside printable ASCII draw as `?`.
pub fn layout(panels: &[TextPanel]) -> Vec<Quad> {
    let mut quads = Vec::new();
    for p in panels.iter().filter(|p| !p.lines.is_empty()) {
        let s = p.scale.max(1) as f32;
        let cell = GLYPH_PX as f32 * s;
        if p.background[3] > 0.0 {
            let (w, h) = panel_size(p);
            quads.push(Quad {
                pos: [p.x, p.y],
                size: [w, h],
                glyph: SOLID,
                color: pack(p.background),
                _pad: [0; 2],
            });
        }
        for (row, line) in p.lines.iter().enumerate() {
            let y = p.y + PAD * s + row as f32 * (GLYPH_PX as f32 + LINE_GAP) * s;
            for (col, ch) in line.text.chars().enumerate() {
                let code = if (' '..='~').contains(&ch) {
                    ch as u32
                } else {
                    '?' as u32
                };
                if code == ' ' as u32 {
                    continue;
                }
                let x = p.x + PAD * s + col as f32 * cell;
                quads.push(Quad {
                    pos: [x, y],
                    size: [cell, cell],
                    glyph: code - 32,
                    color: pack(line.color),
                    _pad: [0; 2],
                });
            }
        }
    }
    quads.truncate(MAX_QUADS);
    quads
}

pub struct OverlayPass {
    pipeline: Pipeline,
    set: DescriptorSet,
    /// Host-visible, rewritten by `set_panels` between frames.
    quads: Buffer,
    _font: Buffer,
    count: u32,
}

impl OverlayPass {
    /// A pass drawing into single-sample images of `color_format` (the render target's output).
    pub fn new(ctx: &Context, color_format: vk::Format) -> Result<OverlayPass> {
        let font = Buffer::with_data(
            ctx,
            "overlay font",
            bytemuck::cast_slice(&FONT),
            vk::BufferUsageFlags::STORAGE_BUFFER,
        )?;
        let quads = Buffer::new(
            ctx,
            "overlay quads",
            (MAX_QUADS * std::mem::size_of::<Quad>()) as u64,
            vk::BufferUsageFlags::STORAGE_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        let set = DescriptorSet::new(
            ctx,
            &[
                Binding {
                    binding: 0,
                    stages: vk::ShaderStageFlags::FRAGMENT,
                    resource: BindingResource::StorageBuffer(&font),
                },
                Binding {
                    binding: 1,
                    stages: vk::ShaderStageFlags::VERTEX,
                    resource: BindingResource::StorageBuffer(&quads),
                },
            ],
        )?;
        let stages = [
            (ShaderStage::Vertex, shaders::OVERLAY_TEXT_VERT),
            (ShaderStage::Fragment, shaders::OVERLAY_TEXT_FRAG),
        ];
        let mut desc = GraphicsPipelineDesc::new("overlay text", &stages);
        desc.depth_test = false;
        desc.depth_write = false;
        desc.blend = BlendMode::Alpha;
        desc.color_formats = std::slice::from_ref(&color_format);
        let set_ref = &set;
        desc.sets = std::slice::from_ref(&set_ref);
        desc.push_constant_size = 8;
        let pipeline = Pipeline::graphics(ctx, &desc)?;
        Ok(OverlayPass {
            pipeline,
            set,
            quads,
            _font: font,
            count: 0,
        })
    }

    /// Replaces the text. The GPU must not be reading the quads (call it after the previous
    /// frame's fence, as `Swapchain::frame`'s recording closure runs).
    pub fn set_panels(&mut self, panels: &[TextPanel]) -> Result<()> {
        let quads = layout(panels);
        self.quads.write(0, bytemuck::cast_slice(&quads))?;
        self.count = quads.len() as u32;
        Ok(())
    }

    /// Draws the text into `target`, which is in `ColorAttachment` use (as
    /// `Renderer::render_frame` leaves its output) and stays so.
    pub fn record(&self, cmd: &Cmd, target: &Image) {
        if self.count == 0 {
            return;
        }
        // Make the frame's color (or resolve) writes visible to blending.
        cmd.transition(target, ImageUse::ColorAttachment, ImageUse::ColorAttachment);
        cmd.begin_rendering(
            &[Attachment {
                image: target,
                load: Load::Keep,
                store: true,
                resolve: None,
            }],
            None,
        );
        let e = target.extent();
        let inv = [1.0 / e.width.max(1) as f32, 1.0 / e.height.max(1) as f32];
        cmd.bind_pipeline(&self.pipeline);
        cmd.bind_descriptor_set(&self.pipeline, 0, &self.set);
        cmd.push_constants(&self.pipeline, bytemuck::cast_slice(&inv));
        cmd.draw(6, self.count, 0, 0);
        cmd.end_rendering();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glyph_rows(c: char) -> [u8; 8] {
        FONT[c as usize - 32].to_le_bytes()
    }

    #[test]
    fn quad_matches_the_std430_layout() {
        assert_eq!(std::mem::size_of::<Quad>(), 32);
        assert_eq!(std::mem::offset_of!(Quad, glyph), 16);
        assert_eq!(std::mem::offset_of!(Quad, color), 20);
    }

    #[test]
    fn font_has_the_expected_shapes() {
        assert_eq!(glyph_rows(' '), [0; 8]);
        // 'A': a two-pixel-wide apex on the top row, flat bottom row empty.
        assert_eq!(glyph_rows('A')[0], 0b0011_0000);
        assert_eq!(glyph_rows('A')[7], 0);
        // '_' has pixels on its bottom row only.
        assert_eq!(glyph_rows('_'), [0, 0, 0, 0, 0, 0, 0, 0xff]);
        assert!(
            FONT.iter().skip(1).all(|&g| g != 0),
            "every printable glyph but space has pixels"
        );
    }

    #[test]
    fn layout_places_glyphs_on_a_grid_after_the_background() {
        let panel = TextPanel {
            x: 10.0,
            y: 20.0,
            scale: 2,
            lines: vec![
                TextLine::new("A b", [1.0; 4]),
                TextLine::new("\u{e9}", [1.0, 0.0, 0.0, 1.0]),
            ],
            background: [0.0, 0.0, 0.0, 0.5],
        };
        let q = layout(std::slice::from_ref(&panel));
        // Background + 'A' + 'b' (space skipped) + '?' for the non-ASCII character.
        assert_eq!(q.len(), 4);
        assert_eq!(q[0].glyph, SOLID);
        assert_eq!(q[0].size, [3.0 * 16.0 + 16.0, 2.0 * 20.0 - 4.0 + 16.0]);
        assert_eq!(q[1].pos, [18.0, 28.0]);
        assert_eq!(q[1].glyph, 'A' as u32 - 32);
        assert_eq!(q[2].pos, [18.0 + 32.0, 28.0]);
        assert_eq!(q[3].glyph, '?' as u32 - 32);
        assert_eq!(q[3].pos[1], 28.0 + 20.0);
        assert_eq!(q[3].color, 0xff00_00ff);
    }

    #[test]
    fn empty_panels_draw_nothing() {
        let p = TextPanel {
            x: 0.0,
            y: 0.0,
            scale: 1,
            lines: vec![],
            background: [0.0, 0.0, 0.0, 1.0],
        };
        assert!(layout(&[p]).is_empty());
    }
}
