//! Unit tests of `html.rs` (private items).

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
        show_title: true,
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
        bands: Vec::new(),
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
        sections: Vec::new(),
    }
}

#[test]
fn page_has_panels_table_values_and_is_well_formed() {
    let html = page(&sample());
    let names = well_formed(&html).unwrap();
    assert_eq!(names.iter().filter(|n| *n == "svg").count(), 2);
    assert!(html.contains("<h3>knee_flexion</h3>") && html.contains("<h3>hip_flexion</h3>"));
    assert!(html.contains("102.0 ± 0.0 (1)"));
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
