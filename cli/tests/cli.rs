//! The `kafo` command line: runs the built binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

#[path = "../../tests/common/mod.rs"]
mod common;
use common::trial_text;

fn kafo(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kafo"))
        .args(args)
        .output()
        .expect("the kafo binary runs")
}

/// `kafo args`, which must exit 0.
fn kafo_ok(args: &[&str]) -> Output {
    let o = kafo(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    o
}

fn utf8(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// What `kafo inverse-dynamics --out <out> <extra>` writes (it must exit 0).
fn inverse_dynamics_with(out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["inverse-dynamics", "--out", utf8(out)];
    args.extend_from_slice(extra);
    kafo_ok(&args);
    std::fs::read_to_string(out).expect("csv written")
}

/// `kafo inverse-dynamics --trial <trial> --out <out>`.
fn inverse_dynamics_of(trial: &Path, out: &Path) -> Output {
    kafo(&[
        "inverse-dynamics",
        "--trial",
        utf8(trial),
        "--out",
        utf8(out),
    ])
}

/// Winter's stride as `kafo export-trial --out <path>` writes it.
fn export_trial(path: &Path) -> String {
    kafo_ok(&["export-trial", "--out", utf8(path)]);
    std::fs::read_to_string(path).expect("trial")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh scratch directory under the target's temporary directory.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

#[test]
fn inverse_dynamics_writes_the_trial_frames() {
    let out = scratch("id").join("id.csv");
    let csv = inverse_dynamics_with(&out, &["--body-mass", "56.7"]);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "frame,time,phase,hip_angle,knee_angle,ankle_angle,grf_x,grf_y,cop_x,\
         hip_torque,knee_torque,ankle_torque"
    );
    assert_eq!(lines.len(), 71);
    for (k, l) in lines[1..].iter().enumerate() {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
        assert_eq!(v.len(), 12);
        assert_eq!(v[0], (k + 1) as f64);
    }
    assert_eq!(csv, kafo_fmu::model::mechanics::inverse_dynamics_csv(56.7));
}

#[test]
fn inverse_dynamics_default_mass_and_missing_out() {
    let out = scratch("id-default").join("id.csv");
    let csv = inverse_dynamics_with(&out, &[]);
    assert_eq!(
        csv,
        kafo_fmu::model::mechanics::inverse_dynamics_csv(
            kafo_fmu::model::mechanics::DEFAULT_BODY_MASS
        )
    );

    let o = kafo(&["inverse-dynamics"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--out"), "{}", stderr(&o));
}

#[test]
fn inverse_dynamics_rejects_a_bad_mass() {
    let dir = scratch("id-bad");
    for mass in ["0", "-5", "nan", "inf", "heavy"] {
        let out = dir.join("bad.csv");
        let o = kafo(&[
            "inverse-dynamics",
            "--body-mass",
            mass,
            "--out",
            out.to_str().expect("utf-8"),
        ]);
        assert!(!o.status.success(), "mass {mass} accepted");
        let e = stderr(&o);
        assert!(e.contains("mass"), "mass {mass}: {e}");
        assert!(!out.exists(), "mass {mass} wrote a file");
    }
}

#[test]
fn simulate_reports_missing_fmu_and_unknown_options() {
    let o = kafo(&[
        "simulate",
        "--stop-time",
        "1",
        "--step",
        "0.01",
        "--out",
        "x.csv",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--fmu"), "{}", stderr(&o));

    let o = kafo(&["simulate", "--bogus", "1"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("'--bogus'"), "{}", stderr(&o));
}

#[test]
fn unknown_command_fails() {
    let o = kafo(&["no-such-command"]);
    assert!(!o.status.success());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("'no-such-command'"), "{}", stderr(&o));
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

const SUBCOMMANDS: [&str; 10] = [
    "build",
    "model-description",
    "simulate",
    "fit-gait",
    "export-trial",
    "inverse-dynamics",
    "tune",
    "final-time",
    "cross-check",
    "dist",
];

#[test]
fn help_lists_every_command() {
    for args in [&["help"][..], &["--help"], &["-h"]] {
        let o = kafo(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        for c in SUBCOMMANDS {
            assert!(stdout(&o).contains(c), "{args:?} lacks {c}: {}", stdout(&o));
        }
    }
}

#[test]
fn every_subcommand_has_help() {
    for c in SUBCOMMANDS {
        let o = kafo(&[c, "--help"]);
        assert!(o.status.success(), "{c} --help: {}", stderr(&o));
        assert!(
            stdout(&o).contains(&format!("Usage: kafo {c}")),
            "{c}: {}",
            stdout(&o)
        );
        let o = kafo(&["help", c]);
        assert!(o.status.success(), "help {c}: {}", stderr(&o));
    }
}

#[test]
fn tune_help_documents_beta() {
    let o = kafo(&["tune", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    assert!(out.contains("--beta"), "{out}");
    assert!(out.contains("Nelder"), "{out}");
}

#[test]
fn version_prints_the_package_version() {
    let o = kafo_ok(&["--version"]);
    assert_eq!(
        stdout(&o).trim(),
        format!("kafo {}", env!("CARGO_PKG_VERSION"))
    );
}

#[test]
fn usage_errors_exit_non_zero_and_name_the_problem() {
    let cases: [(&[&str], &str); 10] = [
        (&["tune", "--no-such-option"], "'--no-such-option'"),
        (&["build", "--bogus", "x"], "'--bogus'"),
        (&["inverse-dynamics", "--out"], "--out"),
        (
            &[
                "simulate",
                "--fmu",
                "x.fmu",
                "--stop-time",
                "nan",
                "--step",
                "0.1",
                "--out",
                "x.csv",
            ],
            "--stop-time",
        ),
        (
            &[
                "simulate",
                "--fmu",
                "x.fmu",
                "--stop-time",
                "1",
                "--step",
                "inf",
                "--out",
                "x.csv",
            ],
            "--step",
        ),
        (
            &["tune", "--beta", "0.5", "--periodic-start", "yes"],
            "--periodic-start",
        ),
        (&["final-time", "--kp", "1", "--ki", "-inf"], "--ki"),
        (
            &["tune", "--beta", "0.5", "--segment", "shank=0.4"],
            "unknown segment 'shank' (known: thigh, leg, hat, heel, toe, ankle_height)",
        ),
        (
            &["final-time", "--kp", "1", "--ki", "1", "--segment", "leg=0"],
            "segment leg: needs a length > 0 in m, got '0'",
        ),
        (
            &["tune", "--beta", "0.5", "--duration", "nan"],
            "--duration",
        ),
    ];
    for (args, needle) in cases {
        let o = kafo(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn repeated_options_keep_the_last_value() {
    let out = scratch("id-repeat").join("id.csv");
    let csv = inverse_dynamics_with(&out, &["--body-mass", "-1", "--body-mass", "60"]);
    assert_eq!(csv, kafo_fmu::model::mechanics::inverse_dynamics_csv(60.0));
}

/// export-trial writes Winter's stride in the trial format; inverse-dynamics --trial reads
/// it back (one row per stride sample and the next toe-off), and refuses a bad trial with
/// its line and column and a non-zero exit.
#[test]
fn export_trial_round_trips_through_inverse_dynamics() {
    let dir = scratch("trial");
    let trial = dir.join("winter.csv");
    kafo_ok(&[
        "export-trial",
        "--grf",
        "--samples",
        "100",
        "--out",
        trial.to_str().expect("utf-8 path"),
    ]);
    let text = std::fs::read_to_string(&trial).expect("trial written");
    assert!(text.contains(
        "time [s],hip [deg],knee [deg],ankle [deg],hip_x [m],hip_y [m],hat [deg],grf_x [N],grf_y [N],cop_x [m]"
    ));
    let out = dir.join("id.csv");
    let o = inverse_dynamics_of(&trial, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("measured GRF used in stance"),
        "{}",
        stdout(&o)
    );
    let rows = std::fs::read_to_string(&out).expect("csv").lines().count();
    assert_eq!(rows, 1 + 101);

    let bad = dir.join("bad.csv");
    std::fs::write(&bad, text.replace("ankle [deg]", "ankle [degrees]")).expect("write");
    let o = inverse_dynamics_of(&bad, &out);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("line 4, column 4 (ankle): unknown unit 'degrees'"),
        "{}",
        stderr(&o)
    );
}

/// Winter's stride (`kafo export-trial`) with the knee negated, as a knee in OpenSim's sign
/// would come.
fn negated_knee_trial(dir: &std::path::Path) -> PathBuf {
    let plain = dir.join("winter.csv");
    let text = export_trial(&plain);
    let negated = trial_text::negate_knee(&text);
    let path = dir.join("negated.csv");
    std::fs::write(&path, negated).expect("write");
    path
}

/// A trial's plausibility warning reaches stderr and the command still succeeds: the
/// inverse dynamics of a negated knee, and `kafo build --trial` packing it. Winter's own
/// stride prints no warning.
#[test]
fn trial_warnings_go_to_stderr_with_exit_0() {
    let dir = scratch("warn");
    let trial = negated_knee_trial(&dir);
    let out = dir.join("id.csv");
    let o = inverse_dynamics_of(&trial, &out);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("kafo: warning: trial ")
            && e.contains("lines 4-203, column 3 (knee): the knee is below -5 deg")
            && e.contains("looks like a negated knee"),
        "{e}"
    );
    assert!(!stdout(&o).contains("warning"), "{}", stdout(&o));
    let o = inverse_dynamics_of(&dir.join("winter.csv"), &out);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));

    // The FMU binary of this profile, built first if this test runs before anything built
    // it (`cargo test` builds the CLI, not the cdylib).
    let library = common::host_library();
    let fmus = dir.join("fmus");
    let o = kafo(&[
        "build",
        "--trial",
        trial.to_str().expect("utf-8"),
        "--library",
        library.to_str().expect("utf-8"),
        "--out-dir",
        fmus.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("kafo build: warning: trial ")
            && stderr(&o).contains("looks like a negated knee"),
        "{}",
        stderr(&o)
    );
    assert!(fmus.join("KafoOrthosis.fmu").is_file());
}

/// A unit mistake is an error naming the column, the line and the unit to write (exit 1).
#[test]
fn unit_mistakes_name_the_unit_to_write() {
    let dir = scratch("units");
    let plain = dir.join("winter.csv");
    let text = export_trial(&plain);
    let bad = dir.join("rad.csv");
    std::fs::write(&bad, text.replace("knee [deg]", "knee [rad]")).expect("write");
    let out = dir.join("id.csv");
    let o = inverse_dynamics_of(&bad, &out);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains(", column 3 (knee): knee [rad] is ")
            && e.contains("the values look like degrees: write 'knee [deg]'"),
        "{e}"
    );
}

/// `inverse-dynamics` without a trial takes the body options on Winter's stride: Winter's own
/// thigh length given explicitly is the default output byte for byte, and a taller body
/// changes the torques (the same rule as the FMUs' patient.* parameters).
#[test]
fn inverse_dynamics_takes_the_body_without_a_trial() {
    let dir = scratch("id-body");
    let run = |name: &str, extra: &[&str]| inverse_dynamics_with(&dir.join(name), extra);
    let default = run("default.csv", &[]);
    let winter_thigh = format!(
        "thigh={}",
        kafo_fmu::model::gait::GaitTrajectory::winter()
            .segments
            .thigh
    );
    assert_eq!(run("thigh.csv", &["--segment", &winter_thigh]), default);
    assert_ne!(run("tall.csv", &["--height", "1.8"]), default);
}
