//! A small hand-written SVG line plot: one set of axes with "nice" ticks, axis labels with
//! units, a title, a legend, and any number of series (solid or dashed lines, optional
//! point markers). Enough for the report's figures; no plotting crate.

use std::fmt::Write;

/// Line style of a series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Dash {
    Solid,
    Dashed,
    Dotted,
}

/// One curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: &'static str,
    pub dash: Dash,
    /// Draw a circle at every point (for sparse data).
    pub markers: bool,
}

impl Series {
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, color: &'static str) -> Self {
        Series {
            label: label.into(),
            points,
            color,
            dash: Dash::Solid,
            markers: false,
        }
    }

    pub fn dashed(mut self) -> Self {
        self.dash = Dash::Dashed;
        self
    }

    pub fn dotted(mut self) -> Self {
        self.dash = Dash::Dotted;
        self
    }

    pub fn with_markers(mut self) -> Self {
        self.markers = true;
        self
    }
}

/// A figure with one set of axes.
#[derive(Clone, Debug, PartialEq)]
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub width: f64,
    pub height: f64,
    /// Horizontal reference line at y = 0 when 0 is inside the y range.
    pub zero_line: bool,
    /// Forced x range (else from the data).
    pub x_range: Option<(f64, f64)>,
    /// Legend in the top-left corner instead of the top-right one.
    pub legend_left: bool,
}

/// A colour-blind-safe palette (Okabe–Ito).
pub const PALETTE: [&str; 6] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#000000",
];

const MARGIN_LEFT: f64 = 78.0;
const MARGIN_RIGHT: f64 = 20.0;
const MARGIN_TOP: f64 = 40.0;
const MARGIN_BOTTOM: f64 = 58.0;

impl Plot {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Plot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            width: 720.0,
            height: 420.0,
            zero_line: true,
            x_range: None,
            legend_left: false,
        }
    }

    pub fn add(&mut self, s: Series) -> &mut Self {
        self.series.push(s);
        self
    }

    /// The SVG document. Non-finite points are skipped (they break a line into pieces).
    pub fn to_svg(&self) -> String {
        let finite = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite();
        let pts = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(|p| finite(p))
        };
        let (mut x0, mut x1) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
        let (y0, y1) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
        if let Some((a, b)) = self.x_range {
            x0 = a;
            x1 = b;
        }
        let (x0, x1) = padded_range(x0, x1, 0.0);
        let (y0, y1) = padded_range(y0, y1, 0.05);
        let xt = nice_ticks(x0, x1, 8);
        let yt = nice_ticks(y0, y1, 7);
        // Extend the y range to whole ticks so the frame ends on a labelled value.
        let (y0, y1) = (
            yt.first().copied().unwrap_or(y0).min(y0),
            yt.last().copied().unwrap_or(y1).max(y1),
        );
        let pw = self.width - MARGIN_LEFT - MARGIN_RIGHT;
        let legend_h = 18.0 * self.series.len() as f64 + 8.0;
        let ph = self.height - MARGIN_TOP - MARGIN_BOTTOM;
        let sx = |x: f64| MARGIN_LEFT + (x - x0) / (x1 - x0) * pw;
        let sy = |y: f64| MARGIN_TOP + (y1 - y) / (y1 - y0) * ph;

        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Arial, sans-serif" font-size="13">"#,
            w = self.width,
            h = self.height
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="24" text-anchor="middle" font-size="15" font-weight="bold">{}</text>"#,
            self.width / 2.0,
            esc(&self.title)
        );
        // Grid and ticks.
        let xtl = tick_labels(&xt);
        for (t, l) in xt.iter().zip(&xtl) {
            if *t < x0 - 1e-12 || *t > x1 + 1e-12 {
                continue;
            }
            let x = sx(*t);
            let (b, e) = (MARGIN_TOP, MARGIN_TOP + ph);
            let text = (x, e + 20.0);
            write_tick(&mut s, [x, b, x, e], [x, e, x, e + 5.0], text, "middle", l);
        }
        let ytl = tick_labels(&yt);
        for (t, l) in yt.iter().zip(&ytl) {
            let y = sy(*t);
            let (b, e) = (MARGIN_LEFT, MARGIN_LEFT + pw);
            let text = (b - 8.0, y + 4.5);
            write_tick(&mut s, [b, y, e, y], [b - 5.0, y, b, y], text, "end", l);
        }
        if self.zero_line && y0 < 0.0 && y1 > 0.0 {
            let y = sy(0.0);
            let _ = writeln!(
                s,
                "<line x1=\"{:.2}\" y1=\"{y:.2}\" x2=\"{:.2}\" y2=\"{y:.2}\" stroke=\"#909090\"/>",
                MARGIN_LEFT,
                MARGIN_LEFT + pw
            );
        }
        let _ = writeln!(
            s,
            r#"<rect x="{MARGIN_LEFT}" y="{MARGIN_TOP}" width="{pw:.2}" height="{ph:.2}" fill="none" stroke="black"/>"#
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
            MARGIN_LEFT + pw / 2.0,
            self.height - 14.0,
            esc(&self.x_label)
        );
        let _ = writeln!(
            s,
            r#"<text transform="translate(18 {:.2}) rotate(-90)" text-anchor="middle">{}</text>"#,
            MARGIN_TOP + ph / 2.0,
            esc(&self.y_label)
        );
        // Data, clipped to the frame.
        let _ = writeln!(
            s,
            r#"<clipPath id="frame"><rect x="{MARGIN_LEFT}" y="{MARGIN_TOP}" width="{pw:.2}" height="{ph:.2}"/></clipPath><g clip-path="url(#frame)">"#
        );
        for se in &self.series {
            let dash = match se.dash {
                Dash::Solid => "",
                Dash::Dashed => r#" stroke-dasharray="8 5""#,
                Dash::Dotted => r#" stroke-dasharray="2 4""#,
            };
            for piece in se.points.split(|p| !finite(p)) {
                if piece.is_empty() {
                    continue;
                }
                let mut d = String::new();
                for (k, &(x, y)) in piece.iter().enumerate() {
                    let _ = write!(
                        d,
                        "{}{:.2},{:.2}",
                        if k == 0 { "M" } else { " L" },
                        sx(x),
                        sy(y)
                    );
                }
                let _ = writeln!(
                    s,
                    r#"<path d="{d}" fill="none" stroke="{}" stroke-width="2"{dash}/>"#,
                    se.color
                );
            }
            if se.markers {
                for &(x, y) in se.points.iter().filter(|p| finite(p)) {
                    let _ = writeln!(
                        s,
                        r#"<circle cx="{:.2}" cy="{:.2}" r="4" fill="{}"/>"#,
                        sx(x),
                        sy(y),
                        se.color
                    );
                }
            }
        }
        let _ = writeln!(s, "</g>");
        // Legend, top right (or left) inside the frame.
        if !self.series.is_empty() {
            let label_w = self
                .series
                .iter()
                .map(|se| text_width(&se.label, 13.0))
                .fold(0.0, f64::max);
            let lw = 48.0 + label_w;
            let lx = if self.legend_left {
                MARGIN_LEFT + 8.0
            } else {
                MARGIN_LEFT + pw - lw - 8.0
            };
            let ly = MARGIN_TOP + 8.0;
            let _ = writeln!(
                s,
                "<rect x=\"{lx:.2}\" y=\"{ly:.2}\" width=\"{lw:.2}\" height=\"{legend_h:.2}\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#808080\"/>"
            );
            for (k, se) in self.series.iter().enumerate() {
                let y = ly + 15.0 + 18.0 * k as f64;
                let dash = match se.dash {
                    Dash::Solid => "",
                    Dash::Dashed => r#" stroke-dasharray="8 5""#,
                    Dash::Dotted => r#" stroke-dasharray="2 4""#,
                };
                let _ = writeln!(
                    s,
                    r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{}" stroke-width="2"{dash}/><text x="{:.2}" y="{:.2}">{}</text>"#,
                    lx + 6.0,
                    y - 4.0,
                    lx + 36.0,
                    y - 4.0,
                    se.color,
                    lx + 42.0,
                    y,
                    esc(&se.label)
                );
            }
        }
        s.push_str("</svg>\n");
        s
    }
}

/// One axis tick: its light grid line across the plot (`grid`: x1, y1, x2, y2), the black
/// tick mark (`mark`, likewise) and the label, anchored at `text`.
fn write_tick(
    s: &mut String,
    grid: [f64; 4],
    mark: [f64; 4],
    text: (f64, f64),
    anchor: &str,
    label: &str,
) {
    let [x1, y1, x2, y2] = grid;
    let _ = writeln!(
        s,
        r##"<line x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}" stroke="#e0e0e0"/>"##
    );
    let [x1, y1, x2, y2] = mark;
    let (tx, ty) = text;
    let _ = writeln!(
        s,
        r#"<line x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}" stroke="black"/><text x="{tx:.2}" y="{ty:.2}" text-anchor="{anchor}">{label}</text>"#
    );
}

/// Width [px] of `text` at `font_size` px in DejaVu Sans (the plots' first font), rounded
/// up per character class from its advance widths (Arial, the fallback, is narrower): for
/// laying out labels without the font at hand.
pub fn text_width(text: &str, font_size: f64) -> f64 {
    let em: f64 = text
        .chars()
        .map(|c| match c {
            'i' | 'j' | 'l' | '.' | ',' | ':' | ';' | '\'' | '!' | '|' | ' ' => 0.33,
            'f' | 'r' | 't' | '(' | ')' | '[' | ']' | '/' => 0.43,
            'm' | 'w' | 'M' | 'W' | '—' | '%' => 1.0,
            c if c.is_ascii_uppercase() => 0.8,
            _ => 0.66,
        })
        .sum();
    em * font_size
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A non-empty range, widened by `pad` of its span (or ±1 around a constant).
fn padded_range(a: f64, b: f64, pad: f64) -> (f64, f64) {
    if !(a.is_finite() && b.is_finite()) {
        return (0.0, 1.0);
    }
    if b - a <= 1e-12 * a.abs().max(b.abs()).max(1e-300) {
        let d = if a == 0.0 { 1.0 } else { 0.1 * a.abs() };
        return (a - d, b + d);
    }
    let d = (b - a) * pad;
    (a - d, b + d)
}

/// Ticks at 1, 2 or 5 × 10^k covering [a, b] with about `n` intervals.
pub fn nice_ticks(a: f64, b: f64, n: usize) -> Vec<f64> {
    if !(a.is_finite() && b.is_finite() && b > a) {
        return vec![];
    }
    let raw = (b - a) / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (a / step).ceil() as i64;
    let last = (b / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Labels with as many decimals as the tick step needs.
fn tick_labels(t: &[f64]) -> Vec<String> {
    let step = if t.len() > 1 { t[1] - t[0] } else { 1.0 };
    let dec = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    t.iter()
        .map(|v| {
            let v = if v.abs() < step * 1e-9 { 0.0 } else { *v };
            format!("{v:.dec$}")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round() {
        let t = nice_ticks(0.0, 1.0, 5);
        let want = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];
        assert_eq!(t.len(), want.len());
        assert!(
            t.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
            "{t:?}"
        );
        let t = nice_ticks(-13.0, 57.0, 7);
        assert_eq!(t.first().copied(), Some(-10.0));
        assert_eq!(t.last().copied(), Some(50.0));
        assert!(nice_ticks(1.0, 1.0, 5).is_empty());
    }

    #[test]
    fn svg_has_axes_legend_and_paths() {
        let mut p = Plot::new("t <1>", "time [s]", "angle [°]");
        p.add(Series::line("a", vec![(0.0, 0.0), (1.0, 2.0)], PALETTE[0]));
        p.add(
            Series::line(
                "b",
                vec![(0.0, 1.0), (f64::NAN, 1.0), (1.0, -1.0)],
                PALETTE[1],
            )
            .dashed(),
        );
        let s = p.to_svg();
        assert!(s.starts_with("<svg"));
        assert!(s.contains("t &lt;1&gt;"));
        assert!(s.contains("time [s]") && s.contains("angle [°]"));
        assert_eq!(s.matches("<path").count(), 3);
        assert!(s.contains("stroke-dasharray"));
    }
}
