//! The classic gait report of an `exodyn analyze` output folder, from the files' texts: one
//! panel per joint variable (gait cycle % on x; left and right mean curves with ±1 SD bands;
//! optionally a normative mean ± SD band; vertical lines at each side's mean foot off), the
//! spatio-temporal table, the notes, and the provenance. It reads results and never recomputes
//! them: curves from `cycles.csv`, table, foot off (the stance phase [% cycle]) and notes from
//! `summary.json`.

use crate::Provenance;
use crate::html::{MeanSd, Page, Panel, TableRow, page};
use crate::svg::{Marker, Plot, Series, line_plot};

/// Why a report could not be made; names the file and line, and what to do.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A CSV line that cannot be read.
    #[error("{file} line {line}: {what}")]
    Csv {
        /// The file's name.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong and what to do.
        what: String,
    },
    /// `summary.json` is not the JSON `exodyn analyze` writes.
    #[error("{file}: {what}")]
    Summary {
        /// The file's name.
        file: String,
        /// What is wrong and what to do.
        what: String,
    },
}

/// Mean and SD curve of one variable, per percent of the gait cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// `Left`, `Right`, or empty for a normative curve.
    pub side: String,
    /// Variable name as in the file, e.g. `knee_flexion_l`.
    pub variable: String,
    /// Unit of `mean` and `sd`, e.g. `deg`, `N m/kg`, `W/kg`.
    pub unit: String,
    /// Gait cycle [%], ascending.
    pub percent: Vec<f64>,
    /// Mean [unit].
    pub mean: Vec<f64>,
    /// Standard deviation [unit].
    pub sd: Vec<f64>,
    /// Number of cycles averaged (column `n_cycles` of `cycles.csv`, its first row), if given.
    pub n_cycles: Option<usize>,
}

/// The panel a variable belongs to: its name without the side token (`l` or `r` between
/// underscores), so `knee_flexion_l` and `knee_flexion_r` share `knee_flexion`, and
/// `hip_l_power` and `hip_r_power` share `hip_power`.
pub fn panel_key(variable: &str) -> String {
    variable.split('_').filter(|t| *t != "l" && *t != "r").collect::<Vec<_>>().join("_")
}

fn field(v: &str, file: &str, line: usize, name: &str) -> Result<f64, ReportError> {
    v.trim().parse::<f64>().map_err(|_| ReportError::Csv {
        file: file.into(),
        line,
        what: format!("{name} {v:?} is not a number"),
    })
}

/// Reads a curves CSV: `cycles.csv` (`side,variable,unit,percent,mean,sd,n_cycles`) or a
/// normative file (`variable,percent,mean,sd`, no side and no unit; docs/report-format.md).
/// Columns are found by their header names; rows of one (side, variable) are one curve, in the
/// order of their first row. Percent must be within 0–100 and ascending inside a curve; SD not
/// negative.
pub fn read_curves(text: &str, file: &str) -> Result<Vec<Curve>, ReportError> {
    let err = |line: usize, what: String| ReportError::Csv { file: file.into(), line, what };
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(err(1, "empty file: expected a header `variable,percent,mean,sd`".into()));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |n: &str| names.iter().position(|h| *h == n);
    let (Some(iv), Some(ip), Some(im), Some(is)) =
        (col("variable"), col("percent"), col("mean"), col("sd"))
    else {
        return Err(err(
            1,
            format!("header {header:?} lacks one of the columns variable, percent, mean, sd"),
        ));
    };
    let (iside, iunit, icycles) = (col("side"), col("unit"), col("n_cycles"));
    let mut out: Vec<Curve> = Vec::new();
    for (k, l) in lines {
        let line = k + 1;
        let f: Vec<&str> = l.split(',').collect();
        if f.len() != names.len() {
            return Err(err(line, format!("{} fields, the header has {}", f.len(), names.len())));
        }
        let get = |i: Option<usize>| i.and_then(|i| f.get(i)).map_or("", |s| s.trim());
        let (side, variable, unit) = (get(iside), get(Some(iv)), get(iunit));
        if variable.is_empty() {
            return Err(err(line, "empty variable name".into()));
        }
        let p = field(get(Some(ip)), file, line, "percent")?;
        let m = field(get(Some(im)), file, line, "mean")?;
        let s = field(get(Some(is)), file, line, "sd")?;
        if !(0.0..=100.0).contains(&p) {
            return Err(err(line, format!("percent {p} outside 0-100 (% of the gait cycle)")));
        }
        if s.is_nan() || s < 0.0 {
            return Err(err(line, format!("sd {s} is negative")));
        }
        let i = match out.iter().position(|c| c.side == side && c.variable == variable) {
            Some(i) => i,
            None => {
                out.push(Curve {
                    side: side.into(),
                    variable: variable.into(),
                    unit: unit.into(),
                    percent: Vec::new(),
                    mean: Vec::new(),
                    sd: Vec::new(),
                    n_cycles: get(icycles).parse().ok(),
                });
                out.len() - 1
            }
        };
        let Some(curve) = out.get_mut(i) else { continue };
        if curve.percent.last().is_some_and(|q| *q >= p) {
            return Err(err(
                line,
                format!(
                    "percent {p} not after the previous row's of {variable}: sort the rows by percent"
                ),
            ));
        }
        curve.percent.push(p);
        curve.mean.push(m);
        curve.sd.push(s);
    }
    Ok(out)
}

/// Inputs of a gait report, as texts (the caller reads the files).
#[derive(Debug, Clone, Copy)]
pub struct GaitReportInputs<'a> {
    /// `cycles.csv`, or `None` when the analysis found no complete cycle.
    pub cycles_csv: Option<&'a str>,
    /// `summary.json`.
    pub summary_json: &'a str,
    /// Normative curves (`variable,percent,mean,sd`) and the file's name, when given.
    pub normative: Option<(&'a str, &'a str)>,
    /// Title line, e.g. the folder's name.
    pub title: &'a str,
    /// Provenance of the report itself (its inputs with SHA-256).
    pub provenance: &'a Provenance,
}

const LEFT: &str = "#d62728";
const RIGHT: &str = "#1f77b4";
const NORM: &str = "#7f7f7f";

/// The y-axis label of a unit: `angle [deg]`, `moment [N m/kg]`, `power [W/kg]`.
fn y_label(unit: &str) -> String {
    let what = match unit {
        "deg" | "rad" => "angle",
        u if u.starts_with("N m") => "moment",
        u if u.starts_with('W') => "power",
        _ => "value",
    };
    format!("{what} [{unit}]")
}

/// A table row being gathered: quantity, unit, (side, value) cells.
type Row = (String, String, Vec<(String, MeanSd)>);

/// The report page (HTML, self-contained) of an analyze output folder.
pub fn gait_report(inp: &GaitReportInputs) -> Result<String, ReportError> {
    let serr = |what: &str| ReportError::Summary { file: "summary.json".into(), what: what.into() };
    let summary: serde_json::Value =
        serde_json::from_str(inp.summary_json).map_err(|e| ReportError::Summary {
            file: "summary.json".into(),
            what: format!("not JSON ({e}); rerun `exodyn analyze` to write it"),
        })?;
    let st = summary
        .get("spatiotemporal")
        .and_then(|v| v.as_array())
        .ok_or_else(|| serr("no `spatiotemporal` array: is this an `exodyn analyze` folder?"))?;
    // table: one row per quantity, columns Left, Right, Both (those present)
    let mut columns: Vec<String> = Vec::new();
    let mut rows: Vec<Row> = Vec::new();
    let mut stance: Vec<(String, f64)> = Vec::new();
    for e in st {
        let s = |k: &str| e.get(k).and_then(|v| v.as_str()).unwrap_or("").to_string();
        let x = |k: &str| e.get(k).and_then(|v| v.as_f64()).unwrap_or(f64::NAN);
        let (q, unit, side) = (s("quantity"), s("unit"), s("side"));
        let cell = MeanSd {
            mean: x("mean"),
            sd: x("sd"),
            n: e.get("n").and_then(|v| v.as_u64()).unwrap_or(0) as usize,
        };
        if q == "stance" && side != "Both" {
            stance.push((side.clone(), cell.mean));
        }
        if !columns.contains(&side) {
            columns.push(side.clone());
        }
        match rows.iter_mut().find(|r| r.0 == q) {
            Some(r) => r.2.push((side, cell)),
            None => rows.push((q, unit, vec![(side, cell)])),
        }
    }
    let order = |c: &str| ["Left", "Right", "Both"].iter().position(|k| *k == c).unwrap_or(3);
    columns.sort_by_key(|c| order(c));
    let table = rows
        .into_iter()
        .map(|(quantity, unit, cells)| TableRow {
            quantity,
            unit,
            cells: columns
                .iter()
                .map(|c| cells.iter().find(|(s, _)| s == c).map(|(_, m)| *m))
                .collect(),
        })
        .collect();

    let mut notes: Vec<String> = summary
        .get("messages")
        .and_then(|v| v.as_array())
        .map(|a| a.iter().filter_map(|m| m.as_str().map(String::from)).collect())
        .unwrap_or_default();
    let curves = match inp.cycles_csv {
        Some(t) => read_curves(t, "cycles.csv")?,
        None => {
            notes.push("no cycles.csv (no complete gait cycle with all values): no curves".into());
            Vec::new()
        }
    };
    let normative = match inp.normative {
        Some((t, name)) => read_curves(t, name)?,
        None => Vec::new(),
    };
    let mut used_normative = vec![false; normative.len()];

    // panels: in the order of first appearance in cycles.csv
    let mut keys: Vec<String> = Vec::new();
    for c in &curves {
        let k = panel_key(&c.variable);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let mut panels = Vec::with_capacity(keys.len());
    for key in &keys {
        let mut series = Vec::new();
        let mut unit = String::new();
        for (i, n) in normative.iter().enumerate() {
            if n.variable == *key || panel_key(&n.variable) == *key {
                used_normative[i] = true;
                series.push(Series {
                    label: "normative".into(),
                    color: NORM.into(),
                    x: n.percent.clone(),
                    y: n.mean.clone(),
                    sd: Some(n.sd.clone()),
                    dashed: true,
                });
            }
        }
        let mut sides: Vec<&str> = Vec::new();
        for c in curves.iter().filter(|c| panel_key(&c.variable) == *key) {
            unit.clone_from(&c.unit);
            sides.push(&c.side);
            series.push(Series {
                label: match c.n_cycles {
                    Some(1) => format!("{} (1 cycle)", c.side),
                    Some(n) => format!("{} ({n} cycles)", c.side),
                    None => c.side.clone(),
                },
                color: if c.side == "Right" { RIGHT } else { LEFT }.into(),
                x: c.percent.clone(),
                y: c.mean.clone(),
                sd: Some(c.sd.clone()),
                dashed: false,
            });
        }
        let markers = stance
            .iter()
            .filter(|(side, _)| sides.contains(&side.as_str()))
            .map(|(side, p)| Marker {
                x: *p,
                label: format!("FO {}", side.chars().next().unwrap_or('?')),
                color: if side == "Right" { RIGHT } else { LEFT }.into(),
            })
            .collect();
        let plot = Plot {
            title: key.clone(),
            x_label: "gait cycle [%]".into(),
            y_label: y_label(&unit),
            size: (370.0, 240.0),
            x_range: Some((0.0, 100.0)),
            series,
            markers,
        };
        panels.push(Panel { title: format!("{key} [{unit}]"), svg: line_plot(&plot) });
    }
    for (n, used) in normative.iter().zip(&used_normative) {
        if !used && !notes.iter().any(|m| m.contains(&format!("`{}`", n.variable))) {
            notes.push(format!(
                "normative curve `{}` matches no variable of cycles.csv (names as in cycles.csv, without the side: e.g. knee_flexion)",
                n.variable
            ));
        }
    }

    let subject = summary.get("subject");
    let sub = |k: &str| subject.and_then(|s| s.get(k)).and_then(|v| v.as_f64());
    let analysis_prov: Provenance = summary
        .get("provenance")
        .and_then(|p| serde_json::from_value(p.clone()).ok())
        .unwrap_or_default();
    let trial = analysis_prov.inputs.first().map(|(p, _)| p.clone()).unwrap_or_default();
    let subtitle = format!(
        "trial {}; subject {} kg, {} m",
        if trial.is_empty() { "?" } else { &trial },
        sub("mass_kg").map_or("?".into(), |v| v.to_string()),
        sub("height_m").map_or("?".into(), |v| v.to_string()),
    );
    let p = Page {
        title: inp.title.to_string(),
        subtitle,
        columns,
        table,
        panels,
        notes,
        provenance: vec![
            ("analysis (summary.json)".into(), analysis_prov),
            ("this report".into(), inp.provenance.clone()),
        ],
    };
    Ok(page(&p))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::html::tests::well_formed;

    const CYCLES: &str = "side,variable,unit,percent,mean,sd,n_cycles\n\
Left,knee_flexion_l,deg,0,5.0,1.0,2\nLeft,knee_flexion_l,deg,50,40.0,2.0,2\nLeft,knee_flexion_l,deg,100,5.5,1.0,2\n\
Right,knee_flexion_r,deg,0,4.0,1.0,2\nRight,knee_flexion_r,deg,100,4.5,1.0,2\n\
Left,hip_l_power,W/kg,0,0.1,0.0,2\nLeft,hip_l_power,W/kg,100,0.2,0.0,2\n";

    const SUMMARY: &str = r#"{"subject":{"mass_kg":70.0,"height_m":1.75},
"spatiotemporal":[
 {"quantity":"cadence","unit":"steps/min","side":"Left","mean":101.989367,"sd":0.5,"n":2},
 {"quantity":"cadence","unit":"steps/min","side":"Both","mean":102.936,"sd":1.339,"n":2},
 {"quantity":"stance","unit":"% cycle","side":"Left","mean":61.5,"sd":0.0,"n":1}],
"messages":["a note"],"provenance":{"exodyn_version":"0.1.0","command_line":"exodyn analyze walk.c3d",
"inputs":[["walk.c3d","abc"]],"units":[],"settings":[],"conventions":[]}}"#;

    fn inputs<'a>(
        cycles: Option<&'a str>,
        norm: Option<(&'a str, &'a str)>,
        prov: &'a Provenance,
    ) -> GaitReportInputs<'a> {
        GaitReportInputs {
            cycles_csv: cycles,
            summary_json: SUMMARY,
            normative: norm,
            title: "walk",
            provenance: prov,
        }
    }

    #[test]
    fn panels_pair_the_sides_and_the_table_has_the_summary() {
        let prov = Provenance::default();
        let html = gait_report(&inputs(Some(CYCLES), None, &prov)).unwrap();
        well_formed(&html).unwrap();
        assert_eq!(html.matches("<svg").count(), 2);
        assert!(
            html.contains("<h3>knee_flexion [deg]</h3>")
                && html.contains("<h3>hip_power [W/kg]</h3>")
        );
        assert!(html.contains("101.989 ± 0.500 (2)") && html.contains("102.936 ± 1.339 (2)"));
        // table columns in the order Left, Right, Both; Right has no cadence
        assert!(html.contains("<th>Left (mean ± SD, n)</th><th>Both (mean ± SD, n)</th>"));
        assert!(html.contains("FO L") && html.contains("a note") && html.contains("walk.c3d"));
        // the legend says how many cycles each mean is over; no right foot off in the summary
        assert!(html.contains(">Left (2 cycles)</text>") && !html.contains("FO R"));
        assert!(html.contains("trial walk.c3d; subject 70 kg, 1.75 m"));
    }

    #[test]
    fn normative_band_joins_its_panel_and_unknown_names_are_noted() {
        let prov = Provenance::default();
        let norm =
            "variable,percent,mean,sd\nknee_flexion,0,3,2\nknee_flexion,100,3,2\nelbow,0,1,1\n";
        let html = gait_report(&inputs(Some(CYCLES), Some((norm, "norm.csv")), &prov)).unwrap();
        well_formed(&html).unwrap();
        assert_eq!(html.matches(">normative</text>").count(), 1);
        assert!(html.contains("normative curve `elbow` matches no variable"));
    }

    #[test]
    fn bad_normative_lines_are_named() {
        let prov = Provenance::default();
        let cases = [
            ("variable,percent,mean,sd\nknee_flexion,0,abc,1\n", "norm.csv line 2: mean \"abc\""),
            ("variable,percent,mean\n", "lacks one of the columns"),
            ("variable,percent,mean,sd\nk,0,1,1\nk,0,1,1\n", "line 3: percent 0 not after"),
            ("variable,percent,mean,sd\nk,120,1,1\n", "line 2: percent 120 outside"),
            ("variable,percent,mean,sd\nk,1,1,-1\n", "line 2: sd -1 is negative"),
            ("variable,percent,mean,sd\nk,1,1\n", "line 2: 3 fields"),
        ];
        for (text, want) in cases {
            let e =
                gait_report(&inputs(Some(CYCLES), Some((text, "norm.csv")), &prov)).unwrap_err();
            assert!(e.to_string().contains(want), "{e} lacks {want}");
        }
    }

    #[test]
    fn no_cycles_still_gives_the_table_and_a_note() {
        let prov = Provenance::default();
        let html = gait_report(&inputs(None, None, &prov)).unwrap();
        well_formed(&html).unwrap();
        assert!(html.contains("No per-cycle curves.") && html.contains("no cycles.csv"));
        assert!(html.contains("101.989"));
        assert!(
            gait_report(&GaitReportInputs { summary_json: "{", ..inputs(None, None, &prov) })
                .is_err()
        );
    }

    #[test]
    fn truncated_inputs_are_errors_or_pages_never_panics() {
        let prov = Provenance::default();
        let norm = "variable,percent,mean,sd\nknee_flexion,0,3,2\nknee_flexion,100,3,2\n";
        for cut in (0..CYCLES.len()).filter(|&k| CYCLES.is_char_boundary(k)) {
            let _ = gait_report(&inputs(Some(&CYCLES[..cut]), Some((norm, "n.csv")), &prov));
        }
        for cut in (0..SUMMARY.len()).filter(|&k| SUMMARY.is_char_boundary(k)) {
            let inp = GaitReportInputs {
                summary_json: &SUMMARY[..cut],
                ..inputs(Some(CYCLES), None, &prov)
            };
            if let Ok(html) = gait_report(&inp) {
                well_formed(&html).unwrap();
            }
        }
        // a summary of the wrong shape is an error naming the file
        let e =
            gait_report(&GaitReportInputs { summary_json: "[1,2]", ..inputs(None, None, &prov) });
        assert!(e.unwrap_err().to_string().starts_with("summary.json: no `spatiotemporal`"));
    }

    #[test]
    fn panel_key_drops_the_side() {
        assert_eq!(panel_key("knee_flexion_l"), "knee_flexion");
        assert_eq!(panel_key("ankle_dorsiflexion_r_moment"), "ankle_dorsiflexion_moment");
        assert_eq!(panel_key("hip_l_power"), "hip_power");
    }
}
