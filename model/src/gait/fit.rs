//! The fitting pipeline: raw marker table → filtered markers → coordinates → Fourier series,
//! and the generator of `coefficients.rs` (`kafo fit-gait`).
//!
//! **Filtering.** Every marker coordinate is filtered over the whole 106-frame record with
//! the zero-lag 4th-order Butterworth of [`super::butterworth`] at 6 Hz (Winter's practice,
//! Winter's double-pass cutoff correction applied). Angles are computed from the filtered
//! markers, as Winter does. Frame 1 is the first frame of the record, and the odd-reflection
//! padding passes the end sample through unchanged, so any noise in frame 1 stays in the
//! stride start; the periodic fit then spreads it over the seam (see the closure report).
//!
//! **Stride and its endpoint.** The stride is toe-off frame 1 to toe-off frame 70, i.e. 69
//! frame intervals, T = 69/69.9 s. Frame 70 is the same gait event as frame 1 but the data
//! are not exactly periodic there (the closure gap is reported). The fit uses frames 1..=69
//! at s = (frame − 1)/69 as exactly one period: each phase is sampled once and uniformly, so
//! the least-squares normal equations are diagonal and the fit equals the truncated discrete
//! Fourier transform — adding a harmonic does not change the lower ones, and frame 70 is not
//! counted twice. Frame 70 is kept as a check (the series at s = 1 ≡ s = 0 against it).
//!
//! **Forward speed.** stride length = x_hip(70) − x_hip(1) (filtered), speed = length / T.
//! Taking the endpoint difference (rather than a regression slope) makes the detrended hip x
//! exactly periodic across the seam, which a periodic series needs.
//!
//! **Number of harmonics.** For each coordinate, the smallest N whose RMS residual over the
//! 69 stride samples is ≤ 0.5° (angles) or ≤ 0.5 mm (hip position); the angles then share
//! the largest of their N (below). These tolerances are
//! below the marker noise Winter reports (a few mm, ≈ 1° on segment angles), so the series
//! reproduce the filtered data to within its own uncertainty. The position tolerance is the
//! tighter one because the hip accelerations feed the estimated ground reaction force: a
//! 0.5 mm harmonic at 4/T ≈ 4 Hz is ≈ 0.3 m/s² (3 % of g), 1 mm would allow twice that (with
//! 1 mm the vertical hip would get only 3 harmonics). N is also capped at
//! [`MAX_HARMONICS`]: above ≈ 8 harmonics (8/T ≈ 8 Hz) the 6 Hz filter has removed the signal,
//! so further harmonics would only fit residual noise and the non-periodic seam (overfitting).
//! The report prints RMS versus N for every coordinate so the choice can be checked.
//!
//! **One N for the angles.** The leg's segment angles are sums of the fitted coordinates
//! (θ_thigh = θ_HAT + φ_hip, θ_leg = θ_thigh − φ_knee, θ_foot = θ_leg + φ_ankle − 90°), and
//! a Fourier truncation is linear only at a common N. With N chosen per angle the thigh
//! inherited harmonics of −θ_HAT that it does not have, amplified by (2πn/T)² in its
//! angular acceleration. So the four angles (HAT, hip, knee, ankle) are fitted with the
//! largest N the rule picks for any of them; then every segment and joint angle is the
//! N-harmonic truncation of its own filtered data. The hip-marker position keeps its own N:
//! it is not a term of any angle. The effect on the joint moments: docs/validation.md.

use std::fmt::Write as _;
use std::path::Path;

use super::angles::SegmentAngles;
use super::butterworth::Butterworth2;
use super::fourier::FourierSeries;
use super::winter::{
    parse_marker_table, Marker, MarkerTable, FRAME_RATE, HEEL_CONTACT_FRAME, NEXT_TOE_OFF_FRAME,
    RAW_MARKERS_FILE, TOE_OFF_FRAME,
};
use super::{FootGeometry, GaitTrajectory, SegmentLengths, TrialBody, COORDINATE_NAMES};

/// Low-pass cutoff for the markers (Hz).
pub const CUTOFF_HZ: f64 = 6.0;
/// Largest number of harmonics considered (see the module documentation).
pub const MAX_HARMONICS: usize = 8;
/// RMS tolerance for the angle coordinates (rad): 0.5°.
pub const ANGLE_TOLERANCE: f64 = 0.5 * std::f64::consts::PI / 180.0;
/// RMS tolerance for the hip position coordinates (m).
pub const POSITION_TOLERANCE: f64 = 0.5e-3;

/// The samples the series are fitted to.
#[derive(Debug, Clone, PartialEq)]
pub struct StrideSamples {
    /// Phase of frames 1..=69.
    pub phase: Vec<f64>,
    /// Per coordinate (in [`COORDINATE_NAMES`] order), the values at frames 1..=69.
    pub values: [Vec<f64>; 6],
    /// Per coordinate, the value at frame 70 (end of the stride, not fitted).
    pub end_values: [f64; 6],
}

/// Result of the pipeline.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitFit {
    pub trajectory: GaitTrajectory,
    /// Chosen number of harmonics per coordinate.
    pub harmonics: [usize; 6],
    /// RMS residual over the stride samples for N = 0..=MAX_HARMONICS, per coordinate.
    pub rms_by_harmonics: [Vec<f64>; 6],
    pub samples: StrideSamples,
    /// FNV-1a 64 of the raw table text, written into the generated file's header.
    pub source_fnv1a: u64,
}

/// FNV-1a, 64 bit: a dependency-free fingerprint of the input text.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

pub(crate) fn filter_markers(raw: &MarkerTable) -> Result<MarkerTable, String> {
    let filter = Butterworth2::lowpass(CUTOFF_HZ, FRAME_RATE)?;
    let mut out = raw.clone();
    for (m, traj) in out.markers.iter_mut().enumerate() {
        for axis in 0..2 {
            let x: Vec<f64> = raw.markers[m].iter().map(|p| p[axis]).collect();
            let y = filter
                .filtfilt(&x)
                .map_err(|e| format!("filtering marker {}: {e}", Marker::ALL[m].header()))?;
            for (p, v) in traj.iter_mut().zip(y) {
                p[axis] = v;
            }
        }
    }
    Ok(out)
}

fn rms_residual(series: &FourierSeries, phase: &[f64], value: &[f64]) -> f64 {
    let ss: f64 = phase
        .iter()
        .zip(value)
        .map(|(&s, &v)| (series.value(s) - v).powi(2))
        .sum();
    (ss / phase.len() as f64).sqrt()
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    s / n as f64
}

/// The RMS tolerance of coordinate `c` (in [`COORDINATE_NAMES`] order).
pub fn tolerance(c: usize) -> f64 {
    if c < 2 {
        POSITION_TOLERANCE
    } else {
        ANGLE_TOLERANCE
    }
}

/// One coordinate fitted by the harmonic rule.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleFit {
    pub series: FourierSeries,
    /// The chosen N.
    pub harmonics: usize,
    /// RMS residual over the samples for N = 0..=MAX_HARMONICS.
    pub rms_by_harmonics: Vec<f64>,
}

impl RuleFit {
    /// RMS residual of the chosen series.
    pub fn rms(&self) -> f64 {
        self.rms_by_harmonics[self.harmonics]
    }
}

/// Least-squares fits of one coordinate for N = 0..=MAX_HARMONICS with their RMS residuals.
struct Candidates {
    fits: Vec<FourierSeries>,
    rms: Vec<f64>,
}

impl Candidates {
    fn new(phase: &[f64], value: &[f64]) -> Result<Self, String> {
        let fits = (0..=MAX_HARMONICS)
            .map(|n| FourierSeries::fit(phase, value, n))
            .collect::<Result<Vec<_>, _>>()?;
        let rms = fits.iter().map(|s| rms_residual(s, phase, value)).collect();
        Ok(Self { fits, rms })
    }

    /// The smallest N whose RMS residual is ≤ `tol`.
    fn rule(&self, tol: f64) -> Result<usize, String> {
        self.rms.iter().position(|&r| r <= tol).ok_or_else(|| {
            format!(
                "no fit up to {MAX_HARMONICS} harmonics reaches the RMS tolerance {tol:e} \
                 (best {:e}); the data do not look like a smooth stride",
                self.rms[MAX_HARMONICS]
            )
        })
    }

    fn take(mut self, n: usize) -> RuleFit {
        RuleFit {
            series: self.fits.swap_remove(n),
            harmonics: n,
            rms_by_harmonics: self.rms,
        }
    }
}

/// The harmonic rule (module documentation): least-squares fits for N = 0..=MAX_HARMONICS,
/// the smallest N whose RMS residual is ≤ `tol`. Also used for users' trials
/// ([`super::trial`]), whose phases need not be uniform.
pub fn fit_by_harmonic_rule(phase: &[f64], value: &[f64], tol: f64) -> Result<RuleFit, String> {
    let c = Candidates::new(phase, value)?;
    let n = c.rule(tol)?;
    Ok(c.take(n))
}

/// The harmonic rule for angles that are added to one another (module documentation, "One
/// N for the angles"): each angle's N by the rule at [`ANGLE_TOLERANCE`], then all fitted
/// with the largest. An error names the index in `values` of the angle that failed.
pub fn fit_angles_by_harmonic_rule(
    phase: &[f64],
    values: &[&[f64]],
) -> Result<Vec<RuleFit>, (usize, String)> {
    let mut candidates = Vec::with_capacity(values.len());
    let mut n = 0;
    for (k, v) in values.iter().enumerate() {
        let c = Candidates::new(phase, v).map_err(|e| (k, e))?;
        n = n.max(c.rule(ANGLE_TOLERANCE).map_err(|e| (k, e))?);
        candidates.push(c);
    }
    Ok(candidates.into_iter().map(|c| c.take(n)).collect())
}

/// Runs the pipeline on the text of the raw marker table.
pub fn fit_gait(raw_text: &str) -> Result<GaitFit, String> {
    let raw = parse_marker_table(raw_text)?;
    let f = filter_markers(&raw)?;
    let first = f.row_of(TOE_OFF_FRAME)?;
    let end = f.row_of(NEXT_TOE_OFF_FRAME)?;
    let hc = f.row_of(HEEL_CONTACT_FRAME)?;
    let intervals = end - first;
    let stride_duration = intervals as f64 / FRAME_RATE;
    let heel_contact_phase = (hc - first) as f64 / intervals as f64;

    let seg = SegmentAngles::from_markers(&f)?;
    let joints = seg.joints();
    let hip = f.marker(Marker::Hip);
    let stride_length = hip[end][0] - hip[first][0];
    let forward_speed = stride_length / stride_duration;

    let rows = first..=end;
    let detrended_x: Vec<f64> = rows
        .clone()
        .map(|k| hip[k][0] - forward_speed * (k - first) as f64 / FRAME_RATE)
        .collect();
    let hip_y: Vec<f64> = rows.clone().map(|k| hip[k][1]).collect();
    let pick = |v: &[f64]| v[first..=end].to_vec();
    let full: [Vec<f64>; 6] = [
        detrended_x,
        hip_y,
        pick(&seg.hat),
        pick(&joints.hip),
        pick(&joints.knee),
        pick(&joints.ankle),
    ];
    let phase: Vec<f64> = (0..intervals)
        .map(|k| k as f64 / intervals as f64)
        .collect();
    let values: [Vec<f64>; 6] = full.clone().map(|v| v[..intervals].to_vec());
    let end_values: [f64; 6] = std::array::from_fn(|c| full[c][intervals]);

    let mut harmonics = [0usize; 6];
    let mut rms_by_harmonics: [Vec<f64>; 6] = Default::default();
    let mut series: Vec<FourierSeries> = Vec::with_capacity(6);
    let mut keep = |c: usize, fit: RuleFit| {
        harmonics[c] = fit.harmonics;
        rms_by_harmonics[c] = fit.rms_by_harmonics;
        series.push(fit.series);
    };
    // Hip-marker x and y: each its own N; HAT, hip, knee, ankle: one N.
    for c in 0..2 {
        let fit = fit_by_harmonic_rule(&phase, &values[c], tolerance(c))
            .map_err(|e| format!("{}: {e}", COORDINATE_NAMES[c]))?;
        keep(c, fit);
    }
    let angles: Vec<&[f64]> = values[2..].iter().map(Vec::as_slice).collect();
    let fits = fit_angles_by_harmonic_rule(&phase, &angles)
        .map_err(|(k, e)| format!("{}: {e}", COORDINATE_NAMES[2 + k]))?;
    for (k, fit) in fits.into_iter().enumerate() {
        keep(2 + k, fit);
    }

    // Segment lengths and foot geometry: means over the fitted stride frames.
    let stride_rows = first..end;
    let dist = |a: Marker, b: Marker| {
        let (pa, pb) = (f.marker(a), f.marker(b));
        mean(
            stride_rows
                .clone()
                .map(|k| (pb[k][0] - pa[k][0]).hypot(pb[k][1] - pa[k][1])),
        )
    };
    let in_foot_frame = |m: Marker| -> [f64; 2] {
        let (p, a) = (f.marker(m), f.marker(Marker::Ankle));
        let local = |k: usize| {
            let (s, c) = seg.foot[k].sin_cos();
            let (dx, dy) = (p[k][0] - a[k][0], p[k][1] - a[k][1]);
            [c * dx + s * dy, -s * dx + c * dy]
        };
        [
            mean(stride_rows.clone().map(|k| local(k)[0])),
            mean(stride_rows.clone().map(|k| local(k)[1])),
        ]
    };
    let segments = SegmentLengths {
        thigh: dist(Marker::Knee, Marker::Hip),
        leg: dist(Marker::Ankle, Marker::Knee),
        hat: dist(Marker::Hip, Marker::RibCage),
        foot: FootGeometry {
            heel: in_foot_frame(Marker::Heel),
            mt5: in_foot_frame(Marker::Mt5),
            toe: in_foot_frame(Marker::Toe),
        },
    };

    let mut it = series.into_iter();
    let mut next = || {
        it.next()
            .ok_or_else(|| "internal: missing series".to_string())
    };
    let trajectory = GaitTrajectory {
        hip_x: next()?,
        hip_y: next()?,
        hat: next()?,
        hip: next()?,
        knee: next()?,
        ankle: next()?,
        stride_duration,
        forward_speed,
        heel_contact_phase,
        segments,
        measured_grf: None,
        body: TrialBody::NONE,
        hip_path_measured: false,
    };
    Ok(GaitFit {
        trajectory,
        harmonics,
        rms_by_harmonics,
        samples: StrideSamples {
            phase,
            values,
            end_values,
        },
        source_fnv1a: fnv1a64(raw_text.as_bytes()),
    })
}

/// Reads `winter_table_a1_raw_markers.txt` from `data_dir` and runs [`fit_gait`].
pub fn fit_gait_from_dir(data_dir: &Path) -> Result<GaitFit, String> {
    let path = data_dir.join(RAW_MARKERS_FILE);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    fit_gait(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Human-readable summary: RMS versus N, the choice, closure gaps, lengths and landmarks.
pub fn report(fit: &GaitFit) -> String {
    let tr = &fit.trajectory;
    let mut r = String::new();
    let deg = 180.0 / std::f64::consts::PI;
    let _ = writeln!(
        r,
        "Winter Table A.1, stride frames {TOE_OFF_FRAME}..{NEXT_TOE_OFF_FRAME} \
         (T = {:.4} s), {CUTOFF_HZ} Hz zero-lag Butterworth",
        tr.stride_duration
    );
    let _ = writeln!(
        r,
        "forward speed {:.4} m/s, stride length {:.4} m, heel contact at phase {:.4}",
        tr.forward_speed,
        tr.stride_length(),
        tr.heel_contact_phase
    );
    let _ = writeln!(r, "RMS residual vs number of harmonics N (mm or deg):");
    let _ = write!(r, "{:>6}", "N");
    for name in COORDINATE_NAMES {
        let _ = write!(r, "{name:>9}");
    }
    let _ = writeln!(r);
    for n in 0..=MAX_HARMONICS {
        let _ = write!(r, "{n:>6}");
        for c in 0..6 {
            let unit = if c < 2 { 1e3 } else { deg };
            let mark = if fit.harmonics[c] == n { '*' } else { ' ' };
            let _ = write!(r, "{:>8.3}{mark}", fit.rms_by_harmonics[c][n] * unit);
        }
        let _ = writeln!(r);
    }
    let _ = writeln!(
        r,
        "(* = chosen: hip_x, hip_y the smallest N with RMS <= 0.5 mm; the angles one N, \
         the largest of their smallest N with RMS <= 0.5 deg)"
    );
    let _ = writeln!(
        r,
        "closure at frame 70 (data(70) - data(1); series(1) - data(70)):"
    );
    for (c, s) in tr.series().iter().enumerate() {
        let unit = if c < 2 { 1e3 } else { deg };
        let _ = writeln!(
            r,
            "  {:>6}: {:+8.3}  {:+8.3}",
            COORDINATE_NAMES[c],
            (fit.samples.end_values[c] - fit.samples.values[c][0]) * unit,
            (s.value(0.0) - fit.samples.end_values[c]) * unit
        );
    }
    let sg = &tr.segments;
    let _ = writeln!(
        r,
        "lengths (m): thigh {:.4}, leg {:.4}, HAT {:.4}; foot (ankle frame) heel {:?}, mt5 {:?}, toe {:?}",
        sg.thigh,
        sg.leg,
        sg.hat,
        sg.foot.heel.map(|v| (v * 1e4).round() / 1e4),
        sg.foot.mt5.map(|v| (v * 1e4).round() / 1e4),
        sg.foot.toe.map(|v| (v * 1e4).round() / 1e4)
    );
    let l = tr.landmarks();
    let _ = writeln!(
        r,
        "landmarks (deg): knee at heel contact {:.1}, loading peak {:.1} at {:.3} after HC, \
         mid-stance min {:.1}, at toe-off {:.1}, swing peak {:.1} at {:.3} after HC; \
         ankle min after toe-off {:.1} at phase {:.3}; hip max {:.1}, min {:.1}",
        l.knee_at_heel_contact * deg,
        l.knee_loading_peak * deg,
        l.knee_loading_peak_from_hc,
        l.knee_midstance_min * deg,
        l.knee_at_toe_off * deg,
        l.knee_swing_peak * deg,
        l.knee_swing_peak_from_hc,
        l.ankle_min_after_toe_off * deg,
        l.ankle_min_after_toe_off_phase,
        l.hip_max * deg,
        l.hip_min * deg
    );
    r
}

fn write_series(out: &mut String, name: &str, s: &FourierSeries) {
    let _ = writeln!(out, "    {name}: FourierSeries {{");
    let _ = writeln!(out, "        mean: {:?},", s.mean);
    for (field, coeffs) in [("cos", &s.cos), ("sin", &s.sin)] {
        let items: Vec<String> = coeffs.iter().map(|c| format!("{c:?}")).collect();
        let joined = items.join(", ");
        let one_line = format!("        {field}: Cow::Borrowed(&[{joined}]),");
        // Mirror rustfmt's defaults (checked against rustfmt 1.9): the elements stay on one
        // line while they take at most 60 columns (`array_width`) and the line fits in 100,
        // otherwise one element per line (the literals exceed the short-item threshold).
        if joined.len() <= 60 && one_line.len() <= 100 {
            let _ = writeln!(out, "{one_line}");
        } else {
            let _ = writeln!(out, "        {field}: Cow::Borrowed(&[");
            for item in &items {
                let _ = writeln!(out, "            {item},");
            }
            let _ = writeln!(out, "        ]),");
        }
    }
    let _ = writeln!(out, "    }},");
}

/// Source text of `coefficients.rs` for a fit (rustfmt-clean; `{:?}` float formatting
/// round-trips every f64 exactly).
pub fn generate_rust_source(fit: &GaitFit) -> String {
    let tr = &fit.trajectory;
    let mut o = String::new();
    let h = &fit.harmonics;
    let _ = writeln!(o, "//! Generated by `kafo fit-gait`; do not edit by hand.");
    let _ = writeln!(o, "//!");
    let _ = writeln!(
        o,
        "//! Source: Winter, Biomechanics and Motor Control of Human Movement, Appendix A,"
    );
    let _ = writeln!(
        o,
        "//! Table A.1 raw markers (`{RAW_MARKERS_FILE}`, FNV-1a 64 {:#018x}),",
        fit.source_fnv1a
    );
    let _ = writeln!(
        o,
        "//! stride frames {TOE_OFF_FRAME}..{NEXT_TOE_OFF_FRAME} (toe-off to toe-off), {CUTOFF_HZ} Hz zero-lag Butterworth."
    );
    let _ = writeln!(
        o,
        "//! Harmonics: hip_x {}, hip_y {}, hat {}, hip {}, knee {}, ankle {}.",
        h[0], h[1], h[2], h[3], h[4], h[5]
    );
    let _ = writeln!(o);
    let _ = writeln!(o, "use std::borrow::Cow;");
    let _ = writeln!(o);
    let _ = writeln!(o, "use super::fourier::FourierSeries;");
    let _ = writeln!(
        o,
        "use super::{{FootGeometry, GaitTrajectory, SegmentLengths, TrialBody}};"
    );
    let _ = writeln!(o);
    let _ = writeln!(o, "/// Winter's stride as fitted by `kafo fit-gait`.");
    let _ = writeln!(o, "pub const WINTER: GaitTrajectory = GaitTrajectory {{");
    for (name, s) in COORDINATE_NAMES.iter().zip(tr.series()) {
        write_series(&mut o, name, s);
    }
    let _ = writeln!(o, "    stride_duration: {:?},", tr.stride_duration);
    let _ = writeln!(o, "    forward_speed: {:?},", tr.forward_speed);
    let _ = writeln!(o, "    heel_contact_phase: {:?},", tr.heel_contact_phase);
    let sg = &tr.segments;
    let _ = writeln!(o, "    segments: SegmentLengths {{");
    let _ = writeln!(o, "        thigh: {:?},", sg.thigh);
    let _ = writeln!(o, "        leg: {:?},", sg.leg);
    let _ = writeln!(o, "        hat: {:?},", sg.hat);
    let _ = writeln!(o, "        foot: FootGeometry {{");
    for (name, p) in [
        ("heel", sg.foot.heel),
        ("mt5", sg.foot.mt5),
        ("toe", sg.foot.toe),
    ] {
        let _ = writeln!(o, "            {name}: [{:?}, {:?}],", p[0], p[1]);
    }
    let _ = writeln!(o, "        }},");
    let _ = writeln!(o, "    }},");
    let _ = writeln!(o, "    measured_grf: None,");
    let _ = writeln!(o, "    body: TrialBody::NONE,");
    let _ = writeln!(o, "    hip_path_measured: false,");
    let _ = writeln!(o, "}};");
    o
}

/// `kafo fit-gait`: fits the raw table in `data_dir`, writes the generated source to
/// `out_file` and returns the report.
pub fn fit_gait_command(data_dir: &Path, out_file: &Path) -> Result<String, String> {
    let fit = fit_gait_from_dir(data_dir)?;
    let src = generate_rust_source(&fit);
    std::fs::write(out_file, &src)
        .map_err(|e| format!("cannot write {}: {e}", out_file.display()))?;
    let mut r = report(&fit);
    let _ = writeln!(r, "wrote {} ({} bytes)", out_file.display(), src.len());
    Ok(r)
}
