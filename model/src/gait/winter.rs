//! Parser of Winter's Appendix A, Table A.1 (raw marker coordinates).
//!
//! The file has two quoted header lines (marker names, then units) followed by one line per
//! frame: frame number, time (s), then x and y (cm) of eight markers. Coordinates are
//! converted to metres on reading so that everything downstream is SI (SPEC §2).

use std::path::Path;

/// File name of the raw table inside the shared data directory.
pub const RAW_MARKERS_FILE: &str = "winter_table_a1_raw_markers.txt";

/// Sampling rate of the trial (frames per second).
pub const FRAME_RATE: f64 = 69.9;
/// First frame of the analysed stride (right toe-off).
pub const TOE_OFF_FRAME: u32 = 1;
/// Next right toe-off (end of the stride).
pub const NEXT_TOE_OFF_FRAME: u32 = 70;
/// Right heel contact inside the stride.
pub const HEEL_CONTACT_FRAME: u32 = 28;
/// Right heel contact of the following stride.
pub const NEXT_HEEL_CONTACT_FRAME: u32 = 97;

/// The eight markers, in the column order of the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    RibCage,
    Hip,
    Knee,
    Fibula,
    Ankle,
    Heel,
    Mt5,
    Toe,
}

impl Marker {
    /// All markers in table order.
    pub const ALL: [Marker; 8] = [
        Marker::RibCage,
        Marker::Hip,
        Marker::Knee,
        Marker::Fibula,
        Marker::Ankle,
        Marker::Heel,
        Marker::Mt5,
        Marker::Toe,
    ];

    /// Column header used by the table (checked on parsing so a reordered file is rejected).
    pub fn header(self) -> &'static str {
        match self {
            Marker::RibCage => "RIB CAGE",
            Marker::Hip => "RIGHT HIP",
            Marker::Knee => "RIGHT KNEE",
            Marker::Fibula => "RIGHT FIBULA",
            Marker::Ankle => "RIGHT ANKLE",
            Marker::Heel => "RIGHT HEEL",
            Marker::Mt5 => "RIGHT MT5",
            Marker::Toe => "RIGHT TOE",
        }
    }

    /// Position of the marker in [`Marker::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// Marker trajectories of one trial, in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerTable {
    /// Frame numbers as printed (consecutive).
    pub frames: Vec<u32>,
    /// Time column as printed (s); rounded to 1 ms in the book, so downstream code uses
    /// `(frame - 1) / FRAME_RATE` instead.
    pub time: Vec<f64>,
    /// `markers[m][k]` = (x, y) of marker `m` (see [`Marker::ALL`]) at frame index `k`.
    pub markers: [Vec<[f64; 2]>; 8],
}

impl MarkerTable {
    /// Trajectory of one marker.
    pub fn marker(&self, m: Marker) -> &[[f64; 2]] {
        &self.markers[m.index()]
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// True when the table has no frames.
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    /// Row index of a frame number.
    pub fn row_of(&self, frame: u32) -> Result<usize, String> {
        self.frames
            .iter()
            .position(|&f| f == frame)
            .ok_or_else(|| format!("frame {frame} is not in the marker table"))
    }
}

/// Reads and parses the raw table from a file.
pub fn read_marker_table(path: &Path) -> Result<MarkerTable, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read marker table {}: {e}", path.display()))?;
    parse_marker_table(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Parses the text of the raw table.
pub fn parse_marker_table(text: &str) -> Result<MarkerTable, String> {
    let mut frames = Vec::new();
    let mut time = Vec::new();
    let mut markers: [Vec<[f64; 2]>; 8] = Default::default();
    let mut saw_names = false;

    for (lineno, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        if line.starts_with('\'') {
            // Header: the first one names the columns; verify the marker order so that a
            // differently arranged table cannot silently swap segments.
            let names = quoted_fields(line);
            if names.first().map(String::as_str) == Some("FRAME") {
                let expected: Vec<&str> = ["FRAME", "TIME"]
                    .into_iter()
                    .chain(Marker::ALL.iter().map(|m| m.header()))
                    .collect();
                if names != expected {
                    return Err(format!(
                        "line {}: unexpected column names {names:?}, expected {expected:?}",
                        lineno + 1
                    ));
                }
                saw_names = true;
            }
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() != 18 {
            return Err(format!(
                "line {}: expected 18 fields (frame, time, 8 markers x/y), found {}",
                lineno + 1,
                fields.len()
            ));
        }
        let frame: u32 = fields[0]
            .parse()
            .map_err(|e| format!("line {}: bad frame number {:?}: {e}", lineno + 1, fields[0]))?;
        if let Some(&last) = frames.last() {
            if frame != last + 1 {
                return Err(format!(
                    "line {}: frame {frame} does not follow frame {last}",
                    lineno + 1
                ));
            }
        }
        let mut nums = [0.0; 17];
        for (v, f) in nums.iter_mut().zip(&fields[1..]) {
            *v = f
                .parse::<f64>()
                .map_err(|e| format!("line {}: bad number {f:?}: {e}", lineno + 1))?;
            if !v.is_finite() {
                return Err(format!("line {}: non-finite value {f:?}", lineno + 1));
            }
        }
        frames.push(frame);
        time.push(nums[0]);
        for (m, traj) in markers.iter_mut().enumerate() {
            // cm → m
            traj.push([nums[1 + 2 * m] / 100.0, nums[2 + 2 * m] / 100.0]);
        }
    }
    if !saw_names {
        return Err("missing the 'FRAME' 'TIME' ... header line".to_string());
    }
    if frames.is_empty() {
        return Err("marker table has no data rows".to_string());
    }
    Ok(MarkerTable {
        frames,
        time,
        markers,
    })
}

fn quoted_fields(line: &str) -> Vec<String> {
    line.split('\'')
        .skip(1)
        .step_by(2)
        .map(|s| s.trim().to_string())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "'FRAME' 'TIME' 'RIB CAGE' 'RIGHT HIP' 'RIGHT KNEE' 'RIGHT FIBULA' 'RIGHT ANKLE' 'RIGHT HEEL' 'RIGHT MT5' 'RIGHT TOE'\n 'N' 'S' 'X' 'Y' 'X' 'Y' 'X' 'Y' 'X' 'Y' 'X' 'Y' 'X' 'Y' 'X' 'Y' 'X' 'Y'\n1 0 46.98 104.41 44.94 78.58 41 47.4 35.91 40.53 9.31 21.44 2.95 24.24 7.53 9.35 11.73 3.63\n2 0.014 49.22 104.79 47.31 78.58 45.02 46.89 40.06 40.02 12.7 22.46 7.23 26.02 10.54 10.63 13.72 4.77\n";

    #[test]
    fn parses_and_converts_to_metres() {
        let t = parse_marker_table(SAMPLE).expect("sample parses");
        assert_eq!(t.frames, vec![1, 2]);
        assert_eq!(t.len(), 2);
        assert!((t.marker(Marker::Hip)[0][0] - 0.4494).abs() < 1e-15);
        assert!((t.marker(Marker::Toe)[1][1] - 0.0477).abs() < 1e-15);
        assert_eq!(t.row_of(2), Ok(1));
        assert!(t.row_of(3).is_err());
    }

    #[test]
    fn rejects_bad_rows() {
        let short = SAMPLE.replace(" 3.63\n", "\n");
        assert!(parse_marker_table(&short).is_err());
        let bad = SAMPLE.replace("46.98", "4x.98");
        assert!(parse_marker_table(&bad).is_err());
        let gap = SAMPLE.replace("\n2 0.014", "\n3 0.014");
        assert!(parse_marker_table(&gap).is_err());
        let swapped = SAMPLE.replace("'RIGHT HIP' 'RIGHT KNEE'", "'RIGHT KNEE' 'RIGHT HIP'");
        assert!(parse_marker_table(&swapped).is_err());
    }
}
