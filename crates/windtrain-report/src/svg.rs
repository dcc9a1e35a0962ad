//! SVG figures for the report: line plots and heat maps, axes labelled with units.
//!
//! Plain strings out, no dependencies. Long series are reduced to a min/max envelope per pixel
//! column, so a 20 s record at 200 Hz still draws every peak in a small file.

use std::fmt::Write;

/// One line of a line plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Abscissae (in the x axis' unit).
    pub x: Vec<f64>,
    /// Ordinates (in the y axis' unit).
    pub y: Vec<f64>,
}

impl Series {
    /// A series from a label and its points.
    pub fn new(label: &str, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.to_string(),
            x,
            y,
        }
    }
}

/// A line plot.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    /// Title above the plot.
    pub title: String,
    /// X axis label with unit, e.g. `azimuth of blade 1 (deg)`.
    pub x_label: String,
    /// Y axis label with unit, e.g. `hub torque (MN m)`.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Logarithmic x axis.
    pub log_x: bool,
}

/// A heat map over a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    /// Title above the plot.
    pub title: String,
    /// X axis label with unit.
    pub x_label: String,
    /// Y axis label with unit.
    pub y_label: String,
    /// Colour-bar label with unit.
    pub z_label: String,
    /// Column values (drawn evenly spaced, labelled with their values).
    pub x: Vec<f64>,
    /// Row values (drawn evenly spaced, bottom to top).
    pub y: Vec<f64>,
    /// `z[row][column]`.
    pub z: Vec<Vec<f64>>,
}

const W: f64 = 640.0;
const H: f64 = 340.0;
const ML: f64 = 78.0;
const MR: f64 = 18.0;
const MT: f64 = 30.0;
const MB: f64 = 48.0;
const COLOURS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

/// Escape text for XML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Round tick positions covering [lo, hi] (steps of 1, 2 or 5 times a power of ten).
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() * step;
    let mut v = Vec::new();
    let mut t = first;
    while t <= hi + step * 1e-9 {
        v.push(if t.abs() < step * 1e-9 { 0.0 } else { t });
        t += step;
    }
    v
}

/// Compact number text for tick labels.
pub fn fmt_tick(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        let e = a.log10().floor();
        let m = v / 10f64.powf(e);
        if (m.abs() - 1.0).abs() < 1e-9 {
            format!("{}1e{}", if v < 0.0 { "-" } else { "" }, e as i32)
        } else {
            format!("{m:.3}e{}", e as i32)
                .replace(".000e", "e")
                .replace("00e", "e")
                .replace("0e", "e")
        }
    } else {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}

fn finite_range(vals: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        None
    } else if hi - lo < 1e-12 * hi.abs().max(1e-300) {
        let pad = if lo == 0.0 { 1.0 } else { lo.abs() * 0.01 };
        Some((lo - pad, hi + pad))
    } else {
        Some((lo, hi))
    }
}

/// Reduce `(x, y)` to at most about `2 * columns` points keeping each column's min and max.
fn envelope(x: &[f64], y: &[f64], x_of: &dyn Fn(f64) -> f64, columns: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    let pts: Vec<(f64, f64)> = (0..n)
        .filter(|&k| x[k].is_finite() && y[k].is_finite())
        .map(|k| (x_of(x[k]), y[k]))
        .collect();
    if pts.len() <= 2 * columns {
        return pts;
    }
    let (x0, x1) = (pts[0].0, pts[pts.len() - 1].0);
    let width = (x1 - x0).max(1e-300) / columns as f64;
    let mut out = Vec::with_capacity(2 * columns + 2);
    let mut k = 0;
    while k < pts.len() {
        let col = ((pts[k].0 - x0) / width).floor();
        let mut j = k;
        let (mut imin, mut imax) = (k, k);
        while j < pts.len() && ((pts[j].0 - x0) / width).floor() == col {
            if pts[j].1 < pts[imin].1 {
                imin = j;
            }
            if pts[j].1 > pts[imax].1 {
                imax = j;
            }
            j += 1;
        }
        let (a, b) = if imin < imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push(pts[a]);
        if b != a {
            out.push(pts[b]);
        }
        k = j;
    }
    out
}

fn frame(svg: &mut String, title: &str, x_label: &str, y_label: &str) {
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {W} {H}" width="{W}" height="{H}" font-family="sans-serif" font-size="11">"#
    );
    let _ = write!(
        svg,
        r#"<rect width="{W}" height="{H}" fill="white"/><text x="{}" y="18" text-anchor="middle" font-size="13">{}</text>"#,
        W / 2.0,
        esc(title)
    );
    let _ = write!(
        svg,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        ML + (W - ML - MR) / 2.0,
        H - 8.0,
        esc(x_label)
    );
    let _ = write!(
        svg,
        r#"<text transform="translate(14,{}) rotate(-90)" text-anchor="middle">{}</text>"#,
        MT + (H - MT - MB) / 2.0,
        esc(y_label)
    );
}

/// Render a line plot as an SVG string.
pub fn line_plot(p: &LinePlot) -> String {
    let mut svg = String::new();
    frame(&mut svg, &p.title, &p.x_label, &p.y_label);
    let fx = |v: f64| if p.log_x { v.max(1e-300).log10() } else { v };
    let xr = finite_range(p.series.iter().flat_map(|s| s.x.iter().map(|v| fx(*v))));
    let yr = finite_range(p.series.iter().flat_map(|s| s.y.iter().copied()));
    let (Some((x0, x1)), Some((y0, y1))) = (xr, yr) else {
        svg.push_str(r#"<text x="320" y="170" text-anchor="middle">no data</text></svg>"#);
        return svg;
    };
    let pad = (y1 - y0) * 0.05;
    let (y0, y1) = (y0 - pad, y1 + pad);
    let pw = W - ML - MR;
    let ph = H - MT - MB;
    let sx = |v: f64| ML + (v - x0) / (x1 - x0) * pw;
    let sy = |v: f64| MT + ph - (v - y0) / (y1 - y0) * ph;
    let _ = write!(
        svg,
        r##"<rect x="{ML}" y="{MT}" width="{pw}" height="{ph}" fill="none" stroke="#444"/>"##
    );
    for t in nice_ticks(y0, y1, 6) {
        let y = sy(t);
        let _ = write!(
            svg,
            r##"<line x1="{ML}" x2="{}" y1="{y:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{}" y="{:.1}" text-anchor="end">{}</text>"##,
            ML + pw,
            ML - 4.0,
            y + 4.0,
            fmt_tick(t)
        );
    }
    let xt = if p.log_x {
        (x0.ceil() as i64..=x1.floor() as i64)
            .map(|e| e as f64)
            .collect()
    } else {
        nice_ticks(x0, x1, 8)
    };
    for t in xt {
        let x = sx(t);
        let label = if p.log_x {
            fmt_tick(10f64.powf(t))
        } else {
            fmt_tick(t)
        };
        let _ = write!(
            svg,
            r##"<line x1="{x:.1}" x2="{x:.1}" y1="{MT}" y2="{}" stroke="#ddd"/><text x="{x:.1}" y="{}" text-anchor="middle">{label}</text>"##,
            MT + ph,
            MT + ph + 14.0
        );
    }
    for (i, s) in p.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let pts = envelope(&s.x, &s.y, &fx, 600);
        let mut d = String::new();
        for (k, (x, y)) in pts.iter().enumerate() {
            let _ = write!(
                d,
                "{}{:.1},{:.1}",
                if k == 0 { "M" } else { " L" },
                sx(*x),
                sy(*y)
            );
        }
        let marker = pts.len() <= 12;
        let _ = write!(
            svg,
            r#"<path d="{d}" fill="none" stroke="{colour}" stroke-width="1.3"/>"#
        );
        if marker {
            for (x, y) in &pts {
                let _ = write!(
                    svg,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="2.5" fill="{colour}"/>"#,
                    sx(*x),
                    sy(*y)
                );
            }
        }
        let ly = MT + 14.0 + 14.0 * i as f64;
        let _ = write!(
            svg,
            r#"<line x1="{}" x2="{}" y1="{ly}" y2="{ly}" stroke="{colour}" stroke-width="2"/><text x="{}" y="{}">{}</text>"#,
            ML + 8.0,
            ML + 26.0,
            ML + 30.0,
            ly + 4.0,
            esc(&s.label)
        );
    }
    svg.push_str("</svg>");
    svg
}

/// Colour of `t` in [0, 1] on a perceptually ordered (viridis-like) ramp.
fn ramp(t: f64) -> String {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(STOPS.len() - 2);
    let w = s - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    format!(
        "rgb({:.0},{:.0},{:.0})",
        a.0 + w * (b.0 - a.0),
        a.1 + w * (b.1 - a.1),
        a.2 + w * (b.2 - a.2)
    )
}

/// Colour-bar end label: enough digits to tell close values apart.
fn bar_label(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) {
        format!("{v:.4e}")
    } else {
        format!("{v:.5}")
    }
}

/// Fill of a heat-map cell whose case failed (not on the colour ramp).
const FAILED_FILL: &str = "rgb(200,200,200)";

/// Render a heat map as an SVG string, each cell annotated with its value (`failed` for a
/// non-finite cell).
pub fn heat_map(m: &HeatMap) -> String {
    let mut svg = String::new();
    frame(&mut svg, &m.title, &m.x_label, &m.y_label);
    let nx = m.x.len();
    let ny = m.y.len();
    let zr = finite_range(m.z.iter().flat_map(|r| r.iter().copied()));
    let (Some((z0, z1)), true) = (zr, nx > 0 && ny > 0) else {
        svg.push_str(r#"<text x="320" y="170" text-anchor="middle">no data</text></svg>"#);
        return svg;
    };
    let bar = 70.0;
    let pw = W - ML - MR - bar;
    let ph = H - MT - MB;
    let cw = pw / nx as f64;
    let ch = ph / ny as f64;
    for (iy, row) in m.z.iter().enumerate().take(ny) {
        for (ix, z) in row.iter().enumerate().take(nx) {
            let x = ML + ix as f64 * cw;
            let y = MT + ph - (iy as f64 + 1.0) * ch;
            // A failed case (non-finite value) is a grey cell labelled "failed", outside the
            // colour scale, which spans the computed cells only.
            if !z.is_finite() {
                let _ = write!(
                    svg,
                    r#"<rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="{FAILED_FILL}"><title>failed</title></rect>"#,
                    cw + 0.5,
                    ch + 0.5,
                );
                if nx <= 10 && ny <= 10 {
                    let _ = write!(
                        svg,
                        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="black" font-size="10">failed</text>"#,
                        x + cw / 2.0,
                        y + ch / 2.0 + 3.0
                    );
                }
                continue;
            }
            let t = (z - z0) / (z1 - z0);
            let _ = write!(
                svg,
                r#"<rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="{}"><title>{}</title></rect>"#,
                cw + 0.5,
                ch + 0.5,
                ramp(t),
                fmt_tick(*z)
            );
            if nx <= 10 && ny <= 10 {
                let colour = if t > 0.6 { "black" } else { "white" };
                let _ = write!(
                    svg,
                    r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="{colour}" font-size="10">{z:.4}</text>"#,
                    x + cw / 2.0,
                    y + ch / 2.0 + 3.0
                );
            }
        }
    }
    for (ix, v) in m.x.iter().enumerate() {
        let _ = write!(
            svg,
            r#"<text x="{:.1}" y="{}" text-anchor="middle">{}</text>"#,
            ML + (ix as f64 + 0.5) * cw,
            MT + ph + 14.0,
            fmt_tick(*v)
        );
    }
    for (iy, v) in m.y.iter().enumerate() {
        let _ = write!(
            svg,
            r#"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
            ML - 4.0,
            MT + ph - (iy as f64 + 0.5) * ch + 4.0,
            fmt_tick(*v)
        );
    }
    // Colour bar.
    let bx = ML + pw + 16.0;
    let steps = 24;
    for k in 0..steps {
        let t = k as f64 / (steps - 1) as f64;
        let y = MT + ph - (k as f64 + 1.0) * ph / steps as f64;
        let _ = write!(
            svg,
            r#"<rect x="{bx:.1}" y="{y:.1}" width="14" height="{:.1}" fill="{}"/>"#,
            ph / steps as f64 + 0.5,
            ramp(t)
        );
    }
    let _ = write!(
        svg,
        r#"<text x="{:.1}" y="{}" font-size="10">{}</text><text x="{:.1}" y="{}" font-size="10">{}</text>"#,
        bx + 16.0,
        MT + 8.0,
        bar_label(z1),
        bx + 16.0,
        MT + ph,
        bar_label(z0)
    );
    let _ = write!(
        svg,
        r#"<text transform="translate({:.1},{}) rotate(90)" text-anchor="middle" font-size="10">{}</text>"#,
        bx + 50.0,
        MT + ph / 2.0,
        esc(&m.z_label)
    );
    svg.push_str("</svg>");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let t = nice_ticks(0.03, 0.97, 5);
        assert_eq!(t, vec![0.2, 0.4, 0.6000000000000001, 0.8]);
        assert_eq!(
            nice_ticks(0.0, 10.0, 5),
            vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        );
        assert_eq!(fmt_tick(1e6), "1e6");
        assert_eq!(fmt_tick(1.5), "1.5");
    }

    #[test]
    fn line_plot_is_well_formed_and_labelled() {
        let x: Vec<f64> = (0..10_000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = x.iter().map(|t| (20.0 * t).sin()).collect();
        let svg = line_plot(&LinePlot {
            title: "t & <x>".into(),
            x_label: "time (s)".into(),
            y_label: "torque (N m)".into(),
            series: vec![Series::new("a", x, y)],
            log_x: false,
        });
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>"));
        assert!(svg.contains("time (s)") && svg.contains("torque (N m)"));
        assert!(svg.contains("t &amp; &lt;x&gt;"));
        // The envelope keeps the file small: at most ~2 points per column.
        assert!(svg.matches(" L").count() < 1300);
    }

    #[test]
    fn heat_map_has_every_cell() {
        let svg = heat_map(&HeatMap {
            title: "SL".into(),
            x_label: "K_s (N/m)".into(),
            y_label: "K_p (N/m)".into(),
            z_label: "SL (-)".into(),
            x: vec![1e6, 1e7, 1e8],
            y: vec![1e6, 1e9],
            z: vec![vec![1.0, 1.1, 1.2], vec![1.3, 1.4, 1.5]],
        });
        assert_eq!(svg.matches("<title>").count(), 6);
        assert!(svg.contains("1e9"));
    }

    #[test]
    fn heat_map_marks_failed_cells_and_scales_on_the_computed_ones() {
        let svg = heat_map(&HeatMap {
            title: "SL".into(),
            x_label: "K_s (N/m)".into(),
            y_label: "K_p (N/m)".into(),
            z_label: "SL (-)".into(),
            x: vec![1e6, 1e7],
            y: vec![1e6, 1e9],
            z: vec![vec![1.0, f64::NAN], vec![1.5, 2.0]],
        });
        assert_eq!(svg.matches("<title>failed</title>").count(), 1);
        assert_eq!(svg.matches(FAILED_FILL).count(), 1);
        assert!(!svg.contains("NaN"), "{svg}");
        // The colour bar spans the computed cells, 1 to 2.
        assert!(svg.contains(">1.00000<") && svg.contains(">2.00000<"));
    }
}
