//! Minimal SVG figures (line plots with shaded bands in a grid of panels), written by the
//! harness next to its JSON reports so results can be looked at, not only read.
//! Series may contain NaN: a NaN breaks a line or band into separate pieces.

use std::fmt::Write as _;
use std::path::Path;

pub const BLUE: &str = "#1f77b4";
pub const ORANGE: &str = "#ff7f0e";
pub const GREEN: &str = "#2ca02c";
pub const RED: &str = "#d62728";
pub const BLACK: &str = "#222222";
pub const GREY: &str = "#7f7f7f";

#[derive(Debug, Clone)]
pub enum Series {
    Line {
        label: String,
        xs: Vec<f64>,
        ys: Vec<f64>,
        color: &'static str,
        dashed: bool,
    },
    Band {
        label: String,
        xs: Vec<f64>,
        lo: Vec<f64>,
        hi: Vec<f64>,
        color: &'static str,
    },
}

#[derive(Debug, Clone, Default)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Text at data coordinates (x, y): axis names of a projected 3-D view, for instance.
    pub notes: Vec<(f64, f64, String)>,
}

#[derive(Debug, Clone)]
pub struct Figure {
    pub title: String,
    pub columns: usize,
    pub panels: Vec<Panel>,
}

const PANEL_W: f64 = 460.0;
const PANEL_H: f64 = 260.0;
const MARGIN_L: f64 = 64.0;
const MARGIN_R: f64 = 16.0;
const MARGIN_T: f64 = 30.0;
const MARGIN_B: f64 = 44.0;
const TITLE_H: f64 = 34.0;
/// A legend row's height, an entry's swatch and gap, and the width of a character (12 px
/// sans-serif; 16 px for the title), for laying legends out below their panel.
const LEGEND_ROW_H: f64 = 16.0;
const LEGEND_SWATCH_W: f64 = 24.0;
const LEGEND_GAP: f64 = 14.0;
const CHAR_W: f64 = 6.6;
const TITLE_CHAR_W: f64 = 8.8;

impl Panel {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            notes: Vec::new(),
        }
    }

    pub fn line(
        mut self,
        label: &str,
        xs: Vec<f64>,
        ys: Vec<f64>,
        color: &'static str,
        dashed: bool,
    ) -> Self {
        self.series.push(Series::Line {
            label: label.into(),
            xs,
            ys,
            color,
            dashed,
        });
        self
    }

    pub fn note(mut self, x: f64, y: f64, text: &str) -> Self {
        self.notes.push((x, y, text.into()));
        self
    }

    pub fn band(
        mut self,
        label: &str,
        xs: Vec<f64>,
        lo: Vec<f64>,
        hi: Vec<f64>,
        color: &'static str,
    ) -> Self {
        self.series.push(Series::Band {
            label: label.into(),
            xs,
            lo,
            hi,
            color,
        });
        self
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        let mut see = |x: f64, y: f64| {
            if x.is_finite() && y.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        };
        for s in &self.series {
            match s {
                Series::Line { xs, ys, .. } => xs.iter().zip(ys).for_each(|(&x, &y)| see(x, y)),
                Series::Band { xs, lo, hi, .. } => {
                    for i in 0..xs.len() {
                        see(xs[i], lo[i]);
                        see(xs[i], hi[i]);
                    }
                }
            }
        }
        if !x0.is_finite() {
            return ((0.0, 1.0), (0.0, 1.0));
        }
        let widen = |a: f64, b: f64| {
            if b - a < 1e-12 * (1.0 + a.abs()) {
                (a - 0.5, b + 0.5)
            } else {
                let pad = 0.05 * (b - a);
                (a - pad, b + pad)
            }
        };
        (widen(x0, x1), widen(y0, y1))
    }
}

/// About five "nice" tick values (1, 2, 5 × 10^k) covering [a, b].
fn ticks(a: f64, b: f64) -> Vec<f64> {
    let raw = (b - a) / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .min_by(|x, y| (x / raw).ln().abs().total_cmp(&(y / raw).ln().abs()))
        .unwrap_or(mag);
    let mut t = (a / step).ceil() * step;
    let mut out = Vec::new();
    while t <= b + 1e-9 * step {
        out.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
        t += step;
    }
    out
}

fn fmt_tick(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.0e}")
    } else {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Split indices into runs where all the given series are finite.
fn finite_runs(n: usize, ok: impl Fn(usize) -> bool) -> Vec<std::ops::Range<usize>> {
    let mut runs = Vec::new();
    let mut start = None;
    for i in 0..=n {
        let good = i < n && ok(i);
        match (good, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                runs.push(s..i);
                start = None;
            }
            _ => {}
        }
    }
    runs
}

impl Figure {
    pub fn new(title: &str, columns: usize) -> Self {
        Figure {
            title: title.into(),
            columns: columns.max(1),
            panels: Vec::new(),
        }
    }

    pub fn panel(mut self, p: Panel) -> Self {
        self.panels.push(p);
        self
    }

    pub fn to_svg(&self) -> String {
        let cols = self.columns.min(self.panels.len().max(1));
        let rows = self.panels.len().div_ceil(cols).max(1);
        // Each row of panels is as tall as its longest legend needs (legends sit below the
        // plotted data, never on it).
        let row_h: Vec<f64> = (0..rows)
            .map(|r| {
                let legend_rows = self.panels[r * cols..((r + 1) * cols).min(self.panels.len())]
                    .iter()
                    .map(|p| legend_layout(p).1)
                    .max()
                    .unwrap_or(0);
                PANEL_H + LEGEND_ROW_H * legend_rows as f64
            })
            .collect();
        // Wide enough for the whole title.
        let title_w = TITLE_CHAR_W * self.title.chars().count() as f64 + 40.0;
        let (w, h) = (
            (cols as f64 * PANEL_W).max(title_w),
            TITLE_H + row_h.iter().sum::<f64>(),
        );
        let mut svg = String::new();
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="22" text-anchor="middle" font-size="16">{}</text>"#,
            w / 2.0,
            escape(&self.title)
        );
        for (k, p) in self.panels.iter().enumerate() {
            let ox = (k % cols) as f64 * PANEL_W;
            let oy = TITLE_H + row_h[..k / cols].iter().sum::<f64>();
            draw_panel(&mut svg, p, k, ox, oy);
        }
        svg.push_str("</svg>\n");
        svg
    }

    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        std::fs::write(path, self.to_svg())
    }
}

/// Where a note centred at `x` is drawn so that all of it stays over its plot area (`l` to
/// `l + pw`): a note at the area's edge would otherwise run into the next panel's labels.
fn note_centre(x: f64, text: &str, l: f64, pw: f64) -> f64 {
    // 11-pixel text, a little narrower than the 12-pixel legends' CHAR_W.
    let half = 0.5 * CHAR_W * 11.0 / 12.0 * text.chars().count() as f64;
    if 2.0 * half >= pw {
        return l + 0.5 * pw;
    }
    x.clamp(l + half, l + pw - half)
}

fn draw_panel(svg: &mut String, p: &Panel, id: usize, ox: f64, oy: f64) {
    let ((x0, x1), (y0, y1)) = p.ranges();
    let (l, t) = (ox + MARGIN_L, oy + MARGIN_T);
    let (pw, ph) = (PANEL_W - MARGIN_L - MARGIN_R, PANEL_H - MARGIN_T - MARGIN_B);
    let sx = |x: f64| l + (x - x0) / (x1 - x0) * pw;
    let sy = |y: f64| t + ph - (y - y0) / (y1 - y0) * ph;
    let _ = writeln!(
        svg,
        r##"<rect x="{l}" y="{t}" width="{pw}" height="{ph}" fill="none" stroke="#999"/>"##
    );
    for v in ticks(x0, x1) {
        let x = sx(v);
        let _ = writeln!(
            svg,
            r##"<line x1="{x:.1}" y1="{t}" x2="{x:.1}" y2="{:.1}" stroke="#eee"/>"##,
            t + ph
        );
        let _ = writeln!(
            svg,
            r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            t + ph + 15.0,
            fmt_tick(v)
        );
    }
    for v in ticks(y0, y1) {
        let y = sy(v);
        let _ = writeln!(
            svg,
            r##"<line x1="{l}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#eee"/>"##,
            l + pw
        );
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            l - 5.0,
            y + 4.0,
            fmt_tick(v)
        );
    }
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="13">{}</text>"#,
        l + pw / 2.0,
        oy + 18.0,
        escape(&p.title)
    );
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        l + pw / 2.0,
        t + ph + 32.0,
        escape(&p.x_label)
    );
    let (yx, yy) = (ox + 14.0, t + ph / 2.0);
    let _ = writeln!(
        svg,
        r#"<text x="{yx}" y="{yy}" text-anchor="middle" transform="rotate(-90 {yx} {yy})">{}</text>"#,
        escape(&p.y_label)
    );
    let _ = writeln!(
        svg,
        r#"<clipPath id="clip{id}"><rect x="{l}" y="{t}" width="{pw}" height="{ph}"/></clipPath><g clip-path="url(#clip{id})">"#
    );
    for s in &p.series {
        match s {
            Series::Band {
                xs, lo, hi, color, ..
            } => {
                for run in finite_runs(xs.len(), |i| {
                    xs[i].is_finite() && lo[i].is_finite() && hi[i].is_finite()
                }) {
                    let mut pts = String::new();
                    for i in run.clone() {
                        let _ = write!(pts, "{:.1},{:.1} ", sx(xs[i]), sy(hi[i]));
                    }
                    for i in run.rev() {
                        let _ = write!(pts, "{:.1},{:.1} ", sx(xs[i]), sy(lo[i]));
                    }
                    let _ = writeln!(
                        svg,
                        r#"<polygon points="{pts}" fill="{color}" fill-opacity="0.22" stroke="none"/>"#
                    );
                }
            }
            Series::Line {
                xs,
                ys,
                color,
                dashed,
                ..
            } => {
                for run in finite_runs(xs.len(), |i| xs[i].is_finite() && ys[i].is_finite()) {
                    let mut pts = String::new();
                    for i in run {
                        let _ = write!(pts, "{:.1},{:.1} ", sx(xs[i]), sy(ys[i]));
                    }
                    let dash = if *dashed {
                        r#" stroke-dasharray="5,3""#
                    } else {
                        ""
                    };
                    let _ = writeln!(
                        svg,
                        r#"<polyline points="{pts}" fill="none" stroke="{color}" stroke-width="1.6"{dash}/>"#
                    );
                }
            }
        }
    }
    let _ = writeln!(svg, "</g>");
    for (x, y, text) in &p.notes {
        let _ = writeln!(
            svg,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="11" fill="#555">{}</text>"##,
            note_centre(sx(*x), text, l, pw),
            sy(*y),
            escape(text)
        );
    }
    // Legend below the x axis's label, in rows that fit the panel's width.
    let (places, _) = legend_layout(p);
    let top = t + ph + MARGIN_B + 6.0;
    let labelled = p.series.iter().filter(|s| !series_label(s).is_empty());
    for (s, &(x, row)) in labelled.zip(&places) {
        let (lx, ly) = (l + x, top + LEGEND_ROW_H * row as f64);
        match s {
            Series::Band { color, .. } => {
                let _ = writeln!(
                    svg,
                    r#"<rect x="{lx:.1}" y="{:.1}" width="18" height="8" fill="{color}" fill-opacity="0.3"/>"#,
                    ly - 7.0
                );
            }
            Series::Line { color, dashed, .. } => {
                let dash = if *dashed {
                    r#" stroke-dasharray="5,3""#
                } else {
                    ""
                };
                let _ = writeln!(
                    svg,
                    r#"<line x1="{lx:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{color}" stroke-width="2"{dash}/>"#,
                    ly - 3.0,
                    lx + 18.0,
                    ly - 3.0
                );
            }
        }
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{ly:.1}">{}</text>"#,
            lx + LEGEND_SWATCH_W,
            escape(series_label(s))
        );
    }
}

fn series_label(s: &Series) -> &str {
    match s {
        Series::Line { label, .. } | Series::Band { label, .. } => label,
    }
}

/// Where each labelled series' legend entry goes below the panel (x from the plot's left
/// edge, row), left to right and wrapping at the plot's width; and how many rows that takes.
fn legend_layout(p: &Panel) -> (Vec<(f64, usize)>, usize) {
    let width = PANEL_W - MARGIN_L - MARGIN_R;
    let (mut x, mut row, mut places) = (0.0, 0usize, Vec::new());
    for s in &p.series {
        let label = series_label(s);
        if label.is_empty() {
            continue;
        }
        let w = LEGEND_SWATCH_W + CHAR_W * label.chars().count() as f64;
        if x > 0.0 && x + w > width {
            (x, row) = (0.0, row + 1);
        }
        places.push((x, row));
        x += w + LEGEND_GAP;
    }
    let rows = if places.is_empty() { 0 } else { row + 1 };
    (places, rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_nice_and_cover_the_range() {
        assert_eq!(ticks(0.0, 10.0), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = ticks(-0.37, 0.81);
        assert!(t.first().unwrap() >= &-0.37 && t.last().unwrap() <= &0.81 && t.len() >= 4);
    }

    #[test]
    fn nan_splits_lines_and_the_svg_is_well_formed() {
        let p = Panel::new("t", "x", "y").line(
            "a",
            vec![0.0, 1.0, 2.0, 3.0, 4.0],
            vec![0.0, 1.0, f64::NAN, 1.0, 0.0],
            BLUE,
            false,
        );
        let svg = Figure::new("fig & <test>", 1).panel(p).to_svg();
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert!(svg.contains("fig &amp; &lt;test&gt;"));
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(!svg.contains("NaN"));
    }

    #[test]
    fn a_note_at_the_plot_areas_edge_stays_over_it() {
        let (l, pw) = (60.0, 300.0);
        let text = "ee_x [m] -0.20 → 0.21"; // 21 characters, about 127 px at 11 px
        let half = 0.5 * CHAR_W * 11.0 / 12.0 * 21.0;
        assert_eq!(note_centre(l + pw, text, l, pw), l + pw - half);
        assert_eq!(note_centre(l, text, l, pw), l + half);
        assert_eq!(note_centre(l + 150.0, text, l, pw), l + 150.0);
        // Wider than the area: centred on it.
        assert_eq!(note_centre(l, &"x".repeat(100), l, pw), l + 150.0);
    }

    #[test]
    fn legends_sit_below_the_plot_and_titles_fit() {
        let mut p = Panel::new("t", "x", "y");
        for k in 0..6 {
            p = p.line(
                &format!("a fairly long series name {k}"),
                vec![0.0, 1.0],
                vec![0.0, 1.0],
                BLUE,
                false,
            );
        }
        let (places, rows) = legend_layout(&p);
        assert_eq!(places.len(), 6);
        assert!(rows >= 3, "six long names wrap: {rows} rows");
        let width = PANEL_W - MARGIN_L - MARGIN_R;
        for &(x, _) in &places {
            let w = LEGEND_SWATCH_W + CHAR_W * 27.0;
            assert!(x + w <= width + 1e-9, "entry at {x} overflows");
        }
        let svg = Figure::new("t", 1).panel(p).to_svg();
        // Every legend label's baseline is below the plot area's bottom edge.
        let plot_bottom = TITLE_H + PANEL_H - MARGIN_B;
        for line in svg.lines().filter(|l| l.contains(">a fairly long")) {
            let y: f64 = line
                .split("y=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap()
                .parse()
                .unwrap();
            assert!(y > plot_bottom + 20.0, "legend at y = {y}");
        }
        let h = TITLE_H + PANEL_H + LEGEND_ROW_H * rows as f64;
        assert!(
            svg.contains(&format!("height=\"{h}\"")),
            "room for the legend"
        );
        let long = "x".repeat(80);
        let svg = Figure::new(&long, 1)
            .panel(Panel::new("t", "x", "y"))
            .to_svg();
        let w = TITLE_CHAR_W * 80.0 + 40.0;
        assert!(
            svg.contains(&format!("width=\"{w}\"")),
            "wide enough for the title"
        );
    }
}
