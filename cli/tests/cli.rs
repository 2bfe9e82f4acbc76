//! The `kafo` command line: runs the built binary.

use std::path::PathBuf;
use std::process::{Command, Output};

fn kafo(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kafo"))
        .args(args)
        .output()
        .expect("the kafo binary runs")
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
    let o = kafo(&[
        "inverse-dynamics",
        "--body-mass",
        "56.7",
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(&out).expect("csv written");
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
    let o = kafo(&["inverse-dynamics", "--out", out.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(&out).expect("csv written");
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
    assert!(
        stderr(&o).contains("unknown option '--bogus'"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn unknown_command_fails() {
    let o = kafo(&["no-such-command"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("unknown command"), "{}", stderr(&o));
}

#[test]
fn help_lists_inverse_dynamics() {
    let o = kafo(&["help"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("kafo inverse-dynamics"));
}
