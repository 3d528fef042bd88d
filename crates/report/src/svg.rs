//! A small, dependency-free SVG line-plot writer: axes with ticks and labels, several series
//! each with an optional ±SD band, a legend and vertical markers. Output is deterministic (the
//! same plot gives the same bytes: coordinates printed with two decimals, no hashing, no
//! time); text is escaped; a NaN (or infinite) sample breaks the line and the band there, so a
//! gap is drawn as a gap; an empty or flat range is widened so nothing divides by zero.
//!
//! Coordinates: data units on the axes (whatever the caller's units are, e.g. % gait cycle on x
//! and deg on y), SVG user units (px) in the output, y growing downwards as SVG has it.

use std::fmt::Write;

/// Margins of the plot area inside the SVG [px]: left, right, top, bottom.
pub const MARGIN: [f64; 4] = [58.0, 12.0, 36.0, 40.0];

/// One curve of a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Stroke and band colour, an SVG colour (`#1f77b4`, `grey`).
    pub color: String,
    /// x values [x-axis unit].
    pub x: Vec<f64>,
    /// y values [y-axis unit], as many as `x`; NaN where unknown.
    pub y: Vec<f64>,
    /// Standard deviation of `y` [y-axis unit]: the band `y ± sd` is drawn (light, under the
    /// lines) when given; as many as `x`.
    pub sd: Option<Vec<f64>>,
    /// Dashed line (e.g. a normative mean).
    pub dashed: bool,
}

/// A vertical line at `x`, e.g. foot off.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Position [x-axis unit].
    pub x: f64,
    /// Text next to the line's top.
    pub label: String,
    /// SVG colour.
    pub color: String,
}

/// A line plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    /// Title above the plot area.
    pub title: String,
    /// Draw the title above the plot (false: only as the SVG's `<title>`, when the page heads
    /// the panel itself).
    pub show_title: bool,
    /// x-axis label, with its unit (e.g. `gait cycle [%]`).
    pub x_label: String,
    /// y-axis label, with its unit (e.g. `angle [deg]`).
    pub y_label: String,
    /// Width and height of the SVG [px].
    pub size: (f64, f64),
    /// x-axis range [x-axis unit]; `None`: from the data, widened to round ticks.
    pub x_range: Option<(f64, f64)>,
    /// Curves, drawn in order (bands first, then lines).
    pub series: Vec<Series>,
    /// Vertical markers.
    pub markers: Vec<Marker>,
    /// Shaded x intervals under everything (e.g. gait phases).
    pub bands: Vec<Band>,
}

/// A shaded x interval with a label at the bottom of the plot area, e.g. a gait phase.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// Start [x-axis unit].
    pub x0: f64,
    /// End [x-axis unit].
    pub x1: f64,
    /// Short text inside the band's bottom.
    pub label: String,
    /// SVG fill colour (drawn at low opacity).
    pub color: String,
}

/// Escapes `&`, `<`, `>`, `"` and `'` for SVG/HTML text and attribute values.
pub fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\'' => s.push_str("&#39;"),
            _ => s.push(c),
        }
    }
    s
}

/// A pixel coordinate with two decimals; -0.00 printed as 0.00 so output does not depend on
/// the sign of a rounding residue.
/// Non-finite or far-off values (data outside a fallback range) are clamped to ±10⁶ px.
fn px(v: f64) -> String {
    let v = if v.is_nan() { 0.0 } else { v.clamp(-1e6, 1e6) };
    let r = (v * 100.0).round() / 100.0;
    if r == 0.0 { "0.00".into() } else { format!("{r:.2}") }
}

/// Round tick step (1, 2 or 5 × 10^k) for about `n` intervals over `span` (> 0).
fn tick_step(span: f64, n: f64) -> f64 {
    let raw = span / n;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let nice = if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// Axis range and ticks covering `[lo, hi]` (finite or not): widened to multiples of a round
/// step; a flat range is widened by ±1 (or ±10 % of its value); no data gives `0..1`.
pub fn axis(lo: f64, hi: f64) -> (f64, f64, Vec<f64>) {
    let (mut lo, mut hi) = if lo.is_finite() && hi.is_finite() && lo <= hi && (hi - lo).is_finite()
    {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    if hi - lo <= f64::EPSILON * hi.abs().max(lo.abs()).max(1e-300) {
        let d = if lo.abs() > 0.0 { 0.1 * lo.abs() } else { 1.0 };
        lo -= d;
        hi += d;
    }
    let step = tick_step(hi - lo, 5.0);
    let (a, b) = ((lo / step + 1e-9).floor() * step, (hi / step - 1e-9).ceil() * step);
    let n = ((b - a) / step).round() as usize;
    let ticks = (0..=n.min(1000)).map(|k| a + k as f64 * step).collect();
    (a, b, ticks)
}

/// Tick label with as many decimals as the step needs.
fn tick_label(v: f64, step: f64) -> String {
    let decimals = if step > 0.0 { (-step.log10().floor()).max(0.0) as usize } else { 0 };
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// Maps data coordinates to pixels for one plot.
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    /// x-axis range [x unit].
    pub x: (f64, f64),
    /// y-axis range [y unit].
    pub y: (f64, f64),
    /// Plot area: left, top, right, bottom [px].
    pub area: [f64; 4],
}

impl Frame {
    /// Pixel x of data `x`.
    pub fn px(&self, x: f64) -> f64 {
        self.area[0] + (x - self.x.0) / (self.x.1 - self.x.0) * (self.area[2] - self.area[0])
    }
    /// Pixel y of data `y` (SVG y grows downwards).
    pub fn py(&self, y: f64) -> f64 {
        self.area[3] - (y - self.y.0) / (self.y.1 - self.y.0) * (self.area[3] - self.area[1])
    }
}

/// Runs of consecutive indices where `ok(i)` holds.
fn runs(n: usize, ok: impl Fn(usize) -> bool) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for i in 0..n {
        match (ok(i), start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, n));
    }
    out
}

/// The frame (axis ranges and plot area) `plot` is drawn in, and the y ticks.
pub fn frame(plot: &Plot) -> (Frame, Vec<f64>, Vec<f64>) {
    let (mut xlo, mut xhi, mut ylo, mut yhi) =
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for s in &plot.series {
        for (i, (&x, &y)) in s.x.iter().zip(&s.y).enumerate() {
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            xlo = xlo.min(x);
            xhi = xhi.max(x);
            let d = s.sd.as_ref().and_then(|v| v.get(i)).copied().filter(|d| d.is_finite());
            let d = d.unwrap_or(0.0).abs();
            ylo = ylo.min(y - d);
            yhi = yhi.max(y + d);
        }
    }
    let (x0, x1, xt) = match plot.x_range {
        Some((a, b)) if a.is_finite() && b.is_finite() && a < b => {
            let step = tick_step(b - a, 5.0);
            let first = (a / step - 1e-9).ceil() * step;
            let n = ((b - first) / step + 1e-9).floor().max(0.0) as usize;
            (a, b, (0..=n.min(1000)).map(|k| first + k as f64 * step).collect())
        }
        _ => axis(xlo, xhi),
    };
    let (y0, y1, yt) = axis(ylo, yhi);
    let (w, h) = plot.size;
    let area = [
        MARGIN[0],
        MARGIN[2],
        (w - MARGIN[1]).max(MARGIN[0] + 1.0),
        (h - MARGIN[3]).max(MARGIN[2] + 1.0),
    ];
    (Frame { x: (x0, x1), y: (y0, y1), area }, xt, yt)
}

/// The plot as a standalone `<svg>` element (no XML prologue, so it can be inlined in HTML).
pub fn line_plot(plot: &Plot) -> String {
    let (f, xt, yt) = frame(plot);
    let (w, h) = plot.size;
    let [l, t, r, b] = f.area;
    let mut s = String::new();
    // `write!` to a String cannot fail; the results are ignored with `let _`.
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}" font-family="sans-serif" font-size="11">"#,
        px(w),
        px(h),
        px(w),
        px(h)
    );
    let _ = writeln!(s, "<title>{}</title>", escape(&plot.title));
    if plot.show_title {
        let _ = writeln!(
            s,
            r#"<text x="{}" y="13" font-size="13" font-weight="bold">{}</text>"#,
            px(l),
            escape(&plot.title)
        );
    }
    // grid and ticks
    let xstep = xt.windows(2).next().map_or(1.0, |w| w[1] - w[0]); // ok: windows(2) has 2
    let ystep = yt.windows(2).next().map_or(1.0, |w| w[1] - w[0]); // ok: windows(2) has 2
    for &v in &xt {
        let x = px(f.px(v));
        let _ = writeln!(
            s,
            r##"<line x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="#e0e0e0"/><text x="{x}" y="{}" text-anchor="middle">{}</text>"##,
            px(t),
            px(b),
            px(b + 14.0),
            escape(&tick_label(v, xstep))
        );
    }
    for &v in &yt {
        let y = px(f.py(v));
        let _ = writeln!(
            s,
            r##"<line x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="#e0e0e0"/><text x="{}" y="{}" text-anchor="end">{}</text>"##,
            px(l),
            px(r),
            px(l - 4.0),
            px(f.py(v) + 4.0),
            escape(&tick_label(v, ystep))
        );
    }
    // zero line, when inside the range
    if f.y.0 < 0.0 && f.y.1 > 0.0 {
        let y = px(f.py(0.0));
        let _ = writeln!(
            s,
            r##"<line x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="#888888"/>"##,
            px(l),
            px(r)
        );
    }
    let _ = writeln!(
        s,
        r##"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#444444"/>"##,
        px(l),
        px(t),
        px(r - l),
        px(b - t)
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        px(0.5 * (l + r)),
        px(h - 6.0),
        escape(&plot.x_label)
    );
    let _ = writeln!(
        s,
        r#"<text x="12" y="{}" text-anchor="middle" transform="rotate(-90 12 {})">{}</text>"#,
        px(0.5 * (t + b)),
        px(0.5 * (t + b)),
        escape(&plot.y_label)
    );
    // shaded intervals (e.g. gait phases), clipped to the x range
    for b0 in &plot.bands {
        let (x0, x1) = (b0.x0.max(f.x.0), b0.x1.min(f.x.1));
        if !(x0.is_finite() && x1.is_finite() && x1 > x0) {
            continue;
        }
        let _ = writeln!(
            s,
            r##"<rect x="{}" y="{}" width="{}" height="{}" fill="{}" fill-opacity="0.12" stroke="none"/><text x="{}" y="{}" font-size="8" fill="#555555" text-anchor="middle">{}</text>"##,
            px(f.px(x0)),
            px(t),
            px(f.px(x1) - f.px(x0)),
            px(b - t),
            escape(&b0.color),
            px(0.5 * (f.px(x0) + f.px(x1))),
            px(b - 3.0),
            escape(&b0.label)
        );
    }
    // bands, under every line
    for ser in &plot.series {
        let Some(sd) = &ser.sd else { continue };
        let v: Vec<(f64, f64, f64)> =
            ser.x.iter().zip(&ser.y).zip(sd).map(|((&x, &y), &d)| (x, y, d.abs())).collect();
        let ok = |i: usize| {
            v.get(i).is_some_and(|p| p.0.is_finite() && p.1.is_finite() && p.2.is_finite())
        };
        for (a, e) in runs(v.len(), ok) {
            let run = v.get(a..e).unwrap_or_default();
            let mut pts = Vec::with_capacity(2 * run.len());
            for (x, y, d) in run {
                pts.push(format!("{},{}", px(f.px(*x)), px(f.py(y + d))));
            }
            for (x, y, d) in run.iter().rev() {
                pts.push(format!("{},{}", px(f.px(*x)), px(f.py(y - d))));
            }
            let _ = writeln!(
                s,
                r#"<polygon points="{}" fill="{}" fill-opacity="0.2" stroke="none"/>"#,
                pts.join(" "),
                escape(&ser.color)
            );
        }
    }
    // lines: each run of finite samples is one subpath (`M` starts it), so a NaN is a gap
    for ser in &plot.series {
        let v: Vec<(f64, f64)> = ser.x.iter().copied().zip(ser.y.iter().copied()).collect();
        let ok = |i: usize| v.get(i).is_some_and(|p| p.0.is_finite() && p.1.is_finite());
        let mut d = String::new();
        for (a, e) in runs(v.len(), ok) {
            for (k, (x, y)) in v.get(a..e).unwrap_or_default().iter().enumerate() {
                let _ = write!(
                    d,
                    "{}{} {} ",
                    if k == 0 { "M" } else { "L" },
                    px(f.px(*x)),
                    px(f.py(*y))
                );
            }
        }
        if d.is_empty() {
            continue;
        }
        let _ = writeln!(
            s,
            r#"<path d="{}" fill="none" stroke="{}" stroke-width="1.6"{}/>"#,
            d.trim_end(),
            escape(&ser.color),
            if ser.dashed { r#" stroke-dasharray="5,3""# } else { "" }
        );
    }
    // vertical markers inside the x range
    // (labels stacked, so that two sides' foot offs a few % apart stay readable)
    for (k, m) in plot.markers.iter().enumerate() {
        if !(m.x.is_finite() && m.x >= f.x.0 && m.x <= f.x.1) {
            continue;
        }
        let x = px(f.px(m.x));
        let _ = writeln!(
            s,
            r#"<line x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="{}" stroke-dasharray="2,2"/><text x="{}" y="{}" fill="{}" font-size="9">{}</text>"#,
            px(t),
            px(b),
            escape(&m.color),
            px(f.px(m.x) + 2.0),
            px(t + 10.0 + 10.0 * (k % 8) as f64),
            escape(&m.color),
            escape(&m.label)
        );
    }
    // legend: second row of the top margin, right-aligned, one swatch and label per series (≈6 px per character)
    let mut x = r;
    for ser in plot.series.iter().rev() {
        let width = 6.0 * ser.label.chars().count() as f64 + 24.0;
        x -= width;
        let _ = writeln!(
            s,
            r#"<line x1="{}" y1="25" x2="{}" y2="25" stroke="{}" stroke-width="2"{}/><text x="{}" y="29">{}</text>"#,
            px(x),
            px(x + 14.0),
            escape(&ser.color),
            if ser.dashed { r#" stroke-dasharray="5,3""# } else { "" },
            px(x + 17.0),
            escape(&ser.label)
        );
    }
    if plot.series.iter().all(|ser| ser.y.iter().all(|v| !v.is_finite())) {
        let _ = writeln!(
            s,
            r##"<text x="{}" y="{}" text-anchor="middle" fill="#888888">no data</text>"##,
            px(0.5 * (l + r)),
            px(0.5 * (t + b))
        );
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
#[path = "tests/svg_unit.rs"]
mod tests;
