//! OpenSim Storage files (`.mot`, `.sto`): a header of `key=value` lines closed by
//! `endheader`, one line of column labels, then whitespace-separated rows of numbers.
//! Both IK results (`inDegrees=yes`) and force-plate files are read with it.

use std::path::{Path, PathBuf};

/// One Storage file, column-major.
#[derive(Debug, Clone)]
pub struct Storage {
    pub path: PathBuf,
    /// Column labels, `time` first.
    pub labels: Vec<String>,
    /// `columns[k][i]`: column k at row i.
    pub columns: Vec<Vec<f64>>,
    /// `inDegrees=yes|no` of the header, if given.
    pub in_degrees: Option<bool>,
    /// 1-based line of the column labels.
    pub label_line: usize,
}

impl Storage {
    pub fn read(path: &Path) -> Result<Self, String> {
        Self::parse(&super::read_text(path)?, path)
    }

    /// Parses the text of a Storage file; `path` is only used in the messages.
    pub fn parse(text: &str, path: &Path) -> Result<Self, String> {
        let err = |line: usize, msg: String| format!("{}: line {line}: {msg}", path.display());
        // `lines()` strips "\n" and "\r\n" alike, so CRLF files number the same.
        let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
        let mut in_degrees = None;
        let mut saw_end = false;
        for (n, line) in lines.by_ref() {
            let l = line.trim();
            if l.eq_ignore_ascii_case("endheader") {
                saw_end = true;
                break;
            }
            if let Some((k, v)) = l.split_once('=') {
                if k.trim().eq_ignore_ascii_case("inDegrees") {
                    in_degrees = match v.trim().to_ascii_lowercase().as_str() {
                        "yes" | "true" => Some(true),
                        "no" | "false" => Some(false),
                        other => {
                            return Err(err(n, format!("inDegrees='{other}' is not yes or no")))
                        }
                    };
                }
            }
        }
        if !saw_end {
            return Err(format!(
                "{}: no 'endheader' line: not an OpenSim Storage (.mot/.sto) file",
                path.display()
            ));
        }
        let (label_line, labels) = loop {
            match lines.next() {
                Some((_, l)) if l.trim().is_empty() => continue,
                Some((n, l)) => {
                    break (
                        n,
                        l.split_whitespace().map(str::to_owned).collect::<Vec<_>>(),
                    )
                }
                None => {
                    return Err(format!(
                        "{}: no column labels after 'endheader'",
                        path.display()
                    ))
                }
            }
        };
        if !labels
            .first()
            .is_some_and(|t| t.eq_ignore_ascii_case("time"))
        {
            return Err(err(
                label_line,
                format!(
                    "the first column is '{}', not 'time'",
                    labels.first().map_or("", |s| s)
                ),
            ));
        }
        if let Some((i, dup)) = labels
            .iter()
            .enumerate()
            .find(|(i, l)| labels[..*i].contains(l))
        {
            return Err(err(
                label_line,
                format!("column {} ('{dup}') repeats an earlier label", i + 1),
            ));
        }
        let mut columns = vec![Vec::new(); labels.len()];
        for (n, line) in lines {
            if line.trim().is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split_whitespace().collect();
            if fields.len() != labels.len() {
                return Err(err(
                    n,
                    format!(
                        "{} fields, but {} column labels (line {label_line})",
                        fields.len(),
                        labels.len()
                    ),
                ));
            }
            for (k, f) in fields.iter().enumerate() {
                let v = f
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        err(
                            n,
                            format!(
                                "column {} ({}): '{f}' is not a finite number",
                                k + 1,
                                labels[k]
                            ),
                        )
                    })?;
                columns[k].push(v);
            }
            let t = &columns[0];
            if t.len() >= 2 && t[t.len() - 1] <= t[t.len() - 2] {
                return Err(err(
                    n,
                    format!(
                        "time {} is not after the previous row's {}",
                        t[t.len() - 1],
                        t[t.len() - 2]
                    ),
                ));
            }
        }
        if columns[0].len() < 2 {
            return Err(format!("{}: fewer than 2 rows of data", path.display()));
        }
        Ok(Storage {
            path: path.to_owned(),
            labels,
            columns,
            in_degrees,
            label_line,
        })
    }

    pub fn time(&self) -> &[f64] {
        &self.columns[0]
    }

    /// The column labelled `name`, or an error naming the file and the label line.
    pub fn column(&self, name: &str) -> Result<&[f64], String> {
        self.labels
            .iter()
            .position(|l| l == name)
            .map(|k| self.columns[k].as_slice())
            .ok_or_else(|| {
                format!(
                    "{}: line {}: missing column '{name}'",
                    self.path.display(),
                    self.label_line
                )
            })
    }
}

/// Linear interpolation of (x, y) at `t` (x strictly increasing; clamped at the ends).
pub fn interpolate(x: &[f64], y: &[f64], t: f64) -> f64 {
    if t <= x[0] {
        return y[0];
    }
    let n = x.len();
    if t >= x[n - 1] {
        return y[n - 1];
    }
    let i = x.partition_point(|&v| v <= t) - 1;
    let w = (t - x[i]) / (x[i + 1] - x[i]);
    y[i] + w * (y[i + 1] - y[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    const MOT: &str = "Coordinates\r\nversion=1\r\ninDegrees=yes\r\nendheader\r\n\
time\tknee_angle_r\thip_flexion_r\r\n0.0\t-5.0\t10\r\n0.5\t-6.5\t11\r\n";

    #[test]
    fn reads_header_labels_and_rows_with_crlf() {
        let s = Storage::parse(MOT, Path::new("ik.mot")).unwrap();
        assert_eq!(s.in_degrees, Some(true));
        assert_eq!(s.label_line, 5);
        assert_eq!(s.time(), &[0.0, 0.5]);
        assert_eq!(s.column("knee_angle_r").unwrap(), &[-5.0, -6.5]);
        let e = s.column("ankle_angle_r").unwrap_err();
        assert_eq!(e, "ik.mot: line 5: missing column 'ankle_angle_r'");
    }

    #[test]
    fn bad_rows_name_the_line_and_column() {
        let bad = MOT.replace("-6.5", "x");
        let e = Storage::parse(&bad, Path::new("ik.mot")).unwrap_err();
        assert_eq!(
            e,
            "ik.mot: line 7: column 2 (knee_angle_r): 'x' is not a finite number"
        );
        let short = MOT.replace("\t11", "");
        let e = Storage::parse(&short, Path::new("ik.mot")).unwrap_err();
        assert!(
            e.starts_with("ik.mot: line 7: 2 fields, but 3 column labels"),
            "{e}"
        );
        let back = MOT.replace("0.5\t", "0.0\t");
        let e = Storage::parse(&back, Path::new("ik.mot")).unwrap_err();
        assert!(e.starts_with("ik.mot: line 7: time 0 is not after"), "{e}");
        let e = Storage::parse("time a\n1 2\n", Path::new("x.sto")).unwrap_err();
        assert!(e.contains("no 'endheader'"), "{e}");
    }

    #[test]
    fn interpolates_linearly_and_clamps() {
        let x = [0.0, 1.0, 3.0];
        let y = [0.0, 2.0, 6.0];
        assert_eq!(interpolate(&x, &y, 0.5), 1.0);
        assert_eq!(interpolate(&x, &y, 2.0), 4.0);
        assert_eq!(interpolate(&x, &y, -1.0), 0.0);
        assert_eq!(interpolate(&x, &y, 9.0), 6.0);
    }
}
