//! `kafo dist`: the portable FMU binaries, one [`Target`] per platform.
//!
//! Each target states what it needs ([`Need`]: what, why, how to get it, how to tell it is
//! there) and how it is built (tools/cross-build.sh, which only builds). `kafo dist` checks
//! every need of the chosen targets first and, when one is missing, says exactly which and
//! how to get it; only with `--install-tools` does it install them (Debian packages with
//! apt-get, sudo unless root; PyPI packages pinned in python/requirements-dist.txt into the
//! project's .venv). A new platform (e.g. the FMI 3.0 darwin tuples) is one more
//! [`Target`]: its needs, its cross-build.sh call and where its library lands.

use std::path::{Path, PathBuf};
use std::process::Command;

use kafo_master::package::Platform;

/// Where a missing tool comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// A Debian package (apt-get install).
    Debian(&'static str),
    /// The PyPI packages of python/requirements-dist.txt, in the project's .venv.
    Venv,
}

/// One tool a target needs.
#[derive(Clone, Copy)]
pub struct Need {
    pub what: &'static str,
    pub why: &'static str,
    pub source: Source,
    pub present: fn(&Env) -> bool,
}

/// Paths of one dist build.
pub struct Env {
    /// The workspace root (the source checkout `kafo` was built from).
    pub root: PathBuf,
    /// Cargo's target directory (the running executable's target/).
    pub target_dir: PathBuf,
}

impl Env {
    pub fn venv(&self) -> PathBuf {
        self.root.join(".venv")
    }
}

/// One platform `kafo dist` builds.
pub struct Target {
    /// The name on the command line (`--platform`), as in docs/platforms.md.
    pub name: &'static str,
    /// The FMI 2.0 binaries/ folder it fills.
    pub platform: Platform,
    /// The Rust target triple it is built for.
    pub triple: &'static str,
    pub needs: &'static [Need],
    /// The built library, relative to the target directory.
    pub library: &'static str,
    /// The tools/cross-build.sh platform.
    pub script_platform: &'static str,
}

/// The win64 build with `--windows-cli` also builds the test master kafo-run
/// (master/examples/kafo-run.rs, for the tests under wine).
pub const WINDOWS_CLI: &str = "win/x86_64-win7-windows-gnu/release/examples/kafo-run.exe";

/// The aarch64-linux build with `--arm-cli` also builds the test master kafo-run (for the
/// tests under qemu-aarch64).
pub const ARM_CLI: &str = "aarch64-unknown-linux-gnu/release/examples/kafo-run";

/// The sysroot of Debian's aarch64 C library (libc6-arm64-cross), for `qemu-aarch64 -L`.
pub const AARCH64_SYSROOT: &str = "/usr/aarch64-linux-gnu";

/// Largest FMI 2.0 .fmu (SPEC §9: at most 1 MB with both binaries, 10^6 bytes).
pub const MAX_FMU_BYTES: u64 = 1_000_000;
/// Largest FMI 3.0 .fmu, with its three platforms (issue 22: 2 MB).
pub const MAX_FMI3_FMU_BYTES: u64 = 2_000_000;

fn runs(program: &str, args: &[&str]) -> bool {
    Command::new(program)
        .args(args)
        .output()
        .is_ok_and(|o| o.status.success())
}

fn debian_rustc(_: &Env) -> bool {
    Command::new("/usr/bin/rustc")
        .arg("-V")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).contains("source tarball"))
}

fn debian_cargo(_: &Env) -> bool {
    runs("/usr/bin/cargo", &["-V"])
}

fn debian_rust_src(_: &Env) -> bool {
    Command::new("/usr/bin/rustc")
        .args(["--print", "sysroot"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .is_some_and(|o| {
            Path::new(String::from_utf8_lossy(&o.stdout).trim())
                .join("lib/rustlib/src/rust/library/Cargo.lock")
                .is_file()
        })
}

fn objdump(_: &Env) -> bool {
    runs("objdump", &["--version"])
}

fn mingw_gcc(_: &Env) -> bool {
    runs("x86_64-w64-mingw32-gcc", &["--version"])
}

fn mingw_binutils(_: &Env) -> bool {
    runs("x86_64-w64-mingw32-ar", &["--version"])
}

fn aarch64_libc(_: &Env) -> bool {
    Path::new(AARCH64_SYSROOT)
        .join("lib/ld-linux-aarch64.so.1")
        .exists()
        && Path::new(AARCH64_SYSROOT).join("lib/libc.so").is_file()
}

fn qemu_aarch64(_: &Env) -> bool {
    runs("qemu-aarch64", &["--version"])
}

fn python_venv(env: &Env) -> bool {
    env.venv().join("bin/python").is_file() || runs("python3", &["-c", "import venv, ensurepip"])
}

fn zigbuild(env: &Env) -> bool {
    let venv = env.venv();
    runs(
        venv.join("bin/python").to_str().unwrap_or("python"),
        &["-c", "import ziglang"],
    ) && runs(
        venv.join("bin/cargo-zigbuild")
            .to_str()
            .unwrap_or("cargo-zigbuild"),
        &["--version"],
    )
}

const DEBIAN_RUST: [Need; 3] = [
    Need {
        what: "Debian's rustc (/usr/bin/rustc, built from a source tarball)",
        why: "rebuild std (-Zbuild-std) without its backtrace symbolizer, keeping each .fmu ≤ 1 MB",
        source: Source::Debian("rustc-web"),
        present: debian_rustc,
    },
    Need {
        what: "Debian's cargo (/usr/bin/cargo)",
        why: "drive that rustc",
        source: Source::Debian("cargo-web"),
        present: debian_cargo,
    },
    Need {
        what: "the std sources of Debian's rustc",
        why: "compile std (-Zbuild-std)",
        source: Source::Debian("rust-web-src"),
        present: debian_rust_src,
    },
];

const OBJDUMP: Need = Need {
    what: "objdump",
    why: "check the .so's newest GLIBC symbol version (≤ 2.17) and list the DLL's exports",
    source: Source::Debian("binutils"),
    present: objdump,
};

const LINUX64_NEEDS: [Need; 6] = [
    DEBIAN_RUST[0],
    DEBIAN_RUST[1],
    DEBIAN_RUST[2],
    OBJDUMP,
    Need {
        what: "python3 -m venv",
        why: "create the project's .venv for ziglang and cargo-zigbuild",
        source: Source::Debian("python3-venv"),
        present: python_venv,
    },
    Need {
        what: "ziglang and cargo-zigbuild in .venv",
        why: "link against glibc 2.17 (cargo zigbuild --target x86_64-unknown-linux-gnu.2.17)",
        source: Source::Venv,
        present: zigbuild,
    },
];

const AARCH64_LINUX_NEEDS: [Need; 8] = [
    LINUX64_NEEDS[0],
    LINUX64_NEEDS[1],
    LINUX64_NEEDS[2],
    LINUX64_NEEDS[3],
    LINUX64_NEEDS[4],
    LINUX64_NEEDS[5],
    Need {
        what: "the aarch64 glibc in /usr/aarch64-linux-gnu",
        why: "run the aarch64 binaries under qemu-aarch64 -L /usr/aarch64-linux-gnu",
        source: Source::Debian("libc6-dev-arm64-cross"),
        present: aarch64_libc,
    },
    Need {
        what: "qemu-aarch64",
        why: "run the aarch64 master and FMU binary in the tests (cli/tests/portable.rs)",
        source: Source::Debian("qemu-user"),
        present: qemu_aarch64,
    },
];

const WIN64_NEEDS: [Need; 6] = [
    DEBIAN_RUST[0],
    DEBIAN_RUST[1],
    DEBIAN_RUST[2],
    OBJDUMP,
    Need {
        what: "x86_64-w64-mingw32-gcc",
        why: "link the DLL (x86_64-win7-windows-gnu)",
        source: Source::Debian("gcc-mingw-w64-x86-64"),
        present: mingw_gcc,
    },
    Need {
        what: "x86_64-w64-mingw32-ar",
        why: "archive what C build scripts compile for windows",
        source: Source::Debian("binutils-mingw-w64-x86-64"),
        present: mingw_binutils,
    },
];

/// Every platform `kafo dist` can build, in packaging order.
pub const TARGETS: [Target; 3] = [
    Target {
        name: "linux64",
        platform: Platform::Linux64,
        triple: "x86_64-unknown-linux-gnu",
        needs: &LINUX64_NEEDS,
        library: "x86_64-unknown-linux-gnu/dist/libkafo_fmu.so",
        script_platform: "linux",
    },
    // Not in the FMI 2.0 archives (FMI 2.0 has no aarch64 folder); for FMI 3.0's
    // binaries/aarch64-linux/ and the tests under qemu.
    Target {
        name: "aarch64-linux",
        platform: Platform::Aarch64Linux,
        triple: "aarch64-unknown-linux-gnu",
        needs: &AARCH64_LINUX_NEEDS,
        library: "aarch64-unknown-linux-gnu/dist/libkafo_fmu.so",
        script_platform: "aarch64",
    },
    Target {
        name: "win64",
        platform: Platform::Win64,
        triple: "x86_64-win7-windows-gnu",
        needs: &WIN64_NEEDS,
        library: "win/x86_64-win7-windows-gnu/dist/kafo_fmu.dll",
        script_platform: "win",
    },
];

/// What `kafo dist` was asked for.
pub struct DistOptions {
    /// Target names (empty: all of [`TARGETS`]).
    pub platforms: Vec<String>,
    pub install_tools: bool,
    /// Also build the test master kafo-run.exe with the win64 target ([`WINDOWS_CLI`]).
    pub windows_cli: bool,
    /// Also build the aarch64 kafo-run with the aarch64-linux target ([`ARM_CLI`]).
    pub arm_cli: bool,
}

/// The target of `platform`.
pub fn target(platform: Platform) -> &'static Target {
    TARGETS
        .iter()
        .find(|t| t.platform == platform)
        .expect("every Platform has a Target")
}

/// Where `kafo dist` puts the FMU library of `platform` under cargo's target directory
/// `target_dir` (e.g. target/aarch64-unknown-linux-gnu/dist/libkafo_fmu.so).
pub fn library(target_dir: &Path, platform: Platform) -> PathBuf {
    target_dir.join(target(platform).library)
}

fn chosen(names: &[String]) -> Result<Vec<&'static Target>, String> {
    if names.is_empty() {
        return Ok(TARGETS.iter().collect());
    }
    let mut out: Vec<&'static Target> = Vec::new();
    for n in names {
        let t = TARGETS.iter().find(|t| t.name == n).ok_or_else(|| {
            let known: Vec<_> = TARGETS.iter().map(|t| t.name).collect();
            format!("unknown platform '{n}' (known: {})", known.join(", "))
        })?;
        if !out.iter().any(|o| o.name == t.name) {
            out.push(t);
        }
    }
    Ok(out)
}

/// The missing needs of `targets`, each once (by what it is).
fn missing<'a>(env: &Env, targets: &[&'a Target]) -> Vec<(&'a Need, Vec<&'static str>)> {
    let mut out: Vec<(&'a Need, Vec<&'static str>)> = Vec::new();
    for t in targets {
        for n in t.needs {
            if let Some(entry) = out.iter_mut().find(|(m, _)| m.what == n.what) {
                entry.1.push(t.name);
            } else if !(n.present)(env) {
                out.push((n, vec![t.name]));
            }
        }
    }
    out
}

fn how_to_get(source: Source) -> String {
    match source {
        Source::Debian(p) => format!("apt-get install {p}"),
        Source::Venv => "python3 -m venv .venv && .venv/bin/python -m pip install -r \
                         python/requirements-dist.txt"
            .into(),
    }
}

fn run(mut cmd: Command) -> Result<(), String> {
    eprintln!("kafo dist: + {cmd:?}");
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run {:?}: {e}", cmd.get_program()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{:?} failed ({status})", cmd.get_program()))
    }
}

fn install(env: &Env, needs: &[(&Need, Vec<&'static str>)]) -> Result<(), String> {
    let mut debian: Vec<&str> = needs
        .iter()
        .filter_map(|(n, _)| match n.source {
            Source::Debian(p) => Some(p),
            Source::Venv => None,
        })
        .collect();
    debian.dedup();
    if !debian.is_empty() {
        let root = Command::new("id")
            .arg("-u")
            .output()
            .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
        let apt = |args: &[&str]| {
            let mut c = if root {
                Command::new("apt-get")
            } else {
                let mut c = Command::new("sudo");
                c.arg("apt-get");
                c
            };
            c.args(args).env("DEBIAN_FRONTEND", "noninteractive");
            c
        };
        run(apt(&["update", "-qq"]))?;
        let mut c = apt(&["install", "-y", "--no-install-recommends"]);
        c.args(&debian);
        run(c)?;
    }
    if needs.iter().any(|(n, _)| n.source == Source::Venv) {
        let venv = env.venv();
        if !venv.join("bin/python").is_file() {
            let mut c = Command::new("python3");
            c.arg("-m").arg("venv").arg(&venv);
            run(c)?;
        }
        let mut c = Command::new(venv.join("bin/python"));
        c.args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
            "-r",
        ])
        .arg(env.root.join("python/requirements-dist.txt"));
        run(c)?;
    }
    Ok(())
}

/// Checks (and with `install_tools` installs) what the chosen targets need, then builds
/// them; returns the library of each, to be packaged.
pub fn build_binaries(opts: &DistOptions) -> Result<Vec<(Platform, PathBuf)>, String> {
    let root = crate::fmu_binary::workspace_root().ok_or_else(|| {
        format!(
            "kafo dist builds from the source checkout kafo was built from, and {} is gone",
            crate::fmu_binary::workspace_manifest().display()
        )
    })?;
    let (profile_dir, _) = crate::fmu_binary::profile_dir()?;
    let target_dir = profile_dir
        .parent()
        .ok_or("the executable is not in target/<profile>/")?
        .to_path_buf();
    let env = Env { root, target_dir };
    let targets = chosen(&opts.platforms)?;
    let lacking = missing(&env, &targets);
    if !lacking.is_empty() {
        if !opts.install_tools {
            let mut msg = String::from("missing tools:\n");
            for (n, for_targets) in &lacking {
                msg.push_str(&format!(
                    "  - {}, needed by {} to {}; get it with `{}`\n",
                    n.what,
                    for_targets.join(" and "),
                    n.why,
                    how_to_get(n.source)
                ));
            }
            let debian: Vec<&str> = lacking
                .iter()
                .filter_map(|(n, _)| match n.source {
                    Source::Debian(p) => Some(p),
                    Source::Venv => None,
                })
                .collect();
            if !debian.is_empty() {
                msg.push_str(&format!(
                    "all Debian packages at once: `apt-get install {}`\n",
                    debian.join(" ")
                ));
            }
            msg.push_str(
                "or run `kafo dist --install-tools`, which installs them \
                 (apt-get, with sudo unless root; pip into .venv)",
            );
            return Err(msg);
        }
        install(&env, &lacking)?;
        let still = missing(&env, &targets);
        if let Some((n, _)) = still.first() {
            return Err(format!(
                "{} still missing after installing ({})",
                n.what,
                how_to_get(n.source)
            ));
        }
    }
    let mut out = Vec::new();
    for t in targets {
        let mut c = Command::new("bash");
        c.arg(env.root.join("tools/cross-build.sh"))
            .args(["--only", t.script_platform])
            .arg("--target-dir")
            .arg(&env.target_dir)
            .current_dir(&env.root);
        if (t.platform == Platform::Win64 && opts.windows_cli)
            || (t.platform == Platform::Aarch64Linux && opts.arm_cli)
        {
            // A master of the importer alone (not the whole CLI): std is rebuilt for it,
            // and it needs a fraction of the CLI's crates.
            c.args(["--bin-package", "kafo-master", "--example", "kafo-run"]);
        }
        run(c).map_err(|e| format!("building {}: {e}", t.name))?;
        let lib = library(&env.target_dir, t.platform);
        if !lib.is_file() {
            return Err(format!("building {}: {} missing", t.name, lib.display()));
        }
        out.push((t.platform, lib));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_target_names_a_distinct_platform_and_a_source_for_every_need() {
        for (i, t) in TARGETS.iter().enumerate() {
            assert!(TARGETS[..i]
                .iter()
                .all(|o| o.name != t.name && o.platform != t.platform));
            assert!(t.library.contains(t.triple), "{}", t.library);
            for n in t.needs {
                assert!(!how_to_get(n.source).is_empty());
            }
        }
        assert!(chosen(&["mac".into()]).is_err_and(|e| e.contains("linux64, aarch64-linux, win64")));
        assert_eq!(chosen(&[]).unwrap().len(), TARGETS.len());
        for p in [Platform::Linux64, Platform::Win64, Platform::Aarch64Linux] {
            assert_eq!(target(p).platform, p);
            assert!(library(Path::new("t"), p).ends_with(target(p).library));
        }
        assert!(!target(Platform::Aarch64Linux).platform.fmi2_standard());
    }
}
