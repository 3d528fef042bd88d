//! The study report (`study/report.html`, through `exodyn_report::html`): the spatio-temporal
//! group means per condition (mean ± SD over trials), one panel per side's variable with each
//! condition's mean ± SD curve over all its cycles, the failed trials and those without a
//! complete cycle as notes, provenance.

use exodyn_report::Provenance;
use exodyn_report::html::{MeanSd, Page, Panel, TableRow, page};
use exodyn_report::svg::{Plot, Series, line_plot};

use crate::group::{GroupCurve, GroupParameter};
use crate::manifest::Study;
use crate::table::TrialError;

const COLORS: [&str; 6] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"];

/// The report page as HTML.
pub fn study_report(
    study: &Study,
    curves: &[GroupCurve],
    params: &[GroupParameter],
    failed: &[TrialError],
    without_cycles: &[String],
    n_trials: usize,
    prov: &Provenance,
) -> String {
    let mut conditions: Vec<String> = Vec::new();
    for g in study.trials.iter() {
        if !conditions.contains(&g.condition) {
            conditions.push(g.condition.clone());
        }
    }
    let mut table: Vec<TableRow> = Vec::new();
    for p in params.iter().filter(|p| p.subject == "*") {
        let label = format!("{} ({})", p.quantity, p.side);
        let k = conditions.iter().position(|c| *c == p.condition).unwrap_or(0);
        let row = match table.iter_mut().position(|r| r.quantity == label) {
            Some(i) => &mut table[i],
            None => {
                table.push(TableRow {
                    quantity: label,
                    unit: p.unit.clone(),
                    cells: vec![None; conditions.len()],
                });
                let last = table.len() - 1;
                &mut table[last]
            }
        };
        row.cells[k] = Some(MeanSd { mean: p.mean, sd: p.sd, n: p.n_trials });
    }
    let mut panels = Vec::new();
    let mut keys: Vec<(String, String, String)> = Vec::new();
    for c in curves.iter().filter(|c| c.subject == "*") {
        let key = (c.side.clone(), c.variable.clone(), c.unit.clone());
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    let x: Vec<f64> = (0..101).map(f64::from).collect();
    for (side, variable, unit) in &keys {
        let series = curves
            .iter()
            .filter(|c| c.subject == "*" && &c.side == side && &c.variable == variable)
            .map(|c| {
                let k = conditions.iter().position(|x| *x == c.condition).unwrap_or(0);
                Series {
                    label: format!(
                        "{} (n = {} cycles, {} trials)",
                        c.condition, c.n_cycles, c.n_trials
                    ),
                    color: COLORS[k % COLORS.len()].into(),
                    x: x.clone(),
                    y: c.mean.clone(),
                    sd: Some(c.sd.clone()),
                    dashed: false,
                }
            })
            .collect();
        let plot = Plot {
            title: format!("{variable} ({side})"),
            // the page heads the panel with its title
            show_title: false,
            x_label: "gait cycle [%]".into(),
            y_label: format!("[{unit}]"),
            size: (380.0, 240.0),
            x_range: Some((0.0, 100.0)),
            series,
            markers: Vec::new(),
            bands: Vec::new(),
        };
        panels.push(Panel { title: format!("{variable} ({side}), {unit}"), svg: line_plot(&plot) });
    }
    let mut notes: Vec<String> =
        failed.iter().map(|e| format!("trial {} ({}) failed: {}", e.id, e.file, e.error)).collect();
    if !without_cycles.is_empty() {
        notes.push(format!(
            "{} trials analysed without a complete gait cycle (no curves from them): {}",
            without_cycles.len(),
            without_cycles.join(", ")
        ));
    }
    page(&Page {
        title: format!("Study {}", study.name),
        subtitle: format!(
            "{n_trials} trials ({} failed), {} subjects, conditions: {}; mean ± SD over every cycle of a condition's trials",
            failed.len(),
            study.subjects.len(),
            conditions.join(", ")
        ),
        columns: conditions,
        table,
        panels,
        sections: Vec::new(),
        notes,
        provenance: vec![("study".into(), prov.clone())],
    })
}
