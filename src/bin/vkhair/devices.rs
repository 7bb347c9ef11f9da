//! `vkhair devices`: every Vulkan device, the version vkhair uses it as, its driver, and which
//! techniques and shadow modes it can run (and why not), before anything is rendered.

use anyhow::Result;
use clap::Args;
use vkhair::gpu::{list_devices, DeviceInfo, Via, VulkanCap};
use vkhair::render::{ShadowMode, Technique};

#[derive(Args)]
pub(crate) struct DevicesArgs {
    /// Show the devices as vkhair would use them with `--vulkan` (also VKHAIR_VULKAN).
    #[arg(long, value_parser = vkhair::cli::parse_vulkan)]
    vulkan: Option<VulkanCap>,
}

pub(crate) fn devices(args: &DevicesArgs) -> Result<()> {
    let cap = match args.vulkan {
        Some(c) => c,
        None => VulkanCap::from_arg_or_env(None)?,
    };
    for d in list_devices(&cap)? {
        print!("{}", describe(d.index, &d.info, &cap));
    }
    Ok(())
}

fn via(v: Via, core: &str, ext: &str, fallback: &str) -> String {
    match v {
        Via::Core => format!("{core} (core)"),
        Via::Extension => format!("{core} ({ext})"),
        Via::Fallback => fallback.to_string(),
    }
}

/// The text block of one device.
fn describe(index: usize, info: &DeviceInfo, cap: &VulkanCap) -> String {
    let yes_no = |missing: Option<&str>| match missing {
        None => "yes".to_string(),
        Some(f) => format!("no (lacks {f})"),
    };
    let mut out = format!(
        "{index}: {} ({})\n   Vulkan {} reported, used as {}{}\n   driver: {} {}\n",
        info.name,
        info.device_type,
        info.api_version,
        info.vulkan,
        match cap.version {
            Some(_) => format!(" (--vulkan {cap})"),
            None => String::new(),
        },
        info.driver_name,
        info.driver_info,
    );
    if let Some(why) = &info.unusable {
        out.push_str(&format!("   unusable: {why}\n"));
        return out;
    }
    out.push_str(&format!(
        "   rendering: {}; barriers: {}\n",
        via(
            info.rendering,
            "dynamic rendering",
            "VK_KHR_dynamic_rendering",
            "render passes (no dynamic rendering)"
        ),
        via(
            info.synchronization,
            "synchronization2",
            "VK_KHR_synchronization2",
            "vkCmdPipelineBarrier (no synchronization2)"
        ),
    ));
    out.push_str("   techniques:");
    for t in Technique::ALL {
        out.push_str(&format!(" {t}: {},", yes_no(t.required_feature(info))));
    }
    out.pop();
    out.push_str("\n   shadows:");
    for m in ShadowMode::ALL {
        out.push_str(&format!(" {m}: {},", yes_no(m.required_feature(info))));
    }
    out.pop();
    let optional = [
        (info.msaa4, "4x MSAA", "--msaa 1 only"),
        (info.timestamps, "timestamps", "no `vkhair bench` timings"),
        (
            info.pipeline_statistics,
            "pipeline statistics",
            "no invocation counters",
        ),
        (info.fill_mode_non_solid, "wireframe", "no wireframe"),
        (
            info.fragment_stores,
            "k-buffer transparency",
            "no `--transparency kbuffer`",
        ),
        (
            info.smooth_lines,
            "smooth lines",
            "aliased lines only (no smoothLines)",
        ),
    ];
    out.push_str("\n   also:");
    for (have, what, without) in optional {
        if have {
            out.push_str(&format!(" {what},"));
        } else {
            out.push_str(&format!(" {without},"));
        }
    }
    out.pop();
    out.push('\n');
    out
}
