//! Edits of a trial CSV's text that the tests of both crates make (std only, so that
//! cli/tests can include it by path).
#![allow(dead_code)]

/// The trial with its knee column (the third) negated, as a knee in OpenSim's sign
/// (flexion negative) would come; comment and header lines unchanged.
pub fn negate_knee(csv: &str) -> String {
    csv.lines()
        .map(|l| {
            if l.starts_with('#') || l.starts_with("time") {
                return l.to_string();
            }
            let mut f: Vec<String> = l.split(',').map(str::to_string).collect();
            let knee: f64 = f[2].parse().expect("the knee column is a number");
            f[2] = format!("{}", -knee);
            f.join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}
