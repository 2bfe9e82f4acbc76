//! Bytes → the user-trial CSV reader (`load_trial`: parse and fit, against the embedded
//! Winter stride, as `gait.trial_file` does). Any text must give a trial or a TrialError,
//! never a panic, a hang or a huge allocation; an accepted trial must be usable: a positive
//! finite stride duration, finite speed, heel contact inside the stride and finite series.
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

use kafo_fmu::model::gait::trial::load_trial;
use kafo_fmu::model::gait::GaitTrajectory;

fuzz_target!(|data: &[u8]| {
    static WINTER: OnceLock<GaitTrajectory> = OnceLock::new();
    let embedded = WINTER.get_or_init(GaitTrajectory::winter);
    // The FMU reads the file as UTF-8 and refuses anything else; lossy decoding keeps the
    // mutated bytes useful to the parser.
    let text = String::from_utf8_lossy(data);
    let Ok(fit) = load_trial(&text, embedded) else {
        return;
    };
    let g = &fit.trajectory;
    assert!(g.stride_duration.is_finite() && g.stride_duration > 0.0);
    assert!(g.forward_speed.is_finite());
    assert!(g.heel_contact_phase > 0.0 && g.heel_contact_phase < 1.0);
    for series in [&g.hip_x, &g.hip_y, &g.hat, &g.hip, &g.knee, &g.ankle] {
        for k in 0..8 {
            let (q, dq, ddq) = series.eval(k as f64 / 8.0);
            assert!(q.is_finite() && dq.is_finite() && ddq.is_finite());
        }
    }
    let _ = fit.report();
});
