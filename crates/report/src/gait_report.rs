//! The classic gait report of an `exodyn analyze` output folder, from the files' texts: one
//! panel per joint variable (gait cycle % on x; left and right mean curves with ±1 SD bands;
//! optionally a normative mean ± SD band; vertical lines at each side's mean foot off), the
//! spatio-temporal table, the notes, and the provenance. It reads results and never recomputes
//! them: curves from `cycles.csv`, table, foot off (the stance phase [% cycle]) and notes from
//! `summary.json`.

use crate::Provenance;
use crate::html::{MeanSd, Page, Panel, TableRow, page};
use crate::svg::{Band, Marker, Plot, Series, line_plot};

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

    // Perry's phases of summary.json (mean boundaries; the right side's when both are there)
    // shaded in every panel
    let phases: Vec<(String, String, f64, f64)> = summary
        .get("phases")
        .and_then(|v| v.as_array())
        .map(|a| {
            a.iter()
                .filter_map(|p| {
                    Some((
                        p.get("side")?.as_str()?.to_string(),
                        p.get("phase")?.as_str()?.to_string(),
                        p.get("start_pct")?.as_f64()?,
                        p.get("end_pct")?.as_f64()?,
                    ))
                })
                .collect()
        })
        .unwrap_or_default();
    let phase_side = if phases.iter().any(|p| p.0 == "Right") { "Right" } else { "Left" };
    let bands: Vec<Band> = phases
        .iter()
        .filter(|p| p.0 == phase_side && p.3 > p.2)
        .enumerate()
        .map(|(k, p)| Band {
            x0: p.2,
            x1: p.3,
            label: phase_abbreviation(&p.1).to_string(),
            color: if k % 2 == 0 { "#9e9e9e" } else { "#e0e0e0" }.into(),
        })
        .collect();
    if !bands.is_empty() {
        notes.push(format!(
            "shaded: Perry's gait phases of the {} side, mean boundaries (LR loading response, MSt mid stance, TSt terminal stance, PSw pre-swing, ISw initial swing, MSw mid swing, TSw terminal swing)",
            phase_side.to_lowercase()
        ));
    }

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
            bands: bands.clone(),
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
#[path = "tests/gait_report_unit.rs"]
mod tests;

/// Perry's abbreviation of a phase name of summary.json.
fn phase_abbreviation(phase: &str) -> &str {
    match phase {
        "initial_contact" => "IC",
        "loading_response" => "LR",
        "mid_stance" => "MSt",
        "terminal_stance" => "TSt",
        "pre_swing" => "PSw",
        "initial_swing" => "ISw",
        "mid_swing" => "MSw",
        "terminal_swing" => "TSw",
        other => other,
    }
}
