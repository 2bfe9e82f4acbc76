//! The shipped FMU binaries (SPEC §9): linux64 built against glibc 2.17, win64
//! cross-built for x86_64-win7-windows-gnu and run under wine, and aarch64-linux (glibc
//! 2.17) run under qemu-aarch64, each by the project's own master cross-compiled for that
//! platform. They come from `kafo dist --windows-cli --arm-cli`, which the test command
//! runs first (docs/platforms.md); the tests are ignored by default and, run
//! (`--include-ignored`), fail when a binary, wine or qemu is missing.

use std::path::{Path, PathBuf};
use std::process::Command;

#[path = "../../tests/common/mod.rs"]
mod common;
mod shared;

/// target/ of this build (the test executable is target/<profile>/deps/<test>).
fn target_dir() -> PathBuf {
    common::host_library()
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>")
        .to_path_buf()
}

/// A file of the portable build: its path under target/ and what it is.
type Artifact = (&'static str, &'static str);

const LINUX64_FMU: Artifact = (
    "x86_64-unknown-linux-gnu/dist/libkafo_fmu.so",
    "the glibc-2.17 FMU binary",
);
const WIN64_FMU: Artifact = (
    "win/x86_64-win7-windows-gnu/dist/kafo_fmu.dll",
    "the win64 FMU binary",
);
/// The test master (master/examples/kafo-run.rs: `kafo simulate --fmu`'s run, the
/// importer alone) for win64.
const WIN64_MASTER: Artifact = (kafo::dist::WINDOWS_CLI, "the win64 kafo-run.exe");
const AARCH64_FMU: Artifact = (
    "aarch64-unknown-linux-gnu/dist/libkafo_fmu.so",
    "the aarch64-linux FMU binary",
);
const AARCH64_MASTER: Artifact = (kafo::dist::ARM_CLI, "the aarch64 kafo-run");

/// The artifact's path; fails the test when it is missing.
fn built((path, what): Artifact) -> PathBuf {
    let path = target_dir().join(path);
    assert!(
        path.is_file(),
        "{what} not built ({} missing): run `cargo run --release -- dist --install-tools --windows-cli --arm-cli`",
        path.display()
    );
    path
}

fn objdump(args: &[&str], file: &Path) -> String {
    let o = Command::new("objdump")
        .args(args)
        .arg(file)
        .output()
        .expect("objdump (binutils) runs");
    assert!(o.status.success(), "objdump {args:?} {}", file.display());
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The e_machine of a 64-bit little-endian ELF file (62 x86-64, 183 aarch64); the host's
/// objdump reads an aarch64 ELF only as generic `elf64-little`, architecture unknown.
fn elf_machine(file: &Path) -> u16 {
    let bytes = std::fs::read(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    assert!(
        bytes.len() > 20 && bytes.starts_with(b"\x7fELF") && bytes[4] == 2 && bytes[5] == 1,
        "{}: not a 64-bit little-endian ELF",
        file.display()
    );
    u16::from_le_bytes([bytes[18], bytes[19]])
}

/// Highest GLIBC_x.y version a shared object requires, as (x, y).
fn highest_glibc(so: &Path) -> (u32, u32) {
    let text = objdump(&["-T"], so);
    text.split("GLIBC_")
        .skip(1)
        .filter_map(|rest| {
            let v: String = rest
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.')
                .collect();
            let mut it = v.split('.').map(|p| p.parse::<u32>().ok());
            Some((it.next()??, it.next().flatten().unwrap_or(0)))
        })
        .max()
        .expect("GLIBC version references")
}

/// The fmi2* and fmi3* functions the host build exports (the reference set).
/// The FMI functions this host's library exports: the 34 of FMI 2.0 and the 75 of FMI 3.0.
fn host_fmi_exports() -> Vec<String> {
    let expected = exported_fmi_functions_elf(&common::host_library());
    assert_eq!(expected.len(), 34 + 75, "{expected:?}");
    expected
}

fn exported_fmi_functions_elf(so: &Path) -> Vec<String> {
    let mut v: Vec<String> = objdump(&["-T"], so)
        .lines()
        .filter(|l| l.contains(" .text") || l.contains("DF .text"))
        .filter_map(|l| l.split_whitespace().last())
        .filter(|n| n.starts_with("fmi2") || n.starts_with("fmi3"))
        .map(str::to_string)
        .collect();
    v.sort();
    v.dedup();
    v
}

/// Every name in the DLL's export table.
fn exported_dll(dll: &Path) -> Vec<String> {
    let text = objdump(&["-p"], dll);
    let table = text
        .split("[Ordinal/Name Pointer] Table")
        .nth(1)
        .expect("an export table");
    let mut v: Vec<String> = table
        .lines()
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().last())
        .map(str::to_string)
        .collect();
    v.sort();
    v
}

fn package(dir: &Path, binaries: &[(kafo_master::package::Platform, PathBuf)]) {
    package_version(false, dir, binaries)
}

/// A fresh directory with the FMI 2.0 archives of every FMU holding this host's linux64
/// binary and `binary` for `platform`.
fn package_beside_host(
    platform: kafo_master::package::Platform,
    binary: PathBuf,
) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    package(
        dir.path(),
        &[
            (
                kafo_master::package::Platform::Linux64,
                common::host_library(),
            ),
            (platform, binary),
        ],
    );
    dir
}

/// The FMI 2.0 (`fmi3` false) or FMI 3.0 archives of every FMU with `binaries`.
fn package_version(fmi3: bool, dir: &Path, binaries: &[(kafo_master::package::Platform, PathBuf)]) {
    for entry in kafo_fmu::fmu::registry() {
        let documentation = (entry.documentation)();
        let description = if fmi3 {
            (entry.model_description3)()
        } else {
            (entry.model_description)()
        };
        kafo_master::package::write_fmu(
            &kafo_master::package::FmuContents {
                fmi3,
                model_identifier: entry.model_identifier,
                model_description: description,
                documentation: &documentation,
                binaries,
                resources: &[],
            },
            dir,
        )
        .expect("write FMU");
    }
}

/// `kafo simulate` arguments for one cycle of each FMU (LoadSharing with an early-stance
/// knee demand held as inputs).
fn cycle_args(model: &str) -> Vec<String> {
    let mut a: Vec<String> = [
        "simulate",
        "--fmu",
        &format!("{model}.fmu"),
        "--stop-time",
        "0.987",
        "--step",
        "0.001",
        "--out",
        &format!("{model}.csv"),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    if model == "LoadSharing" {
        for set in [
            "joint.angle[1]=0.3",
            "joint.angle[2]=0.25",
            "joint.angle[3]=-0.05",
            "joint.velocity[2]=1.5",
            "joint.torque[2]=-30",
            "joint.torque[3]=-40",
        ] {
            a.push("--set".into());
            a.push(set.into());
        }
    }
    a
}

#[test]
#[ignore = "needs the portable build: cargo run --release -- dist --install-tools"]
fn linux64_needs_at_most_glibc_2_17_and_matches_the_native_build_bit_for_bit() {
    let portable = built(LINUX64_FMU);
    let (major, minor) = highest_glibc(&portable);
    eprintln!("highest GLIBC version required: {major}.{minor}");
    assert!((major, minor) <= (2, 17), "needs GLIBC_{major}.{minor}");
    assert_eq!(
        exported_fmi_functions_elf(&portable),
        exported_fmi_functions_elf(&common::host_library())
    );
    let dir = tempfile::tempdir().unwrap();
    package(
        dir.path(),
        &[(kafo_master::package::Platform::Linux64, portable)],
    );
    for model in ["KafoOrthosis", "LoadSharing"] {
        let run = |fmu_dir: &Path, out: &Path| {
            host_cycle(fmu_dir, model);
            std::fs::rename(fmu_dir.join(format!("{model}.csv")), out).unwrap();
        };
        let native_dir = common::fmu_dir();
        let a = dir.path().join(format!("{model}-portable.csv"));
        let b = dir.path().join(format!("{model}-native.csv"));
        run(dir.path(), &a);
        run(&native_dir, &b);
        let (ha, ra) = shared::read_csv(&a);
        let (hb, rb) = shared::read_csv(&b);
        assert_eq!(ha, hb);
        assert_eq!(ra.len(), 988);
        for (x, y) in ra.iter().zip(&rb) {
            for (u, v) in x.iter().zip(y) {
                assert_eq!(u.to_bits(), v.to_bits(), "{model}: {u} vs {v}");
            }
        }
    }
}

#[test]
#[ignore = "needs the portable build (cargo run --release -- dist --install-tools --windows-cli) and wine64 (Debian package)"]
fn win64_dll_exports_only_fmi_and_runs_under_wine_like_linux64() {
    let dll = built(WIN64_FMU);
    let exe = built(WIN64_MASTER);
    let wine = Path::new("/usr/lib/wine/wine64").to_path_buf();
    assert!(
        wine.is_file(),
        "{} missing: apt-get install wine64",
        wine.display()
    );
    let expected = host_fmi_exports();
    assert_eq!(
        exported_dll(&dll),
        expected,
        "the DLL exports exactly the FMI functions"
    );

    let dir = package_beside_host(kafo_master::package::Platform::Win64, dll);
    std::fs::copy(&exe, dir.path().join("kafo-run.exe")).unwrap();
    let prefix = tempfile::tempdir().unwrap();
    assert_cycles_match_host("win64", dir.path(), |args| {
        let mut c = Command::new(&wine);
        c.env("WINEPREFIX", prefix.path())
            .env("WINEDEBUG", "-all")
            .env("WINEDLLOVERRIDES", "mscoree,mshtml=")
            .arg("kafo-run.exe")
            .args(args);
        c
    });
}

/// This host's kafo: one cycle of `model` ([`cycle_args`]) in `dir`, to `dir/<model>.csv`.
fn host_cycle(dir: &Path, model: &str) {
    shared::run_ok(
        &format!("kafo {:?}", cycle_args(model)),
        Command::new(env!("CARGO_BIN_EXE_kafo"))
            .current_dir(dir)
            .args(cycle_args(model)),
    );
}

/// Runs one cycle of KafoOrthosis and of LoadSharing ([`cycle_args`]) in `dir` with the
/// cross-built master (`foreign`: the command for the given `kafo` arguments) and with this
/// host's kafo, and asserts that every output agrees within 1e-12 of its largest magnitude
/// over the cycle; prints how many values are bit-identical and the worst difference.
fn assert_cycles_match_host(label: &str, dir: &Path, foreign: impl Fn(&[String]) -> Command) {
    let mut worst: f64 = 0.0;
    let mut worst_of_scale: f64 = 0.0;
    let mut identical = 0usize;
    let mut total = 0usize;
    for model in ["KafoOrthosis", "LoadSharing"] {
        shared::run_ok(
            &format!("{label} kafo"),
            foreign(&cycle_args(model)).current_dir(dir),
        );
        let w = dir.join(format!("{model}-{label}.csv"));
        std::fs::rename(dir.join(format!("{model}.csv")), &w).unwrap();
        host_cycle(dir, model);
        let (hw, rw) = shared::read_csv(&w);
        let (hl, rl) = shared::read_csv(&dir.join(format!("{model}.csv")));
        assert_eq!(hw, hl);
        assert_eq!(rw.len(), 988, "{model}: one cycle");
        // Relative to each output's largest magnitude over the cycle: the runs first differ
        // in the loop (its platform-dependent inputs are the C library's sin/cos of the
        // reference), the loop carries that last-bit difference on, and
        // an output crossing zero (the knee acceleration −0.0064 rad/s² between peaks of
        // ±40) has no meaningful elementwise relative error.
        let scale: Vec<f64> = (0..hl.len())
            .map(|j| rl.iter().map(|r| r[j].abs()).fold(0.0, f64::max))
            .collect();
        for (x, y) in rw.iter().zip(&rl) {
            for ((u, v), s) in x.iter().zip(y).zip(&scale) {
                total += 1;
                identical += usize::from(u.to_bits() == v.to_bits());
                if u != v {
                    worst = worst.max((u - v).abs() / v.abs().max(f64::MIN_POSITIVE));
                    worst_of_scale = worst_of_scale.max((u - v).abs() / s);
                }
                assert!(
                    (u - v).abs() <= 1e-12 * s,
                    "{label} {model}: {u} vs {v} (largest magnitude of the output {s})"
                );
            }
        }
    }
    eprintln!(
        "{label} vs linux64: {identical} of {total} values bit-identical, worst difference \
         {worst_of_scale:e} of the output's largest magnitude ({worst:e} of the value itself)"
    );
}

#[test]
#[ignore = "needs the portable build (cargo run --release -- dist --install-tools --arm-cli) and qemu-user (Debian package)"]
fn aarch64_linux_runs_under_qemu_like_linux64() {
    let so = built(AARCH64_FMU);
    let exe = built(AARCH64_MASTER);
    let sysroot = Path::new("/usr/aarch64-linux-gnu");
    assert!(
        sysroot.join("lib/ld-linux-aarch64.so.1").exists(),
        "{} has no aarch64 glibc: apt-get install libc6-dev-arm64-cross",
        sysroot.display()
    );
    for f in [&so, &exe] {
        assert_eq!(elf_machine(f), 183, "{}: not an aarch64 ELF", f.display());
        let (major, minor) = highest_glibc(f);
        eprintln!(
            "{}: highest GLIBC version required {major}.{minor}",
            f.display()
        );
        assert!(
            (major, minor) <= (2, 17),
            "{}: needs GLIBC_{major}.{minor}",
            f.display()
        );
    }
    let expected = host_fmi_exports();
    assert_eq!(exported_fmi_functions_elf(&so), expected);
    eprintln!(
        "aarch64-linux libkafo_fmu.so: {} bytes",
        std::fs::metadata(&so).unwrap().len()
    );

    // An FMI 2.0-layout archive with the host's linux64 and the aarch64 binary in
    // binaries/aarch64-linux/, the folder the aarch64 master looks for (non-standard in
    // FMI 2.0, FMI 3.0's platform tuple).
    let dir = package_beside_host(kafo_master::package::Platform::Aarch64Linux, so);
    assert_cycles_match_host("aarch64-linux", dir.path(), |args| {
        let mut c = Command::new("qemu-aarch64");
        c.arg("-L").arg(sysroot).arg(&exe).args(args);
        c
    });
}

/// SPEC §9: each .fmu with both shipped binaries (linux64 for glibc 2.17, win64) is at
/// most 1 MB (10^6 bytes, the stricter reading).
#[test]
#[ignore = "needs the portable build: cargo run --release -- dist --install-tools"]
fn every_fmu_with_linux64_and_win64_is_at_most_1_mb() {
    let so = built(LINUX64_FMU);
    let dll = built(WIN64_FMU);
    let dir = tempfile::tempdir().unwrap();
    package(
        dir.path(),
        &[
            (kafo_master::package::Platform::Linux64, so),
            (kafo_master::package::Platform::Win64, dll),
        ],
    );
    let mut sizes = Vec::new();
    for entry in kafo_fmu::fmu::registry() {
        let fmu = dir.path().join(format!("{}.fmu", entry.model_identifier));
        let len = std::fs::metadata(&fmu).expect("packaged FMU").len();
        sizes.push((entry.model_identifier, len));
    }
    eprintln!("FMU sizes with linux64 + win64 [bytes]: {sizes:?}");
    assert_eq!(sizes.len(), 5);
    for (model, len) in sizes {
        assert!(len <= 1_000_000, "{model}.fmu is {len} bytes, over 1 MB");
    }
}

/// The FMI 3.0 archives with the three shipped platforms (x86_64-linux for glibc 2.17,
/// x86_64-windows, aarch64-linux): each at most 2 MB, and the cross-built masters (kafo-run.exe
/// under wine, the aarch64 kafo-run under qemu) load their platform's binary from them and
/// agree with this host's run of the same archives.
#[test]
#[ignore = "needs the portable build (cargo run --release -- dist --install-tools --windows-cli --arm-cli), wine64 and qemu-user (Debian packages)"]
fn fmi3_archives_with_three_platforms_run_under_wine_and_qemu_like_the_host() {
    use kafo_master::package::Platform;
    let [linux, dll, arm, exe, arm_exe] = [
        LINUX64_FMU,
        WIN64_FMU,
        AARCH64_FMU,
        WIN64_MASTER,
        AARCH64_MASTER,
    ]
    .map(built);
    let dir = tempfile::tempdir().unwrap();
    package_version(
        true,
        dir.path(),
        &[
            (Platform::Linux64, linux),
            (Platform::Win64, dll),
            (Platform::Aarch64Linux, arm),
        ],
    );
    let mut sizes = Vec::new();
    for entry in kafo_fmu::fmu::registry() {
        let fmu = dir.path().join(format!("{}.fmu", entry.model_identifier));
        let archive = kafo_master::ExtractedFmu::extract(&fmu).expect("the archive opens");
        for folder in ["x86_64-linux", "x86_64-windows", "aarch64-linux"] {
            let ext = if folder == "x86_64-windows" {
                "dll"
            } else {
                "so"
            };
            let bin = archive.root().join(format!(
                "binaries/{folder}/{}.{ext}",
                entry.model_identifier
            ));
            assert!(bin.is_file(), "{} lacks {}", fmu.display(), bin.display());
        }
        let len = std::fs::metadata(&fmu).unwrap().len();
        sizes.push((entry.model_identifier, len));
        assert!(
            len <= 2_000_000,
            "{}.fmu (FMI 3.0) is {len} bytes, over 2 MB",
            entry.model_identifier
        );
    }
    eprintln!("FMI 3.0 FMU sizes with three platforms [bytes]: {sizes:?}");
    std::fs::copy(&exe, dir.path().join("kafo-run.exe")).unwrap();
    let prefix = tempfile::tempdir().unwrap();
    assert_cycles_match_host("x86_64-windows (FMI 3.0)", dir.path(), |args| {
        let mut c = Command::new("/usr/lib/wine/wine64");
        c.env("WINEPREFIX", prefix.path())
            .env("WINEDEBUG", "-all")
            .env("WINEDLLOVERRIDES", "mscoree,mshtml=")
            .arg("kafo-run.exe")
            .args(args);
        c
    });
    assert_cycles_match_host("aarch64-linux (FMI 3.0)", dir.path(), |args| {
        let mut c = Command::new("qemu-aarch64");
        c.arg("-L")
            .arg(kafo::dist::AARCH64_SYSROOT)
            .arg(&arm_exe)
            .args(args);
        c
    });
}
