//! Rendering into the light's maps: each map is sampled between passes (`ShaderRead`), cleared
//! when a pass draws into it, and sampled again after.

use crate::gpu::{vk, Attachment, Cmd, Image, ImageUse, Load};

/// Records `draw` into the depth map `image`, cleared to the far plane. Its old contents are
/// discarded, but the discard still waits for the previous frame's reads.
pub(crate) fn depth(cmd: &Cmd, image: &Image, draw: impl FnOnce()) {
    let clear = vk::ClearValue {
        depth_stencil: vk::ClearDepthStencilValue {
            depth: 1.0,
            stencil: 0,
        },
    };
    cmd.discard(image, ImageUse::ShaderRead, ImageUse::DepthAttachment);
    cmd.begin_rendering(
        &[],
        Some(&Attachment {
            image,
            load: Load::Clear(clear),
            store: true,
            resolve: None,
        }),
    );
    draw();
    cmd.end_rendering();
    cmd.transition(image, ImageUse::DepthAttachment, ImageUse::ShaderRead);
}

/// Records `draw` into the color map `image`, cleared to zero (as [`depth`] does for depth).
pub(crate) fn color(cmd: &Cmd, image: &Image, draw: impl FnOnce()) {
    let clear = vk::ClearValue {
        color: vk::ClearColorValue { float32: [0.0; 4] },
    };
    cmd.discard(image, ImageUse::ShaderRead, ImageUse::ColorAttachment);
    cmd.begin_rendering(
        &[Attachment {
            image,
            load: Load::Clear(clear),
            store: true,
            resolve: None,
        }],
        None,
    );
    draw();
    cmd.end_rendering();
    cmd.transition(image, ImageUse::ColorAttachment, ImageUse::ShaderRead);
}
