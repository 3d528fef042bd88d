//! A self-contained HTML report page: inline CSS, inline SVG panels, no scripts, no network
//! access. Title, a subject/trial line, a table of spatio-temporal parameters (mean ± SD per
//! side, with units), a grid of plot panels, notes, and the provenance of every step.

use std::fmt::Write;

use crate::Provenance;
use crate::svg::escape;

/// Mean, standard deviation and count of one parameter on one side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanSd {
    /// Mean [the row's unit].
    pub mean: f64,
    /// Sample standard deviation [the row's unit].
    pub sd: f64,
    /// Number of values (strides or steps).
    pub n: usize,
}

/// One row of the spatio-temporal table.
#[derive(Debug, Clone, PartialEq)]
pub struct TableRow {
    /// Parameter name, e.g. `cadence`.
    pub quantity: String,
    /// Its unit, e.g. `steps/min`.
    pub unit: String,
    /// One cell per column of [`Page::columns`]; `None` prints as a dash.
    pub cells: Vec<Option<MeanSd>>,
}

/// One plot panel: its heading and an `<svg>` element (from [`crate::svg::line_plot`]),
/// inlined as given.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Heading above the plot.
    pub title: String,
    /// The SVG element, trusted markup (not escaped).
    pub svg: String,
}

/// Everything on the page.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Page {
    /// Page title (`<title>` and the top heading).
    pub title: String,
    /// The subject/trial line under the title.
    pub subtitle: String,
    /// Column headings of the spatio-temporal table after the parameter and unit columns,
    /// e.g. `Left`, `Right`, `Both`.
    pub columns: Vec<String>,
    /// Rows of the spatio-temporal table.
    pub table: Vec<TableRow>,
    /// Plot panels, in grid order.
    pub panels: Vec<Panel>,
    /// Notes: what could not be done, warnings.
    pub notes: Vec<String>,
    /// Provenance blocks as (heading, provenance), e.g. the analysis and the report itself.
    pub provenance: Vec<(String, Provenance)>,
}

const CSS: &str = "body{font-family:sans-serif;margin:1.5em;color:#222}\
h1{font-size:1.5em;margin-bottom:0.2em}h2{font-size:1.15em;margin-top:1.5em}\
.subtitle{color:#555}table{border-collapse:collapse;font-size:0.9em}\
td,th{border:1px solid #ccc;padding:2px 8px}td.num{text-align:right;font-variant-numeric:tabular-nums}\
.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(380px,1fr));gap:8px}\
.panel{border:1px solid #ddd;padding:4px}.panel h3{font-size:0.95em;margin:2px 0}\
code{font-size:0.85em;word-break:break-all}";

/// A number with 3 significant decimals for the table (NaN and infinities as a dash).
fn num(v: f64) -> String {
    if v.is_finite() { format!("{v:.3}") } else { "–".into() }
}

/// The page as a complete HTML5 document.
pub fn page(p: &Page) -> String {
    let mut s = String::new();
    // `write!` to a String cannot fail; the results are ignored with `let _`.
    let _ = writeln!(s, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">");
    let _ =
        writeln!(s, "<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>", escape(&p.title));
    let _ = writeln!(s, "<h1>{}</h1>", escape(&p.title));
    let _ = writeln!(s, "<p class=\"subtitle\">{}</p>", escape(&p.subtitle));

    let _ = writeln!(s, "<h2>Spatio-temporal parameters</h2>");
    if p.table.is_empty() {
        let _ = writeln!(s, "<p>No spatio-temporal parameters.</p>");
    } else {
        let _ = write!(s, "<table>\n<tr><th>parameter</th><th>unit</th>");
        for c in &p.columns {
            let _ = write!(s, "<th>{} (mean ± SD, n)</th>", escape(c));
        }
        let _ = writeln!(s, "</tr>");
        for r in &p.table {
            let _ = write!(s, "<tr><td>{}</td><td>{}</td>", escape(&r.quantity), escape(&r.unit));
            for k in 0..p.columns.len() {
                match r.cells.get(k).copied().flatten() {
                    Some(c) => {
                        let _ = write!(
                            s,
                            "<td class=\"num\">{} ± {} ({})</td>",
                            num(c.mean),
                            num(c.sd),
                            c.n
                        );
                    }
                    None => s.push_str("<td class=\"num\">–</td>"),
                }
            }
            let _ = writeln!(s, "</tr>");
        }
        let _ = writeln!(s, "</table>");
    }

    let _ = writeln!(s, "<h2>Gait cycle curves</h2>");
    if p.panels.is_empty() {
        let _ = writeln!(s, "<p>No per-cycle curves.</p>");
    } else {
        let _ = writeln!(s, "<div class=\"grid\">");
        for panel in &p.panels {
            let _ = writeln!(
                s,
                "<div class=\"panel\">\n<h3>{}</h3>\n{}</div>",
                escape(&panel.title),
                panel.svg
            );
        }
        let _ = writeln!(s, "</div>");
    }

    if !p.notes.is_empty() {
        let _ = writeln!(s, "<h2>Notes</h2>\n<ul>");
        for n in &p.notes {
            let _ = writeln!(s, "<li>{}</li>", escape(n));
        }
        let _ = writeln!(s, "</ul>");
    }

    let _ = writeln!(s, "<h2>Provenance</h2>");
    for (heading, pr) in &p.provenance {
        let _ = writeln!(s, "<h3>{}</h3>\n<table>", escape(heading));
        let row = |s: &mut String, k: &str, v: &str| {
            let _ =
                writeln!(s, "<tr><th>{}</th><td><code>{}</code></td></tr>", escape(k), escape(v));
        };
        row(&mut s, "exodyn version", &pr.exodyn_version);
        row(&mut s, "command line", &pr.command_line);
        for (path, sha) in &pr.inputs {
            row(&mut s, "input", &format!("{path} (SHA-256 {sha})"));
        }
        for (q, u) in &pr.units {
            row(&mut s, &format!("unit: {q}"), u);
        }
        for (k, v) in &pr.settings {
            row(&mut s, &format!("setting: {k}"), v);
        }
        for c in &pr.conventions {
            row(&mut s, "convention", c);
        }
        let _ = writeln!(s, "</table>");
    }
    let _ = writeln!(s, "</body>\n</html>");
    s
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Checks that every opened element is closed in order (void elements excepted), that no
    /// `<` or `&` is left raw in text, and that there is no `<script`. Returns the element
    /// names in document order.
    pub(crate) fn well_formed(html: &str) -> Result<Vec<String>, String> {
        const VOID: &[&str] = &["meta", "br", "hr", "img", "input", "link"];
        let mut stack: Vec<String> = Vec::new();
        let mut names = Vec::new();
        let mut rest = html;
        if html.to_ascii_lowercase().contains("<script") {
            return Err("script element".into());
        }
        while let Some(i) = rest.find(['<', '&']) {
            let tail = &rest[i..];
            if tail.starts_with('&') {
                let end = tail.find(';').ok_or("raw &")?;
                let ent = &tail[1..end];
                let ok = matches!(ent, "amp" | "lt" | "gt" | "quot" | "#39")
                    || (ent.starts_with('#') && ent[1..].chars().all(|c| c.is_ascii_digit()));
                if !ok {
                    return Err(format!("raw & near {:?}", &tail[..tail.len().min(20)]));
                }
                rest = &tail[end + 1..];
                continue;
            }
            let end = tail.find('>').ok_or("unclosed <")?;
            let tag = &tail[1..end];
            rest = &tail[end + 1..];
            if tag.starts_with('!') {
                continue;
            }
            if tag.contains('<') {
                return Err(format!("raw < inside {tag:?}"));
            }
            if let Some(name) = tag.strip_prefix('/') {
                let open = stack.pop().ok_or(format!("</{name}> closes nothing"))?;
                if open != name.trim() {
                    return Err(format!("<{open}> closed by </{name}>"));
                }
                continue;
            }
            let name: String =
                tag.chars().take_while(|c| c.is_ascii_alphanumeric()).collect::<String>();
            if name.is_empty() {
                return Err(format!("bad tag {tag:?}"));
            }
            names.push(name.clone());
            if !(tag.ends_with('/') || VOID.contains(&name.as_str())) {
                stack.push(name);
            }
        }
        if let Some(open) = stack.pop() {
            return Err(format!("<{open}> never closed"));
        }
        Ok(names)
    }

    fn sample() -> Page {
        let svg = crate::svg::line_plot(&crate::svg::Plot {
            title: "knee_flexion".into(),
            x_label: "gait cycle [%]".into(),
            y_label: "deg".into(),
            size: (370.0, 240.0),
            x_range: Some((0.0, 100.0)),
            series: vec![crate::svg::Series {
                label: "Left".into(),
                color: "#d62728".into(),
                x: vec![0.0, 100.0],
                y: vec![5.0, 60.0],
                sd: Some(vec![1.0, 2.0]),
                dashed: false,
            }],
            markers: Vec::new(),
        });
        Page {
            title: "Gait report <walk1>".into(),
            subtitle: "subject 70 kg & 1.75 m".into(),
            columns: vec!["Left".into(), "Right".into()],
            table: vec![TableRow {
                quantity: "cadence".into(),
                unit: "steps/min".into(),
                cells: vec![Some(MeanSd { mean: 101.989367, sd: 0.0, n: 1 }), None],
            }],
            panels: vec![
                Panel { title: "knee_flexion".into(), svg: svg.clone() },
                Panel { title: "hip_flexion".into(), svg },
            ],
            notes: vec!["no plates: kinematics only".into()],
            provenance: vec![(
                "analysis".into(),
                Provenance::for_this_run().setting("lowpass", "6 Hz").convention("a < b"),
            )],
        }
    }

    #[test]
    fn page_has_panels_table_values_and_is_well_formed() {
        let html = page(&sample());
        let names = well_formed(&html).unwrap();
        assert_eq!(names.iter().filter(|n| *n == "svg").count(), 2);
        assert!(html.contains("<h3>knee_flexion</h3>") && html.contains("<h3>hip_flexion</h3>"));
        assert!(html.contains("101.989 ± 0.000 (1)"));
        assert!(html.contains("<td>cadence</td><td>steps/min</td>"));
        assert!(html.contains("Gait report &lt;walk1&gt;") && html.contains("70 kg &amp; 1.75 m"));
        assert!(html.contains("a &lt; b") && html.contains("no plates: kinematics only"));
        assert!(!html.contains("http://") || html.matches("http://").count() == 2); // SVG xmlns only
        assert!(!html.contains("https://") && !html.contains("<link"));
    }

    #[test]
    fn checker_rejects_broken_markup() {
        assert!(well_formed("<div><p>x</div>").is_err());
        assert!(well_formed("<div>a < b</div>").is_err());
        assert!(well_formed("<div>a & b</div>").is_err());
        assert!(well_formed("<div>").is_err());
        assert!(well_formed("<div><br><p>x</p></div>").is_ok());
    }

    #[test]
    fn empty_page_is_well_formed() {
        let html = page(&Page::default());
        well_formed(&html).unwrap();
        assert!(html.contains("No per-cycle curves."));
    }
}
