//! A user's own gait trial (SPEC §3, last bullet): the CSV text of `gait.trial_file`
//! parsed into a typed [`Trial`], then one stride fitted by the same Fourier pipeline and
//! harmonic rule as Winter's ([`super::fit::fit_by_harmonic_rule`],
//! [`super::fit::fit_angles_by_harmonic_rule`]) into a
//! [`GaitTrajectory`]. Every error names the line and, where there is one, the column
//! (1-based, as a spreadsheet counts them). The format (columns, units, the `# key =
//! value` settings — the stride's events and the body it was recorded on, carried as
//! [`super::TrialBody`] — and every error) is
//! documented in docs/gait-trials.md. Required columns are `time`, `hip`, `knee`, `ankle`;
//! coordinates the trial lacks are the embedded trial's series in phase, and measured
//! `grf_x`, `grf_y`, `cop_x` become a [`MeasuredGrf`]. An unknown `# word = ...` setting is
//! an error, so a misspelt setting is never ignored.
//!
//! **Fit.** The samples with toe_off ≤ t < toe_off + stride_duration, at phase
//! s = (t − toe_off)/stride_duration, are fitted per coordinate by least squares (SVD: the
//! phases need not be uniform) with the smallest number of harmonics N ≤ 8 whose RMS
//! residual is ≤ 0.5° (angles) or 0.5 mm (hip position); the angles the trial gives share
//! the largest of their N, as for Winter's stride (the segment angles are their sums). The
//! data are not low-pass filtered first (they are joint angles, not raw markers; the
//! truncation at ≤ 8 harmonics is itself a low-pass at 8/T); a stride the rule cannot
//! reproduce is an error. The hip x is
//! detrended by the endpoint difference x(toe_off + T) − x(toe_off) (linear interpolation),
//! as for Winter's stride.
//!
//! **Plausibility** ([`super::plausibility`]): before the fit, values that look like the
//! wrong unit (degrees in a `[rad]` column, millimetres in an `[m]` one) are an error naming
//! the unit to write; after it, [`TrialFit::warnings`] holds what the trial's data make
//! doubtful (a negated knee, a stride starting in stance, a hip height the leg geometry
//! cannot reach). Line numbers count LF, CRLF and CR line endings alike, after an optional
//! UTF-8 byte-order mark.

use std::f64::consts::PI;
use std::fmt;
use std::fmt::Write as _;

use csv::{ReaderBuilder, StringRecord, Trim};

use super::fit::{
    fit_angles_by_harmonic_rule, fit_by_harmonic_rule, tolerance, RuleFit, MAX_HARMONICS,
};
use super::plausibility::{self, TrialWarning};
use super::{GaitTrajectory, TrialBody, COORDINATE_NAMES};
use crate::mechanics::kinematics::Geometry;
use crate::mechanics::measured_grf::MeasuredGrf;

/// Largest |leg_line_offset| accepted (deg); Winter's markers give 1.18°.
pub const MAX_LEG_LINE_OFFSET_DEG: f64 = 30.0;

/// Fewest samples a stride must have: enough for every N ≤ [`MAX_HARMONICS`].
pub const MIN_STRIDE_SAMPLES: usize = 2 * MAX_HARMONICS + 1;

/// Why a trial was refused: where (line, column) and what.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialError {
    /// 1-based line of the text, when the error is at one place.
    pub line: Option<u64>,
    /// 1-based column and its header name.
    pub column: Option<(usize, String)>,
    pub message: String,
}

impl TrialError {
    fn at(line: Option<u64>, column: Option<(usize, &str)>, message: impl Into<String>) -> Self {
        TrialError {
            line,
            column: column.map(|(c, n)| (c, n.to_string())),
            message: message.into(),
        }
    }
}

impl fmt::Display for TrialError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.line, &self.column) {
            (Some(l), Some((c, n))) => write!(f, "line {l}, column {c} ({n}): {}", self.message),
            (Some(l), None) => write!(f, "line {l}: {}", self.message),
            (None, Some((c, n))) => write!(f, "column {c} ({n}): {}", self.message),
            (None, None) => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for TrialError {}

/// What a column measures, and so which units it accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quantity {
    Time,
    Angle,
    Position,
    Force,
}

impl Quantity {
    /// Factor to SI of a unit, `None` if the unit is not accepted.
    fn factor(self, unit: &str) -> Option<f64> {
        match (self, unit) {
            (Quantity::Time, "s") => Some(1.0),
            (Quantity::Angle, "deg") => Some(PI / 180.0),
            (Quantity::Angle, "rad") => Some(1.0),
            (Quantity::Position, "m") => Some(1.0),
            (Quantity::Position, "mm") => Some(1e-3),
            (Quantity::Force, "N") => Some(1.0),
            _ => None,
        }
    }

    fn units(self) -> &'static str {
        match self {
            Quantity::Time => "s",
            Quantity::Angle => "deg or rad",
            Quantity::Position => "m or mm",
            Quantity::Force => "N",
        }
    }
}

/// The columns a trial may have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    Time,
    Hip,
    Knee,
    Ankle,
    HipX,
    HipY,
    Hat,
    GrfX,
    GrfY,
    CopX,
}

const COLUMNS: [(Column, &str, Quantity); 10] = [
    (Column::Time, "time", Quantity::Time),
    (Column::Hip, "hip", Quantity::Angle),
    (Column::Knee, "knee", Quantity::Angle),
    (Column::Ankle, "ankle", Quantity::Angle),
    (Column::HipX, "hip_x", Quantity::Position),
    (Column::HipY, "hip_y", Quantity::Position),
    (Column::Hat, "hat", Quantity::Angle),
    (Column::GrfX, "grf_x", Quantity::Force),
    (Column::GrfY, "grf_y", Quantity::Force),
    (Column::CopX, "cop_x", Quantity::Position),
];

impl Column {
    pub fn name(self) -> &'static str {
        COLUMNS[self as usize].1
    }
}

/// A setting of a comment line, with the line it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setting {
    pub value: f64,
    pub line: u64,
}

/// The `# key = value` settings: the stride's events (times in s) and the body it was
/// recorded on (m, kg).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrialSettings {
    pub toe_off: Option<Setting>,
    pub stride_duration: Option<Setting>,
    pub heel_contact: Option<Setting>,
    pub body: TrialBody,
    /// The line of each body setting given, in [`TrialBody::entries`] order.
    pub body_lines: [Option<u64>; 9],
}

/// The known setting keys, for the error on an unknown one.
const SETTING_KEYS: &str = "toe_off, stride_duration, heel_contact, height, body_mass, \
                            thigh_length, leg_length, hat_length, heel_length, toe_length, ankle_height, \
                            leg_line_offset";

/// A parsed trial: every value in SI units (s, rad, m, N).
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Per [`Column`], its values and its 1-based column in the file.
    columns: [Option<(Vec<f64>, usize)>; 10],
    /// Per [`Column`], the unit of its header (`deg`, `rad`, `m`, `mm`, ...).
    units: [Option<String>; 10],
    /// The text line of each row.
    pub lines: Vec<u64>,
    /// The header's line.
    pub header_line: u64,
    pub settings: TrialSettings,
}

impl Trial {
    /// The values of a column, if the trial has it.
    pub fn column(&self, c: Column) -> Option<&[f64]> {
        self.columns[c as usize].as_ref().map(|(v, _)| v.as_slice())
    }

    /// The 1-based file column of a column, if present.
    pub fn file_column(&self, c: Column) -> Option<usize> {
        self.columns[c as usize].as_ref().map(|(_, k)| *k)
    }

    /// The unit a column's header gives, if present.
    pub fn unit(&self, c: Column) -> Option<&str> {
        self.units[c as usize].as_deref()
    }

    pub fn time(&self) -> &[f64] {
        self.column(Column::Time).unwrap_or(&[])
    }

    pub fn rows(&self) -> usize {
        self.lines.len()
    }

    pub fn has_measured_grf(&self) -> bool {
        self.column(Column::GrfX).is_some()
    }
}

fn is_setting_key(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_lowercase() || c == '_')
}

/// Reads the `# key = value` settings.
fn parse_settings(text: &str) -> Result<TrialSettings, TrialError> {
    let mut settings = TrialSettings::default();
    for (k, raw) in text.lines().enumerate() {
        let line = k as u64 + 1;
        let Some(rest) = raw.strip_prefix('#') else {
            continue;
        };
        let Some((key, value)) = rest.split_once('=') else {
            continue;
        };
        let key = key.trim();
        if !is_setting_key(key) {
            continue;
        }
        let value = value.trim();
        let twice = || TrialError::at(Some(line), None, format!("setting '{key}' given twice"));
        if let Some(k) = body_index(key) {
            // A body setting: a positive length in m (or a mass in kg), or the leg-line
            // offset, an angle in deg of either sign up to 30°.
            let unit = match key {
                "body_mass" => "kg",
                "leg_line_offset" => "deg",
                _ => "m",
            };
            let mut v = setting_number(key, value, unit, line)?;
            if unit == "deg" {
                if v.abs() > MAX_LEG_LINE_OFFSET_DEG {
                    return Err(TrialError::at(
                        Some(line),
                        None,
                        format!(
                            "setting '{key}' must be within +-{MAX_LEG_LINE_OFFSET_DEG} deg, got {value}"
                        ),
                    ));
                }
                v = v.to_radians();
            } else if v <= 0.0 {
                return Err(TrialError::at(
                    Some(line),
                    None,
                    format!("setting '{key}' must be > 0 {unit}, got {value}"),
                ));
            }
            let slot = settings.body.slot(key).expect("a body key has a slot");
            if slot.is_some() {
                return Err(twice());
            }
            *slot = Some(v);
            settings.body_lines[k] = Some(line);
            continue;
        }
        let slot = match key {
            "toe_off" => &mut settings.toe_off,
            "stride_duration" => &mut settings.stride_duration,
            "heel_contact" => &mut settings.heel_contact,
            _ => {
                return Err(TrialError::at(
                    Some(line),
                    None,
                    format!("unknown setting '{key}' (known: {SETTING_KEYS})"),
                ))
            }
        };
        if slot.is_some() {
            return Err(twice());
        }
        let v = setting_number(key, value, "s", line)?;
        *slot = Some(Setting { value: v, line });
    }
    Ok(settings)
}

/// Index of a body setting in [`TrialBody::entries`] order.
fn body_index(key: &str) -> Option<usize> {
    TrialBody::NONE
        .entries()
        .iter()
        .position(|(k, _)| *k == key)
}

/// The finite number of a setting's value, with an optional trailing `unit`.
fn setting_number(key: &str, value: &str, unit: &str, line: u64) -> Result<f64, TrialError> {
    let number = value.strip_suffix(unit).map_or(value, str::trim_end);
    let what = match unit {
        "s" => "a time in s",
        "kg" => "a mass in kg",
        "deg" => "an angle in deg",
        _ => "a length in m",
    };
    let v: f64 = number.parse().map_err(|_| {
        TrialError::at(
            Some(line),
            None,
            format!("setting '{key}': '{value}' is not {what}"),
        )
    })?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(TrialError::at(
            Some(line),
            None,
            format!("setting '{key}' must be finite, got {value}"),
        ))
    }
}

/// Splits a header field `name [unit]`.
fn split_header(field: &str) -> (&str, Option<&str>) {
    match field.split_once('[') {
        Some((name, rest)) => (
            name.trim(),
            Some(rest.strip_suffix(']').unwrap_or(rest).trim()),
        ),
        None => (field.trim(), None),
    }
}

fn csv_error(e: &csv::Error) -> TrialError {
    let line = e.position().map(|p| p.line());
    let message = match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("{len} fields, but the header has {expected_len}"),
        csv::ErrorKind::Utf8 { .. } => "not valid UTF-8".to_string(),
        _ => e.to_string(),
    };
    TrialError::at(line, None, message)
}

/// The text with a leading UTF-8 byte-order mark dropped and every line ending (CRLF, or a
/// lone CR) made LF. Needed for the line numbers: csv ends a record at the CR of a CRLF and
/// counts its LF only when it reads the next record, after taking that record's position,
/// so every row after the first CRLF was reported one line too early.
fn normalize_line_endings(text: &str) -> std::borrow::Cow<'_, str> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.contains('\r') {
        std::borrow::Cow::Owned(text.replace("\r\n", "\n").replace('\r', "\n"))
    } else {
        std::borrow::Cow::Borrowed(text)
    }
}

/// Parses the CSV text of a trial (see the module documentation). LF, CRLF or CR line
/// endings and a UTF-8 byte-order mark are accepted; lines are counted as an editor does.
pub fn parse_trial(text: &str) -> Result<Trial, TrialError> {
    let text = &*normalize_line_endings(text);
    let settings = parse_settings(text)?;
    let mut reader = ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(Trim::All)
        .from_reader(text.as_bytes());
    let header: StringRecord = reader.headers().map_err(|e| csv_error(&e))?.clone();
    // csv's header position does not count the comment lines before it (csv 1.4).
    let header_line = text
        .lines()
        .position(|l| !(l.starts_with('#') || l.trim_end_matches('\r').is_empty()))
        .map_or(1, |k| k as u64 + 1);
    if header.is_empty() || header.iter().all(str::is_empty) {
        return Err(TrialError::at(
            Some(header_line),
            None,
            "no header line (expected e.g. 'time [s],hip [deg],knee [deg],ankle [deg]')",
        ));
    }
    // Which Column each file column is, with its factor to SI.
    let mut layout: Vec<(Column, f64)> = Vec::with_capacity(header.len());
    let mut units: [Option<String>; 10] = Default::default();
    let mut seen: [Option<usize>; 10] = [None; 10];
    for (k, field) in header.iter().enumerate() {
        let col = k + 1;
        let (name, unit) = split_header(field);
        let Some(&(c, _, q)) = COLUMNS.iter().find(|(_, n, _)| *n == name) else {
            let known: Vec<&str> = COLUMNS.iter().map(|(_, n, _)| *n).collect();
            return Err(TrialError::at(
                Some(header_line),
                Some((col, field)),
                format!("unknown column '{name}' (known: {})", known.join(", ")),
            ));
        };
        if let Some(first) = seen[c as usize] {
            return Err(TrialError::at(
                Some(header_line),
                Some((col, name)),
                format!("duplicate column '{name}' (also column {first})"),
            ));
        }
        let Some(unit) = unit else {
            return Err(TrialError::at(
                Some(header_line),
                Some((col, name)),
                format!(
                    "no unit: write '{name} [{}]'",
                    q.units().split(' ').next().unwrap_or("")
                ),
            ));
        };
        let Some(factor) = q.factor(unit) else {
            return Err(TrialError::at(
                Some(header_line),
                Some((col, name)),
                format!("unknown unit '{unit}' (accepted: {})", q.units()),
            ));
        };
        seen[c as usize] = Some(col);
        units[c as usize] = Some(unit.to_string());
        layout.push((c, factor));
    }
    for required in [Column::Time, Column::Hip, Column::Knee, Column::Ankle] {
        if seen[required as usize].is_none() {
            return Err(TrialError::at(
                Some(header_line),
                None,
                format!("missing column '{}'", required.name()),
            ));
        }
    }
    let present = |c: Column| seen[c as usize].is_some();
    let group = |cols: &[Column]| {
        let n = cols.iter().filter(|&&c| present(c)).count();
        if n == 0 || n == cols.len() {
            Ok(())
        } else {
            let names: Vec<&str> = cols.iter().map(|c| c.name()).collect();
            let missing: Vec<&str> = cols
                .iter()
                .filter(|&&c| !present(c))
                .map(|c| c.name())
                .collect();
            Err(TrialError::at(
                Some(header_line),
                None,
                format!(
                    "columns {} go together: missing column '{}'",
                    names.join(", "),
                    missing.join("', '")
                ),
            ))
        }
    };
    group(&[Column::HipX, Column::HipY])?;
    group(&[Column::GrfX, Column::GrfY, Column::CopX])?;
    if present(Column::CopX) && !present(Column::HipX) {
        return Err(TrialError::at(
            Some(header_line),
            None,
            "missing column 'hip_x': measured ground reaction needs hip_x and hip_y \
             (cop_x is taken in their frame)",
        ));
    }

    let mut values: Vec<Vec<f64>> = vec![Vec::new(); layout.len()];
    let mut lines = Vec::new();
    let time_index = layout
        .iter()
        .position(|(c, _)| *c == Column::Time)
        .unwrap_or(0);
    let mut record = StringRecord::new();
    loop {
        match reader.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(csv_error(&e)),
        }
        let line = record.position().map_or(0, |p| p.line());
        for (k, field) in record.iter().enumerate() {
            let name = layout[k].0.name();
            let here = Some((k + 1, name));
            if field.is_empty() {
                return Err(TrialError::at(Some(line), here, "empty value"));
            }
            let v: f64 = field.parse().map_err(|_| {
                TrialError::at(Some(line), here, format!("'{field}' is not a number"))
            })?;
            if !v.is_finite() {
                return Err(TrialError::at(
                    Some(line),
                    here,
                    format!("'{field}' is not a finite number"),
                ));
            }
            values[k].push(v * layout[k].1);
        }
        let t = &values[time_index];
        if let [.., prev, now] = t.as_slice() {
            if now <= prev {
                return Err(TrialError::at(
                    Some(line),
                    Some((time_index + 1, "time")),
                    format!("time {now} s is not after the previous row's {prev} s"),
                ));
            }
        }
        lines.push(line);
    }
    if lines.len() < 2 {
        return Err(TrialError::at(
            Some(header_line),
            None,
            format!(
                "too short: {} data rows, a stride needs at least {MIN_STRIDE_SAMPLES}",
                lines.len()
            ),
        ));
    }
    let mut columns: [Option<(Vec<f64>, usize)>; 10] = Default::default();
    for ((c, _), (v, k)) in layout.iter().zip(values.into_iter().zip(1..)) {
        columns[*c as usize] = Some((v, k));
    }
    Ok(Trial {
        columns,
        units,
        lines,
        header_line,
        settings,
    })
}

/// How a coordinate of a fitted trial was obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoordinateSource {
    /// Fitted from the trial: N harmonics, RMS residual (m or rad).
    Fitted { harmonics: usize, rms: f64 },
    /// The embedded trial's series (column absent).
    Embedded,
}

/// A trial fitted into a gait trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialFit {
    pub trajectory: GaitTrajectory,
    /// Per coordinate in [`COORDINATE_NAMES`] order.
    pub sources: [CoordinateSource; 6],
    /// Rows inside the fitted stride.
    pub stride_samples: usize,
    /// Start (a right toe-off) and duration of the stride (s).
    pub stride_start: f64,
    pub stride_duration: f64,
    /// Text lines of the first and last fitted row.
    pub stride_lines: (u64, u64),
    /// Plausibility warnings ([`plausibility`]): the trial is used, but looks wrong.
    pub warnings: Vec<TrialWarning>,
}

impl TrialFit {
    /// The fit error, one line per coordinate, for the log.
    pub fn report(&self) -> String {
        let mut r = format!(
            "stride {:.4} s from t = {:.4} s (lines {}-{}, {} samples), heel contact at phase {:.4}, \
             forward speed {:.4} m/s; fit (RMS residual; N <= {MAX_HARMONICS}: the smallest within 0.5 mm \
             for hip_x, hip_y, one for the angles, the largest of their smallest within 0.5 deg):",
            self.stride_duration,
            self.stride_start,
            self.stride_lines.0,
            self.stride_lines.1,
            self.stride_samples,
            self.trajectory.heel_contact_phase,
            self.trajectory.forward_speed,
        );
        for (c, s) in self.sources.iter().enumerate() {
            let _ = match s {
                CoordinateSource::Fitted { harmonics, rms } if c < 2 => {
                    write!(
                        r,
                        " {} N={harmonics} {:.4} mm;",
                        COORDINATE_NAMES[c],
                        rms * 1e3
                    )
                }
                CoordinateSource::Fitted { harmonics, rms } => write!(
                    r,
                    " {} N={harmonics} {:.4} deg;",
                    COORDINATE_NAMES[c],
                    rms.to_degrees()
                ),
                CoordinateSource::Embedded => write!(r, " {} embedded;", COORDINATE_NAMES[c]),
            };
        }
        if self.trajectory.measured_grf.is_some() {
            r.push_str(" measured GRF used in stance");
        } else {
            r.push_str(" GRF estimated");
        }
        r
    }
}

/// Linear interpolation of samples `v` at `t` (`time` increasing, t inside its range).
fn interpolate(time: &[f64], v: &[f64], t: f64) -> f64 {
    let k = time.partition_point(|&x| x <= t).clamp(1, time.len() - 1);
    let (t0, t1) = (time[k - 1], time[k]);
    v[k - 1] + (t - t0) / (t1 - t0) * (v[k] - v[k - 1])
}

/// Fits one stride of a parsed trial; `embedded` supplies what the trial does not (segment
/// lengths, and the hip position and HAT series when absent).
pub fn fit_trial(trial: &Trial, embedded: &GaitTrajectory) -> Result<TrialFit, TrialError> {
    fit_trial_with(trial, embedded, default_geometry)
}

/// [`fit_trial`] with the geometry of the hip-height check given (see [`load_trial_with`]).
pub fn fit_trial_with(
    trial: &Trial,
    embedded: &GaitTrajectory,
    geometry: impl FnOnce(&GaitTrajectory) -> Geometry,
) -> Result<TrialFit, TrialError> {
    let time = trial.time();
    let n = time.len();
    let (first, last) = (time[0], time[n - 1]);
    let s = &trial.settings;
    let t0 = s.toe_off.map_or(first, |x| x.value);
    if let Some(x) = s.toe_off {
        if !(first..last).contains(&t0) {
            return Err(TrialError::at(
                Some(x.line),
                None,
                format!("toe_off {t0} s is outside the trial's times [{first}, {last}) s"),
            ));
        }
    }
    let duration = s.stride_duration.map_or(last - t0, |x| x.value);
    let end = t0 + duration;
    // Round-off slack when the last row is meant to be the stride's end.
    let slack = 1e-9 * duration.abs().max(1e-3);
    if let Some(x) = s.stride_duration {
        if duration <= 0.0 {
            return Err(TrialError::at(
                Some(x.line),
                None,
                format!("stride_duration must be > 0, got {duration} s"),
            ));
        }
    }
    if end > last + slack {
        return Err(TrialError::at(
            Some(trial.lines[n - 1]),
            Some((trial.file_column(Column::Time).unwrap_or(1), "time")),
            format!(
                "too short: the stride ends at {end} s but the last row is at {last} s \
                 (the trial must cover one whole stride, toe-off to toe-off)"
            ),
        ));
    }
    let rows: Vec<usize> = (0..n)
        .filter(|&k| time[k] >= t0 - slack && time[k] < end - slack)
        .collect();
    let line_of = |k: usize| trial.lines[k];
    let (r0, r1) = (rows.first().copied(), rows.last().copied());
    let (Some(r0), Some(r1)) = (r0, r1) else {
        return Err(TrialError::at(
            Some(trial.header_line),
            None,
            "too short: no row inside the stride",
        ));
    };
    if rows.len() < MIN_STRIDE_SAMPLES {
        return Err(TrialError::at(
            Some(line_of(r1)),
            None,
            format!(
                "too short: {} rows in the stride (lines {}-{}), at least {MIN_STRIDE_SAMPLES} needed \
                 to fit up to {MAX_HARMONICS} harmonics",
                rows.len(),
                line_of(r0),
                line_of(r1)
            ),
        ));
    }
    let heel_contact_phase = match s.heel_contact {
        Some(x) => {
            let p = (x.value - t0) / duration;
            if !(p > 0.0 && p < 1.0) {
                return Err(TrialError::at(
                    Some(x.line),
                    None,
                    format!(
                        "heel_contact {} s is not inside the stride ({t0}, {end}) s",
                        x.value
                    ),
                ));
            }
            p
        }
        None => embedded.heel_contact_phase,
    };
    let phase: Vec<f64> = rows.iter().map(|&k| (time[k] - t0) / duration).collect();
    let pick = |v: &[f64]| -> Vec<f64> { rows.iter().map(|&k| v[k]).collect() };
    check_units(trial, &rows)?;

    let unfittable = |c: Column, e: String| {
        TrialError::at(
            None,
            Some((trial.file_column(c).unwrap_or(0), c.name())),
            format!(
                "the stride (lines {}-{}) cannot be reproduced by the Fourier fit: {e}",
                line_of(r0),
                line_of(r1)
            ),
        )
    };
    let fit = |c: Column, coordinate: usize, values: &[f64]| {
        fit_by_harmonic_rule(&phase, values, tolerance(coordinate)).map_err(|e| unfittable(c, e))
    };
    // Records where a coordinate's series came from, for the log.
    let mut sources = [CoordinateSource::Embedded; 6];
    let mut keep = |coordinate: usize, f: RuleFit| {
        sources[coordinate] = CoordinateSource::Fitted {
            harmonics: f.harmonics,
            rms: f.rms(),
        };
        f.series
    };
    let (hip_x, hip_y, forward_speed, hip_x_of_row) =
        match (trial.column(Column::HipX), trial.column(Column::HipY)) {
            (Some(x), Some(y)) => {
                let length = interpolate(time, x, end) - interpolate(time, x, t0);
                let speed = length / duration;
                let detrended: Vec<f64> = rows
                    .iter()
                    .map(|&k| x[k] - speed * (time[k] - t0))
                    .collect();
                let sx = keep(0, fit(Column::HipX, 0, &detrended)?);
                let sy = keep(1, fit(Column::HipY, 1, &pick(y))?);
                (sx, sy, speed, Some(x))
            }
            _ => (
                embedded.hip_x.clone(),
                embedded.hip_y.clone(),
                embedded.stride_length() / duration,
                None,
            ),
        };
    // The angles the trial gives (HAT optional), fitted with one N (fit.rs: "One N for the
    // angles"); an embedded HAT keeps its own series.
    let has_hat = trial.column(Column::Hat).is_some();
    let mut angle_columns = vec![(Column::Hip, 3), (Column::Knee, 4), (Column::Ankle, 5)];
    if has_hat {
        angle_columns.insert(0, (Column::Hat, 2));
    }
    let angle_values: Vec<Vec<f64>> = angle_columns
        .iter()
        .map(|&(c, _)| pick(trial.column(c).unwrap_or(&[])))
        .collect();
    let slices: Vec<&[f64]> = angle_values.iter().map(Vec::as_slice).collect();
    let fits = fit_angles_by_harmonic_rule(&phase, &slices)
        .map_err(|(k, e)| unfittable(angle_columns[k].0, e))?;
    // In angle_columns order: [HAT,] hip, knee, ankle.
    let mut series = angle_columns
        .iter()
        .zip(fits)
        .map(|(&(_, coordinate), f)| keep(coordinate, f));
    let hat = if has_hat {
        series.next()
    } else {
        Some(embedded.hat.clone())
    };
    let (Some(hat), Some(hip), Some(knee), Some(ankle)) =
        (hat, series.next(), series.next(), series.next())
    else {
        return Err(TrialError::at(None, None, "internal: missing angle fit"));
    };

    let hip_path_measured = hip_x_of_row.is_some();
    let measured_grf = match (
        trial.column(Column::GrfX),
        trial.column(Column::GrfY),
        trial.column(Column::CopX),
        hip_x_of_row,
    ) {
        (Some(fx), Some(fy), Some(cop), Some(x)) => Some(
            MeasuredGrf::new(
                phase.clone(),
                pick(fx),
                pick(fy),
                rows.iter().map(|&k| cop[k] - x[k]).collect(),
            )
            .map_err(|e| TrialError::at(None, None, e))?,
        ),
        _ => None,
    };
    let stride_lines = (line_of(r0), line_of(r1));
    let column_of = |c: Column| trial.file_column(c).unwrap_or(0);
    let mut warnings = Vec::new();
    warnings.extend(plausibility::check_knee_sign(
        &knee,
        stride_lines,
        column_of(Column::Knee),
    ));
    if let Some(fy) = trial.column(Column::GrfY) {
        let lines: Vec<u64> = rows.iter().map(|&k| line_of(k)).collect();
        warnings.extend(plausibility::check_stance_start(
            &phase,
            &pick(fy),
            &lines,
            &pick(time),
            column_of(Column::GrfY),
        ));
    }
    let trajectory = GaitTrajectory {
        hip_x,
        hip_y,
        hat,
        hip,
        knee,
        ankle,
        stride_duration: duration,
        forward_speed,
        heel_contact_phase,
        segments: embedded.segments,
        measured_grf,
        body: s.body,
        hip_path_measured,
    };
    // The hip height against the leg geometry, only when the trial gives the hip's height.
    if trial.column(Column::HipY).is_some() {
        warnings.extend(plausibility::check_hip_height(
            &trajectory,
            &geometry(&trajectory),
            stride_lines,
            column_of(Column::HipY),
        ));
    }
    Ok(TrialFit {
        trajectory,
        sources,
        stride_samples: rows.len(),
        stride_start: t0,
        stride_duration: duration,
        stride_lines,
        warnings,
    })
}

/// The unit checks of [`plausibility::unit_mistake`] on the stride's rows: an error at the
/// row and column whose value looks like degrees in a `[rad]` column or millimetres in an
/// `[m]` one.
fn check_units(trial: &Trial, rows: &[usize]) -> Result<(), TrialError> {
    use plausibility::UnitCheck;
    for (c, check) in [
        (Column::Hip, UnitCheck::Radians { knee: false }),
        (Column::Knee, UnitCheck::Radians { knee: true }),
        (Column::Ankle, UnitCheck::Radians { knee: false }),
        (Column::Hat, UnitCheck::Radians { knee: false }),
        (Column::HipY, UnitCheck::HipHeightMetres),
        (Column::HipX, UnitCheck::PositionMetres),
        (Column::CopX, UnitCheck::PositionMetres),
    ] {
        let (Some(values), Some(unit)) = (trial.column(c), trial.unit(c)) else {
            continue;
        };
        if !matches!(unit, "rad" | "m") {
            continue;
        }
        let stride: Vec<f64> = rows.iter().map(|&k| values[k]).collect();
        if let Some((k, message)) = plausibility::unit_mistake(c.name(), check, &stride) {
            return Err(TrialError::at(
                Some(trial.lines[rows[k]]),
                Some((trial.file_column(c).unwrap_or(0), c.name())),
                message,
            ));
        }
    }
    Ok(())
}

/// Parses and fits the CSV text of a trial; the hip-height check uses the model geometry of
/// the trial's own segment lengths (`Geometry::new(&gait.segments)`).
pub fn load_trial(text: &str, embedded: &GaitTrajectory) -> Result<TrialFit, TrialError> {
    load_trial_with(text, embedded, default_geometry)
}

/// The geometry of a fitted trial's own body (its settings, else Winter's scaled).
pub fn default_geometry(gait: &GaitTrajectory) -> Geometry {
    Geometry::of(gait)
}

/// [`load_trial`] with the model geometry of the hip-height check given by `geometry` from
/// the fitted trial (e.g. with the patient's parameters applied to its body settings).
pub fn load_trial_with(
    text: &str,
    embedded: &GaitTrajectory,
    geometry: impl FnOnce(&GaitTrajectory) -> Geometry,
) -> Result<TrialFit, TrialError> {
    fit_trial_with(&parse_trial(text)?, embedded, geometry)
}

/// The ground reaction columns of an exported trial, per row: grf_x, grf_y (N), cop_x (m,
/// in the frame of the exported hip_x).
pub type GrfRows = Vec<[f64; 3]>;

/// The columns of an exported trial table ([`export_csv`], `kafo import-opensim`).
pub const EXPORT_COLUMNS: [&str; 7] = [
    "time [s]",
    "hip [deg]",
    "knee [deg]",
    "ankle [deg]",
    "hip_x [m]",
    "hip_y [m]",
    "hat [deg]",
];

/// The ground-reaction columns that follow [`EXPORT_COLUMNS`] when the export has them.
pub const EXPORT_GRF_COLUMNS: [&str; 3] = ["grf_x [N]", "grf_y [N]", "cop_x [m]"];

/// Writes one stride of `gait` as a trial CSV of this format: `samples` intervals, the last
/// row the next toe-off (so no `stride_duration` setting is needed), angles in deg, the hip
/// position and HAT angle included, and the ground reaction columns when `grf` gives one
/// row per sample (`samples + 1` rows). `title` becomes the first comment line.
pub fn export_csv(
    gait: &GaitTrajectory,
    samples: usize,
    grf: Option<&GrfRows>,
    title: &str,
) -> Result<String, String> {
    if samples < MIN_STRIDE_SAMPLES {
        return Err(format!(
            "at least {MIN_STRIDE_SAMPLES} samples per stride are needed, got {samples}"
        ));
    }
    if let Some(g) = grf {
        if g.len() != samples + 1 {
            return Err(format!(
                "{} ground reaction rows for {} samples",
                g.len(),
                samples + 1
            ));
        }
    }
    let d = gait.stride_duration;
    let mut out = String::new();
    for line in title.lines() {
        let _ = writeln!(out, "# {line}");
    }
    let _ = writeln!(out, "# heel_contact = {:.9}", gait.heel_contact_phase * d);
    for (key, value) in gait.body.entries() {
        match value {
            Some(v) if key == "leg_line_offset" => {
                let _ = writeln!(out, "# {key} = {}", v.to_degrees());
            }
            Some(v) => {
                let _ = writeln!(out, "# {key} = {v}");
            }
            None => {}
        }
    }
    // The comment lines above, then the table through the csv crate.
    let mut table = csv::Writer::from_writer(out.into_bytes());
    let csv_error = |e: csv::Error| format!("writing the trial CSV: {e}");
    let mut header = EXPORT_COLUMNS.to_vec();
    if grf.is_some() {
        header.extend(EXPORT_GRF_COLUMNS);
    }
    table.write_record(&header).map_err(csv_error)?;
    for k in 0..=samples {
        let t = d * k as f64 / samples as f64;
        let g = gait.sample(t, d);
        let mut row = vec![
            t,
            g.hip.q.to_degrees(),
            g.knee.q.to_degrees(),
            g.ankle.q.to_degrees(),
            g.hip_x.q,
            g.hip_y.q,
            g.hat.q.to_degrees(),
        ];
        if let Some(rows) = grf {
            row.extend(rows[k]);
        }
        table
            .write_record(row.iter().map(|x| format!("{x:.9}")))
            .map_err(csv_error)?;
    }
    let bytes = table.into_inner().map_err(|e| e.to_string())?;
    String::from_utf8(bytes).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn minimal(rows: usize) -> String {
        let mut s = String::from("time [s],hip [deg],knee [deg],ankle [deg]\n");
        for k in 0..=rows {
            let p = k as f64 / rows as f64;
            let w = std::f64::consts::TAU * p;
            let _ = writeln!(
                s,
                "{},{},{},{}",
                p,
                10.0 * w.cos(),
                30.0 - 30.0 * w.cos(),
                5.0 * w.sin()
            );
        }
        s
    }

    #[test]
    fn a_smooth_stride_fits_exactly_with_its_harmonics() {
        let fit = load_trial(&minimal(40), &GaitTrajectory::winter()).expect("valid");
        assert_eq!(fit.stride_samples, 40);
        for c in 3..6 {
            match fit.sources[c] {
                CoordinateSource::Fitted { harmonics, rms } => {
                    assert_eq!(harmonics, 1);
                    assert!(rms < 1e-9, "{rms}");
                }
                CoordinateSource::Embedded => panic!("fitted expected"),
            }
        }
        let k = &fit.trajectory.knee;
        assert!((k.value(0.5) - 60f64.to_radians()).abs() < 1e-9);
        assert_eq!(fit.trajectory.hip_x, GaitTrajectory::winter().hip_x);
    }

    /// The body settings reach the fitted trajectory and survive an export; a repeated,
    /// non-positive or unitless-wrong one is refused at its line.
    #[test]
    fn body_settings_are_carried_and_checked() {
        let text = format!(
            "# height = 1.803 m\n# body_mass = 72.6 kg\n# thigh_length = 0.43\n{}",
            minimal(40)
        );
        let fit = load_trial(&text, &GaitTrajectory::winter()).expect("valid");
        let body = fit.trajectory.body;
        assert_eq!(body.height, Some(1.803));
        assert_eq!(body.body_mass, Some(72.6));
        assert_eq!(body.thigh_length, Some(0.43));
        assert_eq!(body.leg_length, None);
        let exported = export_csv(&fit.trajectory, 40, None, "t").expect("export");
        let again = load_trial(&exported, &GaitTrajectory::winter()).expect("re-read");
        assert_eq!(again.trajectory.body, body);
        assert_eq!(GaitTrajectory::winter().body, TrialBody::NONE);
        for (bad, line, says) in [
            (
                "# leg_length = 0.4\n# leg_length = 0.41\n",
                2,
                "given twice",
            ),
            ("# ankle_height = -0.08\n", 1, "must be > 0 m"),
            ("# height = 1.8 s\n", 1, "is not a length in m"),
            ("# hieght = 1.8\n", 1, "unknown setting 'hieght'"),
        ] {
            let e = load_trial(&format!("{bad}{}", minimal(40)), &GaitTrajectory::winter())
                .expect_err(bad);
            assert_eq!(e.line, Some(line), "{bad}: {e}");
            assert!(e.message.contains(says), "{bad}: {e}");
        }
    }

    /// The angles a trial gives share one N, the largest the 0.5° rule picks for any of
    /// them (fit.rs, "One N for the angles"): here the knee alone needs its 3rd harmonic
    /// (2°), so hip and ankle are fitted with 3 harmonics too, whose extra ones are zero.
    #[test]
    fn the_trial_angles_share_the_largest_number_of_harmonics() {
        let mut text = String::from("time [s],hip [deg],knee [deg],ankle [deg]\n");
        for k in 0..=40 {
            let p = k as f64 / 40.0;
            let w = std::f64::consts::TAU * p;
            let _ = writeln!(
                text,
                "{p},{},{},{}",
                10.0 * w.cos(),
                30.0 - 30.0 * w.cos() + 2.0 * (3.0 * w).sin(),
                5.0 * w.sin()
            );
        }
        let fit = load_trial(&text, &GaitTrajectory::winter()).expect("valid");
        for c in 3..6 {
            match fit.sources[c] {
                CoordinateSource::Fitted { harmonics, rms } => {
                    assert_eq!(harmonics, 3, "coordinate {c}");
                    assert!(rms < 1e-9, "{rms}");
                }
                CoordinateSource::Embedded => panic!("fitted expected"),
            }
        }
        let t = &fit.trajectory;
        assert_eq!(
            (t.hip.harmonics(), t.knee.harmonics(), t.ankle.harmonics()),
            (3, 3, 3)
        );
        assert!((t.knee.sin[2] - 2f64.to_radians()).abs() < 1e-12);
        for series in [&t.hip, &t.ankle] {
            assert!(series.cos[1..]
                .iter()
                .chain(&series.sin[1..])
                .all(|a| a.abs() < 1e-12));
        }
    }

    #[test]
    fn errors_name_line_and_column() {
        let mut text = minimal(40);
        text = text.replacen("\n0.05,", "\n0.05x,", 1);
        let e = parse_trial(&text).expect_err("bad number");
        assert_eq!(e.line, Some(4));
        assert_eq!(e.column, Some((1, "time".to_string())));
        let e = parse_trial("# c\ntime [s],knee [deg],knee [rad]\n").expect_err("duplicate");
        assert_eq!((e.line, e.column.map(|c| c.0)), (Some(2), Some(3)));
        let e = parse_trial("time [s],hip [deg],knee [grad],ankle [deg]\n").expect_err("unit");
        assert!(
            e.to_string()
                .starts_with("line 1, column 3 (knee): unknown unit 'grad'"),
            "{e}"
        );
    }

    #[test]
    fn comments_do_not_shift_line_numbers() {
        let rows: Vec<String> = minimal(40)
            .lines()
            .enumerate()
            .map(|(k, l)| {
                if k == 3 {
                    "0.05,NaN,1,2".to_string()
                } else {
                    l.to_string()
                }
            })
            .collect();
        let text = format!("# one\n#two\n\n{}\n", rows.join("\n"));
        let e = parse_trial(&text).expect_err("NaN");
        assert_eq!(e.line, Some(7), "{e}");
        assert_eq!(e.column, Some((2, "hip".to_string())), "{e}");
        assert!(e.message.contains("not a finite number"), "{e}");
    }
}

#[cfg(test)]
mod plausibility_tests {
    use super::*;

    /// Winter's stride as a trial CSV (hip position and HAT included): two comment lines,
    /// the header on line 3, data from line 4.
    fn winter(grf: bool) -> String {
        let w = GaitTrajectory::winter();
        let rows = grf.then(|| crate::mechanics::measured_grf::estimated_rows(&w, 57.75, 200));
        export_csv(&w, 200, rows.as_ref(), "Winter").expect("export")
    }

    /// The CSV with a function applied to the fields of each data row.
    fn map_rows(text: &str, f: impl Fn(usize, &mut Vec<String>)) -> String {
        let mut out = String::new();
        for (k, line) in text.lines().enumerate() {
            if line.starts_with('#') || line.starts_with("time") {
                out.push_str(line);
            } else {
                let mut fields: Vec<String> = line.split(',').map(str::to_string).collect();
                f(k + 1, &mut fields);
                out.push_str(&fields.join(","));
            }
            out.push('\n');
        }
        out
    }

    #[test]
    fn winter_through_the_csv_has_no_warning() {
        let fit = load_trial(&winter(true), &GaitTrajectory::winter()).expect("valid");
        assert_eq!(fit.warnings, Vec::new());
    }

    #[test]
    fn a_negated_knee_is_warned() {
        let text = map_rows(&winter(false), |_, f| {
            let k: f64 = f[2].parse().expect("knee");
            f[2] = format!("{}", -k);
        });
        let fit = load_trial(&text, &GaitTrajectory::winter()).expect("used as given");
        assert_eq!(fit.warnings.len(), 1, "{:?}", fit.warnings);
        let w = &fit.warnings[0];
        assert_eq!(w.kind, plausibility::WarningKind::NegatedKnee);
        assert_eq!(w.lines, (4, 203));
        assert!(w.to_string().contains("looks like a negated knee"), "{w}");
    }

    /// Winter's stride started at heel contact (rows rotated by the heel-contact phase, times
    /// kept increasing): the first rows carry the estimated stance force.
    #[test]
    fn a_stride_starting_at_heel_contact_is_warned() {
        let text = winter(true);
        let lines: Vec<&str> = text.lines().collect();
        let (head, data) = (&lines[..3], &lines[3..203]);
        let shift = (GaitTrajectory::winter().heel_contact_phase * 200.0).round() as usize;
        let d = GaitTrajectory::winter().stride_duration;
        let mut out: Vec<String> = vec!["# free".into(), head[2].to_string()];
        for k in 0..=200 {
            let src = data[(k + shift) % 200];
            let mut f: Vec<String> = src.split(',').map(str::to_string).collect();
            f[0] = format!("{:.9}", d * k as f64 / 200.0);
            // hip_x is periodic after detrending only: keep it continuous by the stride
            // length for the wrapped rows.
            if k + shift >= 200 {
                let x: f64 = f[4].parse().expect("hip_x");
                let c: f64 = f[9].parse().expect("cop_x");
                let l = GaitTrajectory::winter().stride_length();
                f[4] = format!("{}", x + l);
                f[9] = format!("{}", c + l);
            }
            out.push(f.join(","));
        }
        let fit = load_trial(&out.join("\n"), &GaitTrajectory::winter()).expect("used");
        let w: Vec<_> = fit
            .warnings
            .iter()
            .filter(|w| w.kind == plausibility::WarningKind::StartsInStance)
            .collect();
        assert_eq!(w.len(), 1, "{:?}", fit.warnings);
        assert_eq!(w[0].lines.0, 3);
        assert!(w[0].to_string().contains("not at heel contact"), "{}", w[0]);
    }

    #[test]
    fn a_hip_too_high_for_the_legs_is_warned() {
        let text = map_rows(&winter(false), |_, f| {
            let y: f64 = f[5].parse().expect("hip_y");
            f[5] = format!("{}", y + 0.14);
        });
        let fit = load_trial(&text, &GaitTrajectory::winter()).expect("used");
        assert_eq!(fit.warnings.len(), 1, "{:?}", fit.warnings);
        let w = &fit.warnings[0];
        assert_eq!(w.kind, plausibility::WarningKind::HipHeight);
        assert_eq!(w.column, Some((6, "hip_y".to_string())));
        assert!(w.message.contains("cm above the floor"), "{w}");
        // The same trial checked with legs 14 cm longer in total touches the floor again.
        let fit = load_trial_with(&text, &GaitTrajectory::winter(), |g| {
            let mut s = g.segments;
            s.thigh += 0.07;
            s.leg += 0.07;
            Geometry::new(&s)
        })
        .expect("used");
        assert_eq!(fit.warnings, Vec::new());
    }

    #[test]
    fn degrees_labelled_rad_are_an_error_naming_the_unit() {
        let text = winter(false).replace("knee [deg]", "knee [rad]");
        let e = load_trial(&text, &GaitTrajectory::winter()).expect_err("degrees");
        assert_eq!(e.column, Some((3, "knee".to_string())));
        assert!(e.line.is_some_and(|l| (4..=203).contains(&l)), "{e}");
        assert!(
            e.message.contains("look like degrees: write 'knee [deg]'"),
            "{e}"
        );
        let text = winter(false).replace("hat [deg]", "hat [rad]");
        let e = load_trial(&text, &GaitTrajectory::winter()).expect_err("degrees");
        assert!(
            e.to_string()
                .starts_with("line 4, column 7 (hat): hat [rad] is"),
            "{e}"
        );
    }

    #[test]
    fn millimetres_labelled_m_are_an_error_naming_the_unit() {
        let text = map_rows(&winter(false), |_, f| {
            for j in [4, 5] {
                let v: f64 = f[j].parse().expect("position");
                f[j] = format!("{}", 1000.0 * v);
            }
        });
        let e = load_trial(&text, &GaitTrajectory::winter()).expect_err("millimetres");
        assert_eq!(e.column, Some((6, "hip_y".to_string())), "{e}");
        assert!(
            e.message
                .contains("look like millimetres: write 'hip_y [mm]'"),
            "{e}"
        );
        // Declared as mm, the same numbers are the Winter stride again.
        let ok = text.replace("hip_x [m],hip_y [m]", "hip_x [mm],hip_y [mm]");
        assert_eq!(
            load_trial(&ok, &GaitTrajectory::winter())
                .expect("mm")
                .warnings,
            Vec::new()
        );
        let only_x = map_rows(&winter(false), |_, f| {
            let v: f64 = f[4].parse().expect("position");
            f[4] = format!("{}", 1000.0 * v);
        });
        let e = load_trial(&only_x, &GaitTrajectory::winter()).expect_err("mm");
        assert!(e.message.contains("write 'hip_x [mm]'"), "{e}");
    }

    /// CRLF, lone-CR and BOM texts report the same lines as LF (csv alone put every row
    /// after the first CRLF one line early).
    #[test]
    fn line_numbers_are_right_with_crlf_and_a_bom() {
        let lf = map_rows(&winter(false), |line, f| {
            if line == 20 {
                f[2] = "NaN".into();
            }
        });
        let crlf = lf.replace('\n', "\r\n");
        let cr = lf.replace('\n', "\r");
        for (name, text) in [
            ("LF", lf.clone()),
            ("CRLF", crlf.clone()),
            ("CR", cr),
            ("BOM+CRLF", format!("\u{feff}{crlf}")),
            ("BOM+LF", format!("\u{feff}{lf}")),
        ] {
            let e = parse_trial(&text).expect_err(name);
            assert_eq!(e.line, Some(20), "{name}: {e}");
            assert_eq!(e.column, Some((3, "knee".to_string())), "{name}: {e}");
        }
        // And a valid CRLF trial with a BOM fits to the same stride lines and settings.
        let good = format!("\u{feff}{}", winter(false).replace('\n', "\r\n"));
        let fit = load_trial(&good, &GaitTrajectory::winter()).expect("valid");
        assert_eq!(fit.stride_lines, (4, 203));
        let plain = load_trial(&winter(false), &GaitTrajectory::winter()).expect("valid");
        assert_eq!(fit.trajectory, plain.trajectory);
        let e = parse_trial("time [s],hip [deg],knee [grad],ankle [deg]\r\n").expect_err("unit");
        assert_eq!(e.line, Some(1));
        let e = parse_trial(
            "# a\r\n# b\r\ntime [s],hip [deg],knee [deg],ankle [deg]\r\n0,1,2,3\r\n0.1,1,2\r\n",
        )
        .expect_err("fields");
        assert_eq!(e.line, Some(5), "{e}");
    }
}
