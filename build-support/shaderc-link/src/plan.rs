//! The decision behind the build script: which shaderc library `shaderc-sys` 0.10 will pick, and
//! what has to be linked next to it.
//!
//! Shared by `build.rs` (through `#[path]`) and the crate's unit tests, so that every platform's
//! branch is exercised on whatever machine runs the tests: the decision only reads the target
//! (`CARGO_CFG_TARGET_*`), a few environment variables and files, all passed in through [`Host`].
//!
//! Why it exists: `shaderc-sys` links `libshaderc_combined.a` when it finds one, and on Debian and
//! Ubuntu that archive leaves glslang and SPIRV-Tools out (they ship as their own static archives in
//! `glslang-dev` and `spirv-tools`), while Debian's shared `libshaderc.so` cannot be linked at all.
//! Elsewhere (the Vulkan SDK's `shaderc_combined.lib`, Fedora's and Arch's `libshaderc_shared.so`,
//! a source build) the library `shaderc-sys` finds is complete and nothing needs adding.

use std::path::{Path, PathBuf};

/// glslang and SPIRV-Tools archives as Debian 12 and Ubuntu 22.04+ install them, in link order:
/// GNU ld reads each archive once, so users come before what they use. The optional ones are
/// absent from newer glslang releases (merged into `libglslang.a`) and are linked when present.
pub const DEBIAN_ARCHIVES: &[(&str, Need)] = &[
    ("glslang", Need::Required),
    ("MachineIndependent", Need::Optional),
    ("GenericCodeGen", Need::Optional),
    ("OSDependent", Need::Optional),
    ("OGLCompiler", Need::Optional),
    ("SPIRV", Need::Optional),
    ("HLSL", Need::Optional),
    ("SPIRV-Tools-opt", Need::Required),
    ("SPIRV-Tools", Need::Required),
];

/// A function shaderc calls and glslang defines: present in the symbol index of a complete
/// `libshaderc_combined.a`, absent from Debian's.
pub const GLSLANG_MARKER: &str = "_ZN7glslang17InitializeProcessEv";

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Need {
    Required,
    Optional,
}

/// The target being built, from `CARGO_CFG_TARGET_OS`, `_ENV` and `_ARCH`.
#[derive(Clone, Debug)]
pub struct Target {
    pub os: String,
    pub env: String,
    pub arch: String,
}

/// What the build environment says.
#[derive(Clone, Debug, Default)]
pub struct Inputs {
    /// `SHADERC_LIB_DIR`.
    pub shaderc_lib_dir: Option<PathBuf>,
    /// `VULKAN_SDK`.
    pub vulkan_sdk: Option<PathBuf>,
    /// The library folder pkg-config reports for `shaderc`, when `shaderc-sys` will ask it
    /// (`SHADERC_NO_PKG_CONFIG` unset) and it answers.
    pub pkg_config_dir: Option<PathBuf>,
    /// The `build-from-source` feature (forwarded to `shaderc`).
    pub from_source: bool,
    /// `ID` and `ID_LIKE` of the build machine's `/etc/os-release`, for install hints.
    pub distro: Vec<String>,
}

/// The file system and `PATH` of the build machine.
pub trait Host {
    fn is_file(&self, path: &Path) -> bool;
    fn is_dir(&self, path: &Path) -> bool;
    /// Whether the archive's symbol index defines `symbol`; `None` when it cannot be read.
    fn archive_defines(&self, archive: &Path, symbol: &str) -> Option<bool>;
    fn has_command(&self, name: &str) -> bool;
}

/// Where `shaderc-sys` looks, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    LibDir,
    VulkanSdk,
    PkgConfig,
    System,
}

#[derive(Debug, PartialEq, Eq)]
pub enum Plan {
    /// `shaderc-sys` links the complete library it finds in `dir`: nothing to add.
    Found {
        dir: PathBuf,
        origin: Origin,
        lib: String,
    },
    /// Debian/Ubuntu: `shaderc-sys` links the combined archive in `dir`; these archives from the
    /// same folder supply glslang and SPIRV-Tools.
    Debian { dir: PathBuf, archives: Vec<String> },
    /// Nothing usable is installed: `shaderc-sys` builds shaderc, glslang and SPIRV-Tools with
    /// cmake (minutes). `requested` when the `build-from-source` feature asked for it.
    FromSource { requested: bool },
}

/// The folder `shaderc-sys` 0.10.1 searches (`get_search_dir` in its `build/build.rs`), in its
/// order: `SHADERC_LIB_DIR`, `$VULKAN_SDK/lib`, pkg-config, then the system's folders on Linux
/// and macOS.
pub fn search_dir(target: &Target, inputs: &Inputs, host: &dyn Host) -> Option<(PathBuf, Origin)> {
    if let Some(dir) = &inputs.shaderc_lib_dir {
        return Some((dir.clone(), Origin::LibDir));
    }
    if let Some(sdk) = &inputs.vulkan_sdk {
        return Some((sdk.join("lib"), Origin::VulkanSdk));
    }
    if let Some(dir) = &inputs.pkg_config_dir {
        return Some((dir.clone(), Origin::PkgConfig));
    }
    match target.os.as_str() {
        "macos" => Some(PathBuf::from("/usr/local/lib")).filter(|d| host.is_dir(d)),
        "linux" => {
            let arch = if target.arch == "x86" {
                "i386"
            } else {
                &target.arch
            };
            let multiarch = PathBuf::from(format!("/usr/lib/{arch}-linux-gnu"));
            let lib64 = PathBuf::from("/usr/lib64");
            Some(if host.is_dir(&multiarch) {
                multiarch
            } else if target.arch == "x86_64" && host.is_dir(&lib64) {
                lib64
            } else {
                PathBuf::from("/usr/lib")
            })
        }
        _ => None,
    }
    .map(|d| (d, Origin::System))
}

/// The libraries `shaderc-sys` accepts in a folder, in its order of preference with the
/// `prefer-static-linking` feature: the static combined library, then the shared ones.
/// (It builds the shared names with the build machine's `DLL_PREFIX`/`DLL_SUFFIX`.)
pub fn candidates(target: &Target) -> [String; 3] {
    let combined = if target.os == "windows" && target.env == "msvc" {
        "shaderc_combined.lib"
    } else {
        "libshaderc_combined.a"
    };
    let (prefix, suffix) = (std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX);
    [
        combined.to_string(),
        format!("{prefix}shaderc{suffix}"),
        format!("{prefix}shaderc_shared{suffix}"),
    ]
}

pub fn decide(target: &Target, inputs: &Inputs, host: &dyn Host) -> Result<Plan, String> {
    if inputs.from_source {
        return from_source(target, inputs, host, true);
    }
    let Some((dir, origin)) = search_dir(target, inputs, host) else {
        return from_source(target, inputs, host, false);
    };
    let Some(lib) = candidates(target)
        .into_iter()
        .find(|name| host.is_file(&dir.join(name)))
    else {
        return from_source(target, inputs, host, false);
    };
    let combined = lib == candidates(target)[0];
    let split = target.os == "linux"
        && combined
        && host.archive_defines(&dir.join(&lib), GLSLANG_MARKER) == Some(false);
    if !split {
        return Ok(Plan::Found { dir, origin, lib });
    }
    let mut archives = Vec::new();
    let mut missing = Vec::new();
    for (name, need) in DEBIAN_ARCHIVES {
        if host.is_file(&dir.join(format!("lib{name}.a"))) {
            archives.push(name.to_string());
        } else if *need == Need::Required {
            missing.push(format!("lib{name}.a"));
        }
    }
    if !missing.is_empty() {
        return Err(format!(
            "{} has no glslang or SPIRV-Tools inside (Debian and Ubuntu ship them as separate \
             archives), and {} missing from that folder.\n{}",
            dir.join(&lib).display(),
            if missing.len() == 1 {
                format!("{} is", missing[0])
            } else {
                format!("{} are", missing.join(", "))
            },
            install_hint(target, inputs)
        ));
    }
    Ok(Plan::Debian { dir, archives })
}

/// `shaderc-sys` falls back to building from source; it panics without these tools, with a
/// message that says nothing about what to install instead, so check them first.
fn from_source(
    target: &Target,
    inputs: &Inputs,
    host: &dyn Host,
    requested: bool,
) -> Result<Plan, String> {
    let mut missing: Vec<&str> = ["cmake", "git"]
        .into_iter()
        .filter(|c| !host.has_command(c))
        .collect();
    if !host.has_command("python3") && !host.has_command("python") {
        missing.push("python3");
    }
    if target.env == "msvc" && !host.has_command("ninja") {
        missing.push("ninja");
    }
    if target.env != "msvc"
        && !["c++", "g++", "clang++"]
            .iter()
            .any(|c| host.has_command(c))
    {
        missing.push("a C++ compiler");
    }
    if missing.is_empty() {
        return Ok(Plan::FromSource { requested });
    }
    let why = if requested {
        "the build-from-source feature is on".to_string()
    } else {
        match search_dir(target, inputs, host) {
            Some((dir, _)) => format!("no shaderc library was found in {}", dir.display()),
            None => "no shaderc library was found".to_string(),
        }
    };
    Err(format!(
        "{why}, and building it from source needs {}, which {} not on PATH.\n{}",
        missing.join(", "),
        if missing.len() == 1 { "is" } else { "are" },
        install_hint(target, inputs)
    ))
}

/// What to install on the platform being built for (and, on Linux, the distribution of the
/// build machine), named the way its package manager names it.
pub fn install_hint(target: &Target, inputs: &Inputs) -> String {
    let is = |id: &str| inputs.distro.iter().any(|d| d == id);
    let fix = match target.os.as_str() {
        "windows" => "Install the Vulkan SDK (LunarG, 1.3.x; it ships shaderc_combined.lib) and \
                      build from a new terminal, so that VULKAN_SDK is set."
            .to_string(),
        "macos" => "Install the Vulkan SDK (LunarG) and set VULKAN_SDK, or `brew install shaderc` \
                    and set SHADERC_LIB_DIR=\"$(brew --prefix shaderc)/lib\"."
            .to_string(),
        "linux" if is("debian") || is("ubuntu") => {
            "Install the Debian/Ubuntu packages: sudo apt-get install libshaderc-dev glslang-dev spirv-tools \
             (or run `bash .ci/setup`)."
                .to_string()
        }
        "linux" if is("fedora") || is("rhel") => {
            "Install shaderc: sudo dnf install libshaderc-devel (or run `bash .ci/setup`); where \
             it lands in /usr/lib64 on a non-x86_64 machine, also set SHADERC_LIB_DIR=/usr/lib64."
                .to_string()
        }
        "linux" if is("arch") => {
            "Install shaderc: sudo pacman -S shaderc (or run `bash .ci/setup`).".to_string()
        }
        _ => "Install your distribution's shaderc development package (the one with \
              libshaderc_shared.so or a complete libshaderc_combined.a) and, if it is not in the \
              standard library folder, set SHADERC_LIB_DIR to its folder."
            .to_string(),
    };
    format!(
        "{fix}\nAlternatively install cmake, git, python3 and a C++ compiler (ninja too with \
         MSVC): shaderc is then built from source, which takes about 10 minutes on 2 cores. After \
         changing SHADERC_LIB_DIR or VULKAN_SDK, run `cargo clean -p shaderc-sys`: its build \
         script does not notice."
    )
}

/// The names the symbol index (the `/` member) of a GNU/System V `ar` archive lists: every
/// symbol the archive's objects define. `None` when `bytes` does not start with one.
/// `bytes` needs to hold only the archive's first member.
pub fn armap_symbols(bytes: &[u8]) -> Option<Vec<&[u8]>> {
    let header = bytes.strip_prefix(b"!<arch>\n")?;
    let name = header.get(..16)?;
    let size: usize = std::str::from_utf8(header.get(48..58)?)
        .ok()?
        .trim()
        .parse()
        .ok()?;
    let body = header.get(60..60 + size)?;
    let word = match name {
        n if n.starts_with(b"/SYM64/") => 8,
        n if n.starts_with(b"/ ") => 4,
        _ => return None,
    };
    let count = body
        .get(..word)?
        .iter()
        .fold(0usize, |acc, b| (acc << 8) | *b as usize);
    let names = body.get(word + count.checked_mul(word)?..)?;
    let symbols: Vec<&[u8]> = names.split(|b| *b == 0).take(count).collect();
    (symbols.len() == count).then_some(symbols)
}

/// Bytes to read of an archive to reach the end of its symbol index.
pub fn armap_len(first: &[u8]) -> Option<usize> {
    let size: usize = std::str::from_utf8(first.get(8 + 48..8 + 58)?)
        .ok()?
        .trim()
        .parse()
        .ok()?;
    Some(8 + 60 + size)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    /// A made-up machine: these files and folders exist, these commands are on PATH, and
    /// archives define the marker when listed in `complete`.
    #[derive(Default)]
    struct Fake {
        files: HashSet<PathBuf>,
        dirs: HashSet<PathBuf>,
        commands: HashSet<String>,
        complete: HashSet<PathBuf>,
    }

    impl Fake {
        fn file(mut self, path: &str) -> Self {
            let path = PathBuf::from(path);
            self.dirs.insert(path.parent().unwrap().to_path_buf());
            self.files.insert(path);
            self
        }
        fn complete(mut self, path: &str) -> Self {
            self.complete.insert(PathBuf::from(path));
            self.file(path)
        }
        fn dir(mut self, path: &str) -> Self {
            self.dirs.insert(PathBuf::from(path));
            self
        }
        fn tools(mut self, names: &[&str]) -> Self {
            self.commands.extend(names.iter().map(|s| s.to_string()));
            self
        }
        /// Debian 12's layout for `multiarch`: the split combined archive and every archive
        /// `glslang-dev` and `spirv-tools` install.
        fn debian(mut self, multiarch: &str) -> Self {
            self = self.file(&format!("/usr/lib/{multiarch}/libshaderc_combined.a"));
            for (name, _) in DEBIAN_ARCHIVES {
                self = self.file(&format!("/usr/lib/{multiarch}/lib{name}.a"));
            }
            self
        }
    }

    impl Host for Fake {
        fn is_file(&self, path: &Path) -> bool {
            self.files.contains(path)
        }
        fn is_dir(&self, path: &Path) -> bool {
            self.dirs.contains(path)
        }
        fn archive_defines(&self, archive: &Path, symbol: &str) -> Option<bool> {
            assert_eq!(symbol, GLSLANG_MARKER);
            self.files
                .contains(archive)
                .then(|| self.complete.contains(archive))
        }
        fn has_command(&self, name: &str) -> bool {
            self.commands.contains(name)
        }
    }

    fn target(os: &str, env: &str, arch: &str) -> Target {
        Target {
            os: os.into(),
            env: env.into(),
            arch: arch.into(),
        }
    }

    fn distro(ids: &[&str]) -> Inputs {
        Inputs {
            distro: ids.iter().map(|s| s.to_string()).collect(),
            ..Inputs::default()
        }
    }

    const BUILD_TOOLS: &[&str] = &["cmake", "git", "python3", "c++"];

    #[test]
    fn debian_links_the_split_archives_in_link_order() {
        for (arch, multiarch) in [
            ("x86_64", "x86_64-linux-gnu"),
            ("aarch64", "aarch64-linux-gnu"),
        ] {
            let host = Fake::default().debian(multiarch);
            let plan = decide(&target("linux", "gnu", arch), &distro(&["debian"]), &host);
            let all: Vec<String> = DEBIAN_ARCHIVES.iter().map(|(n, _)| n.to_string()).collect();
            assert_eq!(
                plan,
                Ok(Plan::Debian {
                    dir: PathBuf::from(format!("/usr/lib/{multiarch}")),
                    archives: all
                })
            );
        }
    }

    #[test]
    fn newer_glslang_without_the_optional_archives_still_links() {
        let dir = "/usr/lib/x86_64-linux-gnu";
        let host = Fake::default()
            .file(&format!("{dir}/libshaderc_combined.a"))
            .file(&format!("{dir}/libglslang.a"))
            .file(&format!("{dir}/libSPIRV-Tools-opt.a"))
            .file(&format!("{dir}/libSPIRV-Tools.a"));
        let plan = decide(
            &target("linux", "gnu", "x86_64"),
            &distro(&["ubuntu"]),
            &host,
        );
        let Ok(Plan::Debian { archives, .. }) = plan else {
            panic!("{plan:?}");
        };
        assert_eq!(archives, ["glslang", "SPIRV-Tools-opt", "SPIRV-Tools"]);
    }

    #[test]
    fn debian_without_glslang_dev_names_the_packages() {
        let host = Fake::default().file("/usr/lib/x86_64-linux-gnu/libshaderc_combined.a");
        let err = decide(
            &target("linux", "gnu", "x86_64"),
            &distro(&["debian"]),
            &host,
        )
        .unwrap_err();
        assert!(err.contains("libglslang.a, libSPIRV-Tools-opt.a, libSPIRV-Tools.a are missing"));
        assert!(err.contains("apt-get install libshaderc-dev glslang-dev spirv-tools"));
    }

    #[test]
    fn a_complete_combined_archive_needs_nothing_added() {
        // An upstream build or the Vulkan SDK's Linux tarball, named with SHADERC_LIB_DIR.
        let host = Fake::default()
            .debian("x86_64-linux-gnu")
            .complete("/opt/shaderc/lib/libshaderc_combined.a");
        let inputs = Inputs {
            shaderc_lib_dir: Some("/opt/shaderc/lib".into()),
            ..distro(&["debian"])
        };
        let plan = decide(&target("linux", "gnu", "x86_64"), &inputs, &host);
        assert_eq!(
            plan,
            Ok(Plan::Found {
                dir: "/opt/shaderc/lib".into(),
                origin: Origin::LibDir,
                lib: "libshaderc_combined.a".into()
            })
        );
    }

    #[test]
    fn fedora_and_arch_use_the_shared_library() {
        let shared = format!(
            "{}shaderc_shared{}",
            std::env::consts::DLL_PREFIX,
            std::env::consts::DLL_SUFFIX
        );
        // x86_64 Fedora: /usr/lib64. Arch: /usr/lib64 is a link to /usr/lib.
        for ids in [&["fedora"][..], &["arch"]] {
            let host = Fake::default()
                .dir("/usr/lib")
                .file(&format!("/usr/lib64/{shared}"));
            let plan = decide(&target("linux", "gnu", "x86_64"), &distro(ids), &host);
            assert_eq!(
                plan,
                Ok(Plan::Found {
                    dir: "/usr/lib64".into(),
                    origin: Origin::System,
                    lib: shared.clone()
                })
            );
        }
        // aarch64 Fedora: shaderc-sys searches /usr/lib, the library is in /usr/lib64; pkg-config
        // finds it.
        let host = Fake::default()
            .file(&format!("/usr/lib64/{shared}"))
            .dir("/usr/lib");
        let inputs = Inputs {
            pkg_config_dir: Some("/usr/lib64".into()),
            ..distro(&["fedora"])
        };
        let plan = decide(&target("linux", "gnu", "aarch64"), &inputs, &host);
        assert!(
            matches!(
                plan,
                Ok(Plan::Found {
                    origin: Origin::PkgConfig,
                    ..
                })
            ),
            "{plan:?}"
        );
    }

    #[test]
    fn windows_uses_the_vulkan_sdk() {
        let host = Fake::default().file("C:/VulkanSDK/1.3.290.0/lib/shaderc_combined.lib");
        let inputs = Inputs {
            vulkan_sdk: Some("C:/VulkanSDK/1.3.290.0".into()),
            ..Inputs::default()
        };
        let plan = decide(&target("windows", "msvc", "x86_64"), &inputs, &host);
        assert_eq!(
            plan,
            Ok(Plan::Found {
                dir: "C:/VulkanSDK/1.3.290.0/lib".into(),
                origin: Origin::VulkanSdk,
                lib: "shaderc_combined.lib".into()
            })
        );
    }

    #[test]
    fn windows_without_the_sdk_or_tools_says_to_install_the_sdk() {
        let err = decide(
            &target("windows", "msvc", "x86_64"),
            &Inputs::default(),
            &Fake::default().tools(&["git"]),
        )
        .unwrap_err();
        assert!(
            err.contains("needs cmake, python3, ninja, which are not on PATH"),
            "{err}"
        );
        assert!(err.contains("Install the Vulkan SDK"), "{err}");
    }

    #[test]
    fn nothing_installed_builds_from_source_when_the_tools_are_there() {
        let host = Fake::default().dir("/usr/lib").tools(BUILD_TOOLS);
        let plan = decide(
            &target("linux", "gnu", "riscv64"),
            &distro(&["arch"]),
            &host,
        );
        assert_eq!(plan, Ok(Plan::FromSource { requested: false }));
        // An empty SHADERC_LIB_DIR hides Debian's archives from both shaderc-sys and the probe:
        // the forced-fallback CI build.
        let host = Fake::default()
            .debian("x86_64-linux-gnu")
            .dir("/tmp/empty")
            .tools(BUILD_TOOLS);
        let inputs = Inputs {
            shaderc_lib_dir: Some("/tmp/empty".into()),
            ..distro(&["debian"])
        };
        let plan = decide(&target("linux", "gnu", "x86_64"), &inputs, &host);
        assert_eq!(plan, Ok(Plan::FromSource { requested: false }));
    }

    #[test]
    fn nothing_installed_without_tools_names_the_distribution_packages() {
        for (ids, package) in [
            (&["fedora"][..], "dnf install libshaderc-devel"),
            (&["arch"], "pacman -S shaderc"),
            (&["ubuntu", "debian"], "apt-get install libshaderc-dev"),
            (&["gentoo"], "SHADERC_LIB_DIR"),
        ] {
            let host = Fake::default().dir("/usr/lib64").tools(&["git", "python3"]);
            let err = decide(&target("linux", "gnu", "x86_64"), &distro(ids), &host).unwrap_err();
            assert!(
                err.starts_with("no shaderc library was found in /usr/lib64"),
                "{err}"
            );
            assert!(
                err.contains("needs cmake, a C++ compiler, which are"),
                "{err}"
            );
            assert!(err.contains(package), "{ids:?}: {err}");
        }
    }

    #[test]
    fn the_feature_builds_from_source_even_on_debian() {
        let host = Fake::default()
            .debian("x86_64-linux-gnu")
            .tools(BUILD_TOOLS);
        let inputs = Inputs {
            from_source: true,
            ..distro(&["debian"])
        };
        let plan = decide(&target("linux", "gnu", "x86_64"), &inputs, &host);
        assert_eq!(plan, Ok(Plan::FromSource { requested: true }));
    }

    /// A GNU `ar` archive whose symbol index lists `symbols`, followed by one dummy member.
    fn archive(symbols: &[&str], sym64: bool) -> Vec<u8> {
        let word = if sym64 { 8 } else { 4 };
        let mut body = Vec::new();
        body.extend_from_slice(&(symbols.len() as u64).to_be_bytes()[8 - word..]);
        for _ in symbols {
            body.extend_from_slice(&0u64.to_be_bytes()[8 - word..]);
        }
        for s in symbols {
            body.extend_from_slice(s.as_bytes());
            body.push(0);
        }
        let name = if sym64 { "/SYM64/" } else { "/" };
        let mut out = b"!<arch>\n".to_vec();
        out.extend_from_slice(
            format!(
                "{name:<16}{:<12}{:<6}{:<6}{:<8}{:<10}`\n",
                0,
                0,
                0,
                0,
                body.len()
            )
            .as_bytes(),
        );
        out.extend_from_slice(&body);
        out.extend_from_slice(b"a.o/            0           0     0     644     0         `\n");
        out
    }

    #[test]
    fn reads_the_symbol_index_of_an_archive() {
        for sym64 in [false, true] {
            let bytes = archive(&["shaderc_compile_into_spv", GLSLANG_MARKER], sym64);
            let symbols = armap_symbols(&bytes).unwrap();
            assert_eq!(
                symbols,
                [
                    b"shaderc_compile_into_spv".as_slice(),
                    GLSLANG_MARKER.as_bytes()
                ]
            );
            assert!(armap_len(&bytes).unwrap() < bytes.len());
            assert_eq!(
                armap_symbols(&bytes[..armap_len(&bytes).unwrap()]),
                Some(symbols)
            );
        }
        assert_eq!(armap_symbols(b"not an archive"), None);
        // Cut inside the index: unreadable, not an empty list.
        let bytes = archive(&["a", "b"], false);
        assert_eq!(armap_symbols(&bytes[..bytes.len() - 70]), None);
    }

    /// The archive this machine's Debian packages installed, when they are installed: the check
    /// that `GLSLANG_MARKER` is the right symbol.
    #[test]
    fn debian_combined_archive_lacks_glslang_and_glslang_defines_the_marker() {
        let dir = Path::new("/usr/lib/x86_64-linux-gnu");
        if !dir.join("libshaderc_combined.a").is_file() {
            println!("skipped: no Debian libshaderc_combined.a on this machine");
            return;
        }
        let defines = |name: &str| {
            let bytes = std::fs::read(dir.join(name)).unwrap();
            let symbols = armap_symbols(&bytes).unwrap();
            symbols.contains(&GLSLANG_MARKER.as_bytes())
        };
        assert!(!defines("libshaderc_combined.a"));
        // Debian 12 defines it in libMachineIndependent.a; merged glslang releases in libglslang.a.
        let glslang = ["libglslang.a", "libMachineIndependent.a"];
        assert!(glslang.iter().any(|n| dir.join(n).is_file() && defines(n)));
    }
}
