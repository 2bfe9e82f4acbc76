//! The cost map of a tuning as SVG: J over the tuning grid (cells coloured by log₁₀ J, in the
//! search's unit coordinates, so k_p is logarithmic and k_i linear near 0 and logarithmic
//! above 1), with the grid optimum, each Nelder–Mead path, the tuned gains and the paper's
//! Table 1 gains marked. Hand-written like [`super::svg_plot`].

use std::fmt::Write;

use super::svg_plot::{text_width, PALETTE};
use super::{CycleMetrics, TuneOptions, TuneResult};

/// The grid point with the smallest finite J (the first of equals, in grid order): where the
/// local searches start from.
pub fn grid_optimum(t: &TuneResult) -> Option<&CycleMetrics> {
    t.grid
        .iter()
        .filter(|m| m.cost.is_finite())
        .fold(None, |best: Option<&CycleMetrics>, m| match best {
            Some(b) if b.cost <= m.cost => Some(b),
            _ => Some(m),
        })
}

/// Colour of x ∈ [0, 1] on the viridis scale (5 stops, linear in between).
fn viridis(x: f64) -> String {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = if x.is_finite() {
        x.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = x * (STOPS.len() - 1) as f64;
    let i = (f.floor() as usize).min(STOPS.len() - 2);
    let w = f - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let c = |p: f64, q: f64| (p + w * (q - p)).round() as u8;
    format!("#{:02x}{:02x}{:02x}", c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The title of the colour bar.
const BAR_TITLE: &str = "J (log scale)";

/// The SVG of the cost map of `t` (a tuning with options `opts`), `table1` the paper's gains.
pub fn cost_map_svg(title: &str, opts: &TuneOptions, t: &TuneResult, table1: (f64, f64)) -> String {
    let (nkp, nki) = opts.grid;
    let (ml, mt, mb, h) = (78.0, 40.0, 58.0, 560.0);
    let (pw, ph) = (492.0, h - mt - mb);
    // Cells centred on the grid points: the frame spans half a cell beyond the box.
    let (du, dv) = (1.0 / (nkp - 1) as f64, 1.0 / (nki - 1) as f64);
    let sx = |u: f64| ml + (u + 0.5 * du) / (1.0 + du) * pw;
    let sy = |v: f64| mt + (1.0 + 0.5 * dv - v) / (1.0 + dv) * ph;
    let finite: Vec<f64> = t
        .grid
        .iter()
        .map(|m| m.cost)
        .filter(|c| c.is_finite() && *c > 0.0)
        .collect();
    let lo = finite.iter().fold(f64::INFINITY, |a, c| a.min(c.log10()));
    let hi = finite
        .iter()
        .fold(f64::NEG_INFINITY, |a, c| a.max(c.log10()));
    let span = if hi > lo { hi - lo } else { 1.0 };
    // The colour bar and the legend right of the plot; the right margin is as wide as their
    // widest text (bar: 18 px, 4 px gap, tick labels; legend: 20 px marks, then labels).
    let (bw, gap, pad) = (18.0, 20.0, 12.0);
    let bar_labels: Vec<String> = (0..=4)
        .map(|k| format!("{:.3}", 10f64.powf(lo + k as f64 / 4.0 * span)))
        .collect();
    let legend_labels = ["grid optimum", "Nelder–Mead path", "tuned", "Table 1"];
    let right = bar_labels
        .iter()
        .map(|l| bw + 4.0 + text_width(l, 13.0))
        .chain(legend_labels.iter().map(|l| 20.0 + text_width(l, 13.0)))
        .chain([text_width(BAR_TITLE, 13.0)])
        .fold(0.0, f64::max);
    let w = (ml + pw + gap + right + pad).ceil();

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Arial, sans-serif" font-size="13">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="24" text-anchor="middle" font-size="15" font-weight="bold">{}</text>"#,
        w / 2.0,
        esc(title)
    );
    for (k, m) in t.grid.iter().enumerate() {
        let (i, j) = (k / nki, k % nki);
        let (u, v) = (i as f64 * du, j as f64 * dv);
        let fill = if m.cost.is_finite() && m.cost > 0.0 {
            viridis((m.cost.log10() - lo) / span)
        } else {
            "#b0b0b0".to_string()
        };
        let (x0, x1) = (sx(u - 0.5 * du), sx(u + 0.5 * du));
        let (y0, y1) = (sy(v + 0.5 * dv), sy(v - 0.5 * dv));
        let _ = writeln!(
            s,
            r#"<rect x="{x0:.2}" y="{y0:.2}" width="{:.2}" height="{:.2}" fill="{fill}"><title>k_p = {:.4}, k_i = {:.4}, J = {:.5}</title></rect>"#,
            x1 - x0 + 0.3,
            y1 - y0 + 0.3,
            m.kp,
            m.ki,
            m.cost
        );
    }
    let _ = writeln!(
        s,
        r#"<rect x="{ml}" y="{mt}" width="{pw:.2}" height="{ph:.2}" fill="none" stroke="black"/>"#
    );
    // Axis ticks at round gains inside the box.
    let ticks = [0.0, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0];
    for &kp in ticks
        .iter()
        .filter(|&&g| g >= opts.kp_range.0 && g <= opts.kp_range.1)
    {
        let x = sx(opts.unit(kp, opts.ki_range.0)[0]);
        let _ = writeln!(
            s,
            r#"<line x1="{x:.2}" y1="{b:.2}" x2="{x:.2}" y2="{:.2}" stroke="black"/><text x="{x:.2}" y="{:.2}" text-anchor="middle">{kp}</text>"#,
            mt + ph + 5.0,
            mt + ph + 20.0,
            b = mt + ph
        );
    }
    // k_i is linear near 0: a tick closer than 14 px to the one below is left out.
    let mut last_y = f64::INFINITY;
    for &ki in ticks
        .iter()
        .filter(|&&g| g >= opts.ki_range.0 && g <= opts.ki_range.1)
    {
        let y = sy(opts.unit(opts.kp_range.0, ki)[1]);
        if last_y - y < 14.0 {
            continue;
        }
        last_y = y;
        let _ = writeln!(
            s,
            r#"<line x1="{:.2}" y1="{y:.2}" x2="{ml:.2}" y2="{y:.2}" stroke="black"/><text x="{:.2}" y="{:.2}" text-anchor="end">{ki}</text>"#,
            ml - 5.0,
            ml - 8.0,
            y + 4.5
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">k_p [V/rad] (logarithmic)</text>"#,
        ml + pw / 2.0,
        h - 14.0
    );
    let _ = writeln!(
        s,
        r#"<text transform="translate(18 {:.2}) rotate(-90)" text-anchor="middle">k_i [V/(rad·s)] (log above 1)</text>"#,
        mt + ph / 2.0
    );
    // Markers: Nelder–Mead paths, grid optimum, tuned gains, Table 1 gains.
    let at = |kp: f64, ki: f64| {
        let u = opts.unit(kp, ki);
        (sx(u[0]), sy(u[1]))
    };
    for path in &t.paths {
        let d: Vec<String> = path
            .iter()
            .enumerate()
            .map(|(k, &(kp, ki))| {
                let (x, y) = at(kp, ki);
                format!("{}{x:.2},{y:.2}", if k == 0 { "M" } else { " L" })
            })
            .collect();
        let _ = writeln!(
            s,
            r#"<path d="{}" fill="none" stroke="white" stroke-width="2"/>"#,
            d.join("")
        );
        for &(kp, ki) in path {
            let (x, y) = at(kp, ki);
            let _ = writeln!(
                s,
                r#"<circle cx="{x:.2}" cy="{y:.2}" r="2.5" fill="white"/>"#
            );
        }
    }
    if let Some(g) = grid_optimum(t) {
        let (x, y) = at(g.kp, g.ki);
        let _ = writeln!(
            s,
            r#"<rect x="{:.2}" y="{:.2}" width="16" height="16" fill="none" stroke="{}" stroke-width="3"/>"#,
            x - 8.0,
            y - 8.0,
            PALETTE[1]
        );
    }
    let (x, y) = at(t.kp, t.ki);
    let _ = writeln!(
        s,
        r#"<circle cx="{x:.2}" cy="{y:.2}" r="6" fill="{}" stroke="black"/>"#,
        PALETTE[1]
    );
    let (x, y) = at(table1.0, table1.1);
    let _ = writeln!(
        s,
        r#"<path d="M{x:.2},{:.2} L{:.2},{y:.2} L{x:.2},{:.2} L{:.2},{y:.2} Z" fill="{}" stroke="black"/>"#,
        y - 8.0,
        x + 8.0,
        y + 8.0,
        x - 8.0,
        PALETTE[3]
    );
    // Colour bar and legend at the right.
    let bx = ml + pw + gap;
    let steps = 40;
    for k in 0..steps {
        let f = k as f64 / steps as f64;
        let y = mt + (1.0 - f - 1.0 / steps as f64) * 0.55 * ph;
        let _ = writeln!(
            s,
            r#"<rect x="{bx:.2}" y="{y:.2}" width="{bw}" height="{:.2}" fill="{}"/>"#,
            0.55 * ph / steps as f64 + 0.3,
            viridis(f + 0.5 / steps as f64)
        );
    }
    for (k, label) in bar_labels.iter().enumerate() {
        let f = k as f64 / 4.0;
        let y = mt + (1.0 - f) * 0.55 * ph;
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}">{label}</text>"#,
            bx + bw + 4.0,
            y + 4.5
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{bx:.2}" y="{:.2}">{BAR_TITLE}</text>"#,
        mt - 12.0
    );
    // Legend: label k on the baseline ly + 24 k, its mark centred on the label's middle.
    let ly = mt + 0.55 * ph + 30.0;
    let mid = |k: usize| ly + 24.0 * k as f64 - 4.5;
    let marks = [
        format!(
            r#"<rect x="{bx:.2}" y="{:.2}" width="12" height="12" fill="none" stroke="{}" stroke-width="3"/>"#,
            mid(0) - 6.0,
            PALETTE[1]
        ),
        format!(
            "<line x1=\"{bx:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"#404040\" stroke-width=\"2\"/>",
            mid(1),
            bx + 14.0,
            mid(1)
        ),
        format!(
            r#"<circle cx="{:.2}" cy="{:.2}" r="6" fill="{}" stroke="black"/>"#,
            bx + 6.0,
            mid(2),
            PALETTE[1]
        ),
        format!(
            r#"<path d="M{:.2},{:.2} l7,7 l-7,7 l-7,-7 Z" fill="{}" stroke="black"/>"#,
            bx + 6.0,
            mid(3) - 7.0,
            PALETTE[3]
        ),
    ];
    for (k, (mark, label)) in marks.iter().zip(legend_labels).enumerate() {
        let _ = writeln!(
            s,
            r#"{mark}<text x="{:.2}" y="{:.2}">{label}</text>"#,
            bx + 20.0,
            ly + 24.0 * k as f64
        );
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 5×5 tuning whose J spans 0.01 … 123.456 (the widest colour-bar labels), with a
    /// Nelder–Mead path.
    fn tuning(opts: &TuneOptions) -> TuneResult {
        let (n, _) = opts.grid;
        let grid: Vec<CycleMetrics> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                let cost = 0.01 * 12345.6f64.powf(((i + j) as f64 / (2 * n - 2) as f64).powi(2));
                CycleMetrics {
                    kp: 0.1 + 20.0 * i as f64,
                    ki: 20.0 * j as f64,
                    duration: 0.987,
                    cost,
                    cost_muscle: cost / 2.0,
                    cost_tracking: cost / 2.0,
                    mise: 1e-3,
                }
            })
            .collect();
        TuneResult {
            kp: 3.0,
            ki: 4.0,
            cost: 0.01,
            cost_muscle: 0.005,
            cost_tracking: 0.005,
            mise: 1e-3,
            simulations: n * n + 10,
            grid_simulations: n * n,
            bound_simulations: 0,
            grid_skipped: 0,
            evaluations: n * n + 10,
            infeasible: 0,
            grid,
            paths: vec![vec![(0.1, 0.0), (1.0, 2.0), (3.0, 4.0)]],
        }
    }

    /// Every left-anchored text (the colour bar's and the legend's) ends inside the image,
    /// by the conservative width estimate of [`text_width`].
    #[test]
    fn colour_bar_and_legend_fit_inside_the_image() {
        let opts = TuneOptions {
            grid: (5, 5),
            ..TuneOptions::default()
        };
        let svg = cost_map_svg("AIS C", &opts, &tuning(&opts), (10.0, 5.0));
        #[cfg(feature = "png")]
        {
            // With the system's fonts: no ink in the image's last 3 px (the legend's labels
            // are not cut at the right edge).
            let pixmap = crate::study::report::png::render(&svg, 1.0).unwrap();
            let (w, h) = (pixmap.width(), pixmap.height());
            for y in 0..h {
                for x in w - 3..w {
                    let p = pixmap.pixel(x, y).unwrap();
                    assert!(
                        p.red() > 250 && p.green() > 250 && p.blue() > 250,
                        "ink at ({x}, {y}) of a {w} px wide cost map"
                    );
                }
            }
            if let Some(png) = std::env::var_os("KAFO_COST_MAP_PNG") {
                pixmap.save_png(png).unwrap();
            }
        }
        let attr = |tag: &str, name: &str| -> Option<f64> {
            let k = tag.find(&format!(" {name}=\""))? + name.len() + 3;
            tag[k..].split('"').next()?.parse().ok()
        };
        let width = attr(svg.lines().next().unwrap(), "width").expect("svg width");
        let mut checked = Vec::new();
        for piece in svg.split("<text").skip(1) {
            let (tag, rest) = piece.split_once('>').unwrap();
            let text = rest.split("</text>").next().unwrap();
            if tag.contains("text-anchor") || tag.contains("transform") {
                continue;
            }
            let x = attr(tag, "x").expect("x");
            let end = x + text_width(text, 13.0);
            assert!(
                end <= width,
                "'{text}' ends at {end:.1} px, the image is {width} px wide"
            );
            checked.push(text.to_string());
        }
        for label in [
            "Nelder–Mead path",
            "grid optimum",
            "J (log scale)",
            "123.456",
        ] {
            assert!(
                checked.iter().any(|t| t == label),
                "{label} not in {checked:?}"
            );
        }
    }
}
