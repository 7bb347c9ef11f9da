//! Decides, before `shaderc-sys` does, which shaderc library it will link ([`plan::decide`]) and:
//! - on Debian/Ubuntu, where its `libshaderc_combined.a` lacks glslang and SPIRV-Tools, links their
//!   static archives from the same folder;
//! - where nothing usable is installed and shaderc cannot be built from source either, fails with
//!   what to install for the platform (shaderc-sys itself only panics "couldn't find cmake");
//! - elsewhere prints nothing: shaderc-sys's own discovery (`VULKAN_SDK`, `SHADERC_LIB_DIR`,
//!   pkg-config, the system's library folder, the cmake build) is left to do its job.
//!
//! Environment variables cannot be handed to another crate's build script, so the decision reads
//! the same ones shaderc-sys reads, and the two agree by construction.

#[path = "src/plan.rs"]
mod plan;

use plan::{Host, Inputs, Plan, Target};
use std::path::{Path, PathBuf};
use std::process::Command;

struct Machine;

impl Host for Machine {
    fn is_file(&self, path: &Path) -> bool {
        path.is_file()
    }
    fn is_dir(&self, path: &Path) -> bool {
        path.is_dir()
    }
    fn archive_defines(&self, archive: &Path, symbol: &str) -> Option<bool> {
        use std::io::Read;
        // The symbol index is the first member; a complete combined archive is ~40 MB, so read
        // only that far.
        let mut file = std::fs::File::open(archive).ok()?;
        let mut bytes = vec![0; 8 + 60];
        file.read_exact(&mut bytes).ok()?;
        let len = plan::armap_len(&bytes)?;
        bytes.resize(len, 0);
        file.read_exact(&mut bytes[8 + 60..]).ok()?;
        let symbols = plan::armap_symbols(&bytes)?;
        Some(symbols.contains(&symbol.as_bytes()))
    }
    fn has_command(&self, name: &str) -> bool {
        let Some(path) = std::env::var_os("PATH") else {
            return false;
        };
        std::env::split_paths(&path)
            .any(|dir| dir.join(name).is_file() || dir.join(format!("{name}.exe")).is_file())
    }
}

fn var(name: &str) -> Option<String> {
    println!("cargo:rerun-if-env-changed={name}");
    std::env::var(name).ok()
}

/// The first `-L` folder of `pkg-config --libs shaderc`, as the pkg-config crate gives it to
/// shaderc-sys (system folders included), unless shaderc-sys will not ask.
fn pkg_config_dir() -> Option<PathBuf> {
    var("SHADERC_NO_PKG_CONFIG").is_none().then_some(())?;
    // The pkg-config crate refuses to answer for another target unless told it may.
    let cross = std::env::var("TARGET").ok() != std::env::var("HOST").ok()
        && var("PKG_CONFIG_ALLOW_CROSS").is_none()
        && var("PKG_CONFIG_SYSROOT_DIR").is_none();
    if cross {
        return None;
    }
    var("PKG_CONFIG_PATH");
    let out = Command::new(var("PKG_CONFIG").unwrap_or_else(|| "pkg-config".into()))
        .args(["--libs", "shaderc"])
        .env("PKG_CONFIG_ALLOW_SYSTEM_LIBS", "1")
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .find_map(|arg| arg.strip_prefix("-L").map(PathBuf::from))
}

/// `ID` and `ID_LIKE` of the build machine's os-release, only used to word install hints.
fn distro() -> Vec<String> {
    let text = std::fs::read_to_string("/etc/os-release").unwrap_or_default();
    text.lines()
        .filter_map(|l| l.strip_prefix("ID=").or_else(|| l.strip_prefix("ID_LIKE=")))
        .flat_map(|v| v.trim_matches('"').split_whitespace().map(str::to_string))
        .collect()
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=src/plan.rs");
    // Cargo's own variables (target, features) need no rerun-if-env-changed.
    let cargo = |name: &str| std::env::var(name).unwrap_or_default();
    let target = Target {
        os: cargo("CARGO_CFG_TARGET_OS"),
        env: cargo("CARGO_CFG_TARGET_ENV"),
        arch: cargo("CARGO_CFG_TARGET_ARCH"),
    };
    let inputs = Inputs {
        shaderc_lib_dir: var("SHADERC_LIB_DIR").map(PathBuf::from),
        vulkan_sdk: var("VULKAN_SDK").map(PathBuf::from),
        pkg_config_dir: pkg_config_dir(),
        from_source: std::env::var_os("CARGO_FEATURE_BUILD_FROM_SOURCE").is_some(),
        distro: distro(),
    };
    match plan::decide(&target, &inputs, &Machine) {
        Ok(Plan::Found { .. }) => {}
        Ok(Plan::Debian { dir, archives }) => {
            println!("cargo:rustc-link-search=native={}", dir.display());
            // Placement is what matters: these archives must come after shaderc-sys's rlib (which
            // carries libshaderc_combined.a) on GNU ld's command line, and rustc orders static
            // libraries of unrelated crates arbitrarily but puts every crate's `dylib` libraries
            // after all rlibs. `+verbatim` names the archive file itself, so it is linked
            // statically all the same (`-l:libglslang.a`).
            for name in archives {
                println!("cargo:rustc-link-lib=dylib:+verbatim=lib{name}.a");
            }
            // glslang and SPIRV-Tools are C++; this must follow them.
            println!("cargo:rustc-link-lib=dylib=stdc++");
            // When shaderc-sys asks pkg-config, it also passes on pkg-config's `-lshaderc`, Debian's
            // unlinkable shared library. rustc links with --as-needed, and the static combined
            // archive has already defined every symbol that library offers, so it is dropped
            // (checked with ldd on the build script).
        }
        Ok(Plan::FromSource { requested }) => {
            let why = if requested {
                "the build-from-source feature is on"
            } else {
                "no shaderc library was found"
            };
            println!(
                "cargo:warning=vkhair: {why}; shaderc, glslang and SPIRV-Tools are built from \
                 source with cmake (about 10 minutes on 2 cores)"
            );
        }
        Err(message) => {
            eprintln!("\nvkhair cannot build its shader compiler: {message}\n");
            for line in message.lines() {
                println!("cargo:warning=vkhair: {line}");
            }
            std::process::exit(1);
        }
    }
}
