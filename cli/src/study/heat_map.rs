//! The cost map of a tuning as SVG: J over the tuning grid (cells coloured by log₁₀ J, in the
//! search's unit coordinates, so k_p is logarithmic and k_i linear near 0 and logarithmic
//! above 1), with the grid optimum, each Nelder–Mead path, the tuned gains and the paper's
//! Table 1 gains marked. Hand-written like [`super::svg_plot`].

use std::fmt::Write;

use super::svg_plot::PALETTE;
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

/// The SVG of the cost map of `t` (a tuning with options `opts`), `table1` the paper's gains.
pub fn cost_map_svg(title: &str, opts: &TuneOptions, t: &TuneResult, table1: (f64, f64)) -> String {
    let (nkp, nki) = opts.grid;
    let (w, h) = (720.0, 560.0);
    let (ml, mr, mt, mb) = (78.0, 150.0, 40.0, 58.0);
    let (pw, ph) = (w - ml - mr, h - mt - mb);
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
    for &ki in ticks
        .iter()
        .filter(|&&g| g >= opts.ki_range.0 && g <= opts.ki_range.1)
    {
        let y = sy(opts.unit(opts.kp_range.0, ki)[1]);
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
    let (bx, bw) = (ml + pw + 20.0, 18.0);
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
    for k in 0..=4 {
        let f = k as f64 / 4.0;
        let y = mt + (1.0 - f) * 0.55 * ph;
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}">{:.3}</text>"#,
            bx + bw + 4.0,
            y + 4.5,
            10f64.powf(lo + f * span)
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{bx:.2}" y="{:.2}">J (log scale)</text>"#,
        mt - 6.0
    );
    let ly = mt + 0.55 * ph + 30.0;
    let legend = [
        (
            format!(
                r#"<rect x="{bx:.2}" y="{:.2}" width="12" height="12" fill="none" stroke="{}" stroke-width="3"/>"#,
                ly - 10.0,
                PALETTE[1]
            ),
            "grid optimum",
        ),
        (
            format!(
                "<line x1=\"{bx:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"#404040\" stroke-width=\"2\"/>",
                ly + 14.0,
                bx + 14.0,
                ly + 14.0
            ),
            "Nelder–Mead path",
        ),
        (
            format!(
                r#"<circle cx="{:.2}" cy="{:.2}" r="6" fill="{}" stroke="black"/>"#,
                bx + 6.0,
                ly + 34.0,
                PALETTE[1]
            ),
            "tuned",
        ),
        (
            format!(
                r#"<path d="M{:.2},{:.2} l7,7 l-7,7 l-7,-7 Z" fill="{}" stroke="black"/>"#,
                bx + 6.0,
                ly + 51.0,
                PALETTE[3]
            ),
            "Table 1",
        ),
    ];
    for (k, (mark, label)) in legend.iter().enumerate() {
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
