//! The static total muscular effort TME = Σ τᵢ² of a (coupled) model (`exodyn effort tme`)
//! and seed 001's 2ᵏ response-surface study of it over the swing phase (`exodyn effort
//! study`; docs/theory/coupling.md).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use exodyn_device::effort::{Factor, LinearFit, StaticEffort, fit_linear, full_factorial};
use exodyn_dynamics::CoupledModel;
use exodyn_model::{JointModel, Model};
use exodyn_report::Provenance;

use crate::UsageError;

/// Unit of the angles of a study's options (factor levels, fixed values).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AngleUnit {
    /// Degrees (coefficients per degree).
    Deg,
    /// Radians (coefficients per radian).
    Rad,
}

/// TME over a states file.
pub struct Tme {
    /// CSV: time [s], tme [N² m²], tau:<independent DOF> [N m or N].
    pub csv: String,
    /// Provenance of the CSV.
    pub provenance: Provenance,
    /// The independent DOFs.
    pub independent: Vec<String>,
    /// Rows computed.
    pub rows: usize,
    /// Peak TME [N² m²] and its time [s].
    pub peak: (f64, f64),
}

/// Options of `exodyn effort study` (angles in `angle_unit`, lengths m, times s).
#[derive(Debug, Clone)]
pub struct StudyOptions {
    /// Factors, each `NAME=LO:HI` or `NAME=+-W`.
    pub factors: Vec<String>,
    /// Instants of swing [% of the swing phase].
    pub instants: Vec<f64>,
    /// Trial states: the other coordinates at each instant come from it.
    pub trial: Option<PathBuf>,
    /// The swing phase in the trial's time, `T0:T1` [s].
    pub swing: Option<String>,
    /// A gait.json giving the swing phase instead (cycle `cycle` of side `side`).
    pub gait: Option<PathBuf>,
    /// With `gait`: the swinging side, `l` or `r`.
    pub side: String,
    /// With `gait`: the cycle of that side, 1-based.
    pub cycle: usize,
    /// Values of coordinates not taken from a trial, `NAME=VALUE`.
    pub fixed: Vec<String>,
    /// Quantities held while the factors vary (empty: the preset's default; `none`: nothing).
    pub hold: Vec<String>,
    /// Unit of the angles in `factors` and `fixed`, and of the natural-unit coefficients.
    pub angle_unit: AngleUnit,
    /// Rotational coordinates of a CSV trial are in degrees.
    pub degrees: bool,
}

/// A study's tables.
pub struct Study {
    /// coefficients.csv: per instant the regression's terms (natural and coded units).
    pub coefficients_csv: String,
    /// design.csv: every run of every instant, levels and TME [N² m²].
    pub design_csv: String,
    /// Provenance of both.
    pub provenance: Provenance,
    /// One equation per instant, as seed 001 writes them (lines of text).
    pub summary: String,
    /// Number of factors.
    pub k: usize,
    /// Runs per instant (2^k).
    pub runs: usize,
    /// The quantities held.
    pub held: Vec<String>,
}

/// A linear quantity a preset defines: `(name, terms Σ c_k q_k, coordinate adjusted to hold it)`.
pub type Alias = (String, Vec<(String, f64)>, String);

/// A model with its couplings resolved, and the named linear quantities it defines (the
/// ARGO's θ6).
pub struct Coupled {
    /// The model.
    pub model: Model,
    /// Its couplings resolved.
    pub coupled: CoupledModel,
    /// The named linear quantities it defines.
    pub aliases: Vec<Alias>,
    /// How it was given (a file or `sample:<name>`).
    pub name: String,
}

impl Coupled {
    /// `model` with its `couplings` resolved; `name` (a file or `sample:<name>`) gives the
    /// preset's quantities (θ6 of `sample:argo`).
    pub fn new(
        model: Model,
        couplings: &[exodyn_model::CouplingSpec],
        name: &str,
    ) -> anyhow::Result<Coupled> {
        let coupled =
            CoupledModel::new(&model, couplings).with_context(|| format!("model {name}"))?;
        let aliases = match name.strip_prefix("sample:") {
            // θ6 held by moving the pelvis on the stance leg (Eq. 1 then sets the swing hip)
            Some("argo") => vec![(
                "theta6".to_string(),
                exodyn_model::argo::theta6_terms(),
                "theta_p".to_string(),
            )],
            _ => Vec::new(),
        };
        Ok(Coupled { model, coupled, aliases, name: name.to_string() })
    }
}

/// Whether coordinate `qi` of `model` is an angle (converted by inDegrees / --degrees).
pub fn is_rotational(model: &Model, qi: usize) -> bool {
    let Some(j) = model.joints().iter().find(|j| qi >= j.q_offset && qi < j.q_offset + j.nq) else {
        return false;
    };
    let k = qi - j.q_offset;
    match &j.model {
        JointModel::Revolute { .. } => true,
        JointModel::Prismatic { .. } => false,
        JointModel::Planar => k == 2,
        JointModel::Custom(c) => c.rotations.iter().any(|r| r.coordinate == Some(k)),
        JointModel::Spherical | JointModel::Free | JointModel::Fixed => false,
    }
}

/// States of a model read from a table: one full q per row (SI), missing coordinates at the
/// model's neutral value.
pub struct StateRows {
    /// Time of each row [s].
    pub time: Vec<f64>,
    /// Coordinates of each row (rad, m).
    pub q: Vec<Vec<f64>>,
    /// The file.
    pub path: PathBuf,
}

/// Reads a states file: STO/MOT (angles in degrees when its header says `inDegrees=yes`) or
/// CSV (rad unless `degrees_flag`), columns `q:<coordinate>` or `<coordinate>`.
pub fn read_states(path: &Path, model: &Model, degrees_flag: bool) -> anyhow::Result<StateRows> {
    let table = exodyn_mocap::read_table(path)?;
    if table.time.is_empty() {
        bail!("{}: the file has no data rows", path.display());
    }
    let degrees = table.in_degrees || degrees_flag;
    let mut cols = Vec::new();
    for (qi, name) in model.q_names().iter().enumerate() {
        let c = table.column_index(&format!("q:{name}")).or_else(|| table.column_index(name));
        if let Some(c) = c {
            cols.push((qi, c));
        }
    }
    if cols.is_empty() {
        bail!(
            "{}: no column names a coordinate of the model (expected `q:<coordinate>` or `<coordinate>` with coordinates {}; columns: {})",
            path.display(),
            model.q_names().join(", "),
            table.columns.join(", ")
        );
    }
    let nc = table.columns.len();
    let mut q = Vec::with_capacity(table.time.len());
    for r in 0..table.time.len() {
        let mut row = model.neutral_q();
        for &(qi, c) in &cols {
            let x = table.data[r * nc + c];
            if !x.is_finite() {
                bail!(
                    "{}: data row {} (time {} s), column `{}`: not a finite number (fill the gap or drop the row)",
                    path.display(),
                    r + 1,
                    table.time[r],
                    table.columns[c]
                );
            }
            row[qi] = if degrees && is_rotational(model, qi) { x.to_radians() } else { x };
        }
        q.push(row);
    }
    Ok(StateRows { time: table.time.clone(), q, path: path.to_path_buf() })
}

/// The provenance of this run with `inputs` added.
pub fn provenance(inputs: &[&Path]) -> anyhow::Result<Provenance> {
    let mut p = Provenance::for_this_run();
    for i in inputs {
        p.add_input(i).with_context(|| format!("{}: cannot read", i.display()))?;
    }
    Ok(p)
}

/// TME and the independent static torques at every row of `input`.
pub fn tme(c: &Coupled, input: &Path, degrees: bool) -> anyhow::Result<Tme> {
    let rows = read_states(input, &c.model, degrees)?;
    let indep: Vec<String> =
        c.coupled.independent_dofs().iter().map(|&d| c.model.dof_names()[d].clone()).collect();
    let mut e = StaticEffort::new(&c.model, c.coupled.clone());
    let mut out = String::from("time,tme");
    for n in &indep {
        let _ = write!(out, ",tau:{n}");
    }
    out.push('\n');
    let (mut peak, mut at) = (f64::NEG_INFINITY, 0.0);
    for (t, q) in rows.time.iter().zip(&rows.q) {
        let v = e.tme(&c.model, q)?;
        if v > peak {
            (peak, at) = (v, *t);
        }
        let _ = write!(out, "{t},{v}");
        for x in e.torques() {
            let _ = write!(out, ",{x}");
        }
        out.push('\n');
    }
    let prov = provenance(&[input])?
        .setting("model", &c.name)
        .setting("couplings", c.coupled.names().join(", "))
        .unit("tme", "N^2 m^2")
        .unit("tau", "N m (rotational), N (translational)")
        .convention("static conditions: v = a = 0, tau = G^T g(q) over the independent coordinates (seed 001 Eq. 2)");
    Ok(Tme {
        csv: out,
        provenance: prov,
        independent: indep,
        rows: rows.time.len(),
        peak: (peak, at),
    })
}

/// A parsed `--factors` entry.
pub enum Level {
    /// Absolute levels LO, HI.
    Absolute(f64, f64),
    /// The trial's value ± W.
    AroundTrial(f64),
}

/// Parses `NAME=LO:HI` or `NAME=+-W`.
pub fn parse_factor(text: &str) -> anyhow::Result<(String, Level)> {
    let usage = || {
        UsageError(format!(
            "--factors `{text}`: expected NAME=LO:HI or NAME=+-W (e.g. theta3=-5:10)"
        ))
    };
    let (name, spec) = text.split_once('=').ok_or_else(usage)?;
    let num = |s: &str| s.trim().parse::<f64>().ok().filter(|x| x.is_finite());
    let level = if let Some(w) = spec.strip_prefix("+-").or_else(|| spec.strip_prefix('±')) {
        let w = num(w).filter(|w| *w > 0.0).ok_or_else(usage)?;
        Level::AroundTrial(w)
    } else {
        let (lo, hi) = spec.split_once(':').ok_or_else(usage)?;
        let (lo, hi) = (num(lo).ok_or_else(usage)?, num(hi).ok_or_else(usage)?);
        if lo >= hi {
            return Err(UsageError(format!("--factors `{text}`: LO must be below HI")).into());
        }
        Level::Absolute(lo, hi)
    };
    Ok((name.trim().to_string(), level))
}

/// Value of a linear quantity at `q`.
fn alias_value(model: &Model, terms: &[(String, f64)], q: &[f64]) -> f64 {
    terms.iter().map(|(n, c)| c * model.q_index(n).map_or(0.0, |i| q[i])).sum()
}

/// Seed 001's 2^k factorial study of TME with `o`'s factors at `o`'s instants of swing.
pub fn study(c: &Coupled, o: &StudyOptions) -> anyhow::Result<Study> {
    let model = &c.model;
    let to_si = |qi: usize, x: f64| {
        if o.angle_unit == AngleUnit::Deg && is_rotational(model, qi) { x.to_radians() } else { x }
    };
    let from_si = |qi: usize, x: f64| {
        if o.angle_unit == AngleUnit::Deg && is_rotational(model, qi) { x.to_degrees() } else { x }
    };
    let coord = |name: &str, what: &str| -> anyhow::Result<usize> {
        let qi = model.q_index(name).ok_or_else(|| {
            anyhow::anyhow!(
                "{what} `{name}` is not a coordinate of model {} (coordinates: {})",
                c.name,
                model.q_names().join(", ")
            )
        })?;
        let dof = c.coupled_dof(model, qi);
        if c.coupled.is_dependent(dof) {
            bail!(
                "{what} `{name}` is set by a coupling of model {} ({}); vary an independent coordinate",
                c.name,
                c.coupled.names().join(", ")
            );
        }
        Ok(qi)
    };
    let mut factors = Vec::new();
    for f in &o.factors {
        let (name, level) = parse_factor(f)?;
        let qi = coord(&name, "factor")?;
        if factors.iter().any(|(_, q, _)| *q == qi) {
            return Err(UsageError(format!("--factors names `{name}` twice")).into());
        }
        factors.push((name, qi, level));
    }
    if let Some(p) = o.instants.iter().find(|p| !(p.is_finite() && (0.0..=100.0).contains(*p))) {
        bail!(
            "instant {p} % of swing is outside the swing phase (0..100 %); give --instants between 0 and 100"
        );
    }
    let k = factors.len();
    let coded = full_factorial(k).map_err(|e| UsageError(format!("--factors: {e}")))?;
    let mut base_fixed = model.neutral_q();
    for f in &o.fixed {
        let (name, value) = f
            .split_once('=')
            .and_then(|(n, v)| Some((n.trim(), v.trim().parse::<f64>().ok()?)))
            .filter(|(_, v)| v.is_finite())
            .ok_or_else(|| UsageError(format!("--fixed `{f}`: expected NAME=VALUE")))?;
        if c.aliases.iter().any(|(a, ..)| a == name) {
            continue; // a held quantity's value (see --hold)
        }
        let qi = coord(name, "--fixed coordinate")?;
        base_fixed[qi] = to_si(qi, value);
    }
    // held quantities: the preset's default (theta6 for sample:argo) unless --hold says otherwise
    let hold: Vec<String> = if o.hold.is_empty() {
        c.aliases.iter().map(|(a, ..)| a.clone()).collect()
    } else if o.hold.iter().any(|h| h == "none") {
        Vec::new()
    } else {
        o.hold.clone()
    };
    let mut held = Vec::new();
    for h in &hold {
        let Some((_, terms, adjust)) = c.aliases.iter().find(|(a, ..)| a == h) else {
            return Err(UsageError(format!(
                "--hold `{h}`: model {} defines no such quantity (it defines: {})",
                c.name,
                if c.aliases.is_empty() {
                    "none".to_string()
                } else {
                    c.aliases.iter().map(|(a, ..)| a.as_str()).collect::<Vec<_>>().join(", ")
                }
            ))
            .into());
        };
        let adjust = coord(adjust, "held quantity's coordinate")?;
        if factors.iter().any(|(_, f, _)| *f == adjust) {
            return Err(UsageError(format!(
                "--hold {h} moves `{}` to keep {h}; it cannot also be a factor (give --hold none)",
                model.q_names()[adjust]
            ))
            .into());
        }
        let given = o.fixed.iter().find_map(|f| {
            let (n, v) = f.split_once('=')?;
            (n.trim() == h).then(|| v.trim().parse::<f64>().ok()).flatten()
        });
        held.push((h.clone(), terms.clone(), adjust, given));
    }
    // the trial and the swing window
    let trial = match &o.trial {
        Some(p) => Some(read_states(p, model, o.degrees)?),
        None => None,
    };
    let gait_swing = match &o.gait {
        None => None,
        Some(_) if o.swing.is_some() => {
            return Err(UsageError("give --swing or --gait, not both".into()).into());
        }
        Some(g) => Some(swing_from_gait(g, &o.side, o.cycle)?),
    };
    let swing_text = gait_swing.map(|(a, b)| format!("{a}:{b}")).or_else(|| o.swing.clone());
    let window = match (&swing_text, &trial) {
        (Some(s), Some(t)) => {
            let (a, b) = s
                .split_once(':')
                .and_then(|(a, b)| {
                    Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?))
                })
                .filter(|(a, b)| a.is_finite() && b.is_finite() && a < b)
                .ok_or_else(|| {
                    UsageError(format!("--swing `{s}`: expected T0:T1 with T0 < T1 [s]"))
                })?;
            let (t0, t1) = (t.time[0], t.time[t.time.len() - 1]);
            if a < t0 || b > t1 {
                bail!(
                    "{}: the swing phase {a}..{b} s is outside the trial ({t0}..{t1} s); give --swing within the trial's time",
                    t.path.display()
                );
            }
            Some((a, b))
        }
        (Some(_), None) => return Err(UsageError("--swing and --gait need --trial".into()).into()),
        (None, Some(t)) => {
            bail!(
                "{}: give the swing phase with --swing T0:T1 (foot off to foot strike, s) or --gait gait.json",
                t.path.display()
            )
        }
        (None, None) => None,
    };
    if trial.is_none() && factors.iter().any(|(_, _, l)| matches!(l, Level::AroundTrial(_))) {
        return Err(UsageError(
            "--factors NAME=+-W needs --trial (W is around the trial's value)".into(),
        )
        .into());
    }

    let mut effort = StaticEffort::new(model, c.coupled.clone());
    let mut coef_csv = String::from(
        "instant_pct,time_s,term,natural,natural_unit,coded,t_natural,t_coded,r2,residual_sd\n",
    );
    let mut design_csv = String::from("instant_pct,time_s,run");
    for (n, ..) in &factors {
        let _ = write!(design_csv, ",coded:{n}");
    }
    for (n, ..) in &factors {
        let _ = write!(design_csv, ",{n}");
    }
    for (h, ..) in &held {
        let _ = write!(design_csv, ",adjusted_for:{h}");
    }
    design_csv.push_str(",tme\n");
    let unit = |qi: usize| {
        if is_rotational(model, qi) {
            match o.angle_unit {
                AngleUnit::Deg => "N^2 m^2 per deg",
                AngleUnit::Rad => "N^2 m^2 per rad",
            }
        } else {
            "N^2 m^2 per m"
        }
    };
    let mut summary = String::new();
    for &pct in &o.instants {
        let (time, base) = match (&trial, window) {
            (Some(t), Some((a, b))) => {
                let time = a + pct / 100.0 * (b - a);
                (Some(time), interpolate(t, time))
            }
            _ => (None, base_fixed.clone()),
        };
        let mut base = base;
        if trial.is_some() {
            for f in &o.fixed {
                if let Some((n, v)) = f.split_once('=')
                    && let (Some(qi), Ok(v)) = (model.q_index(n.trim()), v.trim().parse::<f64>())
                {
                    base[qi] = to_si(qi, v);
                }
            }
        }
        c.coupled.complete_positions(&mut base);
        let targets: Vec<f64> = held
            .iter()
            .map(|(_, terms, _, given)| {
                // a held quantity given in --fixed is an angle in --angle-unit
                given.map_or_else(
                    || alias_value(model, terms, &base),
                    |g| if o.angle_unit == AngleUnit::Deg { g.to_radians() } else { g },
                )
            })
            .collect();
        let levels: Vec<Factor> = factors
            .iter()
            .map(|(n, qi, l)| {
                let (lo, hi) = match l {
                    Level::Absolute(lo, hi) => (to_si(*qi, *lo), to_si(*qi, *hi)),
                    Level::AroundTrial(w) => {
                        (base[*qi] - to_si(*qi, *w), base[*qi] + to_si(*qi, *w))
                    }
                };
                Factor { name: n.clone(), low: from_si(*qi, lo), high: from_si(*qi, hi) }
            })
            .collect();
        let mut y = Vec::with_capacity(coded.len());
        for (run, row) in coded.iter().enumerate() {
            let mut q = base.clone();
            for ((_, qi, _), (f, x)) in factors.iter().zip(levels.iter().zip(row)) {
                q[*qi] = to_si(*qi, f.centre() + x * f.half_range());
            }
            let mut adjusted = Vec::new();
            for ((h, terms, adjust, _), target) in held.iter().zip(&targets) {
                // linear in the adjusted coordinate: two evaluations give it exactly
                let eval = |x: f64, q: &mut Vec<f64>| {
                    q[*adjust] = x;
                    c.coupled.complete_positions(q);
                    alias_value(model, terms, q)
                };
                let (f0, f1) = (eval(0.0, &mut q), eval(1.0, &mut q));
                if (f1 - f0).abs() < 1e-12 {
                    bail!("--hold {h}: the quantity does not depend on its free coordinate");
                }
                let x = (target - f0) / (f1 - f0);
                eval(x, &mut q);
                adjusted.push(from_si(*adjust, x));
            }
            c.coupled.complete_positions(&mut q);
            let v = effort.tme(model, &q)?;
            y.push(v);
            let _ = write!(design_csv, "{pct},{},{}", opt(time), run + 1);
            for x in row {
                let _ = write!(design_csv, ",{x}");
            }
            for (f, x) in levels.iter().zip(row) {
                let _ = write!(design_csv, ",{}", f.centre() + x * f.half_range());
            }
            for a in &adjusted {
                let _ = write!(design_csv, ",{a}");
            }
            let _ = writeln!(design_csv, ",{v}");
        }
        let fit = fit_linear(&levels, &coded, &y)?;
        write_fit(
            &mut coef_csv,
            pct,
            time,
            &fit,
            &factors.iter().map(|f| unit(f.1)).collect::<Vec<_>>(),
        );
        let _ = writeln!(summary, "  {}", equation(pct, &fit));
    }
    let mut inputs: Vec<&Path> = Vec::new();
    if let Some(t) = &o.trial {
        inputs.push(t);
    }
    if let Some(g) = &o.gait {
        inputs.push(g);
    }
    let prov = provenance(&inputs)?
        .setting("model", &c.name)
        .setting("couplings", c.coupled.names().join(", "))
        .setting("factors", o.factors.join(", "))
        .setting("instants_pct", o.instants.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", "))
        .setting("held", if hold.is_empty() { "none".into() } else { hold.join(", ") })
        .setting("swing_s", swing_text.clone().unwrap_or_else(|| "none (no trial)".into()))
        .setting("angle_unit", format!("{:?}", o.angle_unit).to_lowercase())
        .unit("tme", "N^2 m^2")
        .convention("TME = sum of squared independent static torques (v = a = 0); regression TME = b0 + sum bi xi over a 2^k full factorial (seed 001 Eqs. 2-9); coded x = (level - centre)/half-range");
    Ok(Study {
        coefficients_csv: coef_csv,
        design_csv,
        provenance: prov,
        summary,
        k,
        runs: coded.len(),
        held: hold,
    })
}

impl Coupled {
    /// DOF index of coordinate `qi` (couplable coordinates correspond one to one).
    fn coupled_dof(&self, model: &Model, qi: usize) -> usize {
        model
            .joints()
            .iter()
            .find(|j| qi >= j.q_offset && qi < j.q_offset + j.nq)
            .map_or(usize::MAX, |j| j.v_offset + (qi - j.q_offset).min(j.nv.saturating_sub(1)))
    }
}

/// The swing phase `(foot off, closing foot strike)` [s] of cycle `cycle` (1-based) of `side`
/// in a gait.json.
fn swing_from_gait(path: &Path, side: &str, cycle: usize) -> anyhow::Result<(f64, f64)> {
    let want = match side {
        "l" | "left" => "Left",
        "r" | "right" => "Right",
        other => return Err(UsageError(format!("--side {other}: give l or r")).into()),
    };
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read the gait events", path.display()))?;
    let doc: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        anyhow::anyhow!(
            "{}: not JSON ({e}); give the gait.json of exodyn gait or analyze",
            path.display()
        )
    })?;
    let cycles = doc
        .get("gait")
        .and_then(|g| g.get("cycles"))
        .and_then(|c| c.as_array())
        .ok_or_else(|| {
            anyhow::anyhow!("{}: no gait.cycles list (is it exodyn's gait.json?)", path.display())
        })?;
    let of_side: Vec<&serde_json::Value> =
        cycles.iter().filter(|c| c.get("side").and_then(|s| s.as_str()) == Some(want)).collect();
    let c = of_side.get(cycle.wrapping_sub(1)).ok_or_else(|| {
        anyhow::anyhow!(
            "{}: side {want} has {} complete cycle(s); --cycle {cycle} is not one of them",
            path.display(),
            of_side.len()
        )
    })?;
    let num = |k: &str| c.get(k).and_then(|v| v.as_f64());
    match (num("foot_off"), num("end")) {
        (Some(a), Some(b)) if a < b => Ok((a, b)),
        _ => bail!(
            "{}: cycle {cycle} of side {want} has no foot off before its closing strike, so no swing phase",
            path.display()
        ),
    }
}

fn opt(t: Option<f64>) -> String {
    t.map_or(String::new(), |t| t.to_string())
}

/// The state at `time`, linearly interpolated between the trial's rows.
fn interpolate(t: &StateRows, time: f64) -> Vec<f64> {
    let n = t.time.len();
    let i = t.time.partition_point(|&x| x <= time).clamp(1, n.max(2) - 1).min(n - 1);
    if n == 1 {
        return t.q[0].clone();
    }
    let (t0, t1) = (t.time[i - 1], t.time[i]);
    let w = if t1 > t0 { ((time - t0) / (t1 - t0)).clamp(0.0, 1.0) } else { 0.0 };
    t.q[i - 1].iter().zip(&t.q[i]).map(|(a, b)| a + w * (b - a)).collect()
}

fn write_fit(out: &mut String, pct: f64, time: Option<f64>, fit: &LinearFit, units: &[&str]) {
    let t = opt(time);
    let _ = writeln!(
        out,
        "{pct},{t},intercept,{},N^2 m^2,{},{},{},{},{}",
        fit.natural[0], fit.coded[0], fit.t_natural[0], fit.t_coded[0], fit.r2, fit.residual_sd
    );
    for (i, n) in fit.names.iter().enumerate() {
        let _ = writeln!(
            out,
            "{pct},{t},{n},{},{},{},{},{},{},{}",
            fit.natural[i + 1],
            units[i],
            fit.coded[i + 1],
            fit.t_natural[i + 1],
            fit.t_coded[i + 1],
            fit.r2,
            fit.residual_sd
        );
    }
}

/// `(TME)_25% = 5.57 + 1.57·theta2 + … (R² 0.99)`, as seed 001 writes Eqs. 5–9.
fn equation(pct: f64, fit: &LinearFit) -> String {
    let mut s = format!("(TME)_{pct}% = {:.4}", fit.natural[0]);
    for (n, b) in fit.names.iter().zip(&fit.natural[1..]) {
        let _ = write!(s, " {} {:.4}·{n}", if *b < 0.0 { '−' } else { '+' }, b.abs());
    }
    let _ = write!(s, "   (R² {:.4})", fit.r2);
    s
}

#[cfg(test)]
#[path = "tests/effort_unit.rs"]
mod tests;
