//! Multi-objective search on fitted surrogates (`exodyn optimize`, Python `exodyn.optimize`):
//! the model file of `exodyn rsm fit` ([`ModelFile`]), objectives (minimise, maximise, seek a
//! target) and strict constraints on its outputs, searched by NSGA-II for continuous or mixed
//! inputs, or by exhaustive enumeration when every input takes listed levels and the grid has
//! at most [`ENUMERATION_LIMIT`] points. Candidates are selected under the constraints, kept
//! apart by a coded distance, and each is checked against the nearest evaluated design point
//! and the sampled region (convex hull, CCD factorial core).
//!
//! Units: inputs and outputs are in the units of the data the surrogates were fitted on
//! (natural units of the design); distances between designs are in coded units (−1 … +1 over
//! the range of each input in the design points).
//!
//! The study is given as the command line's texts (`P7<=0.2`, `P1=27:33`, `P8=0`), so that the
//! command line, Python and Rust callers share one parser and one set of messages.

use exodyn_optim::{
    Goal, Importance, Nsga2Settings, ObjectiveKind, Population, Problem, Variable,
    enumerate_levels, grid_size, nsga2, select_candidates,
};
use exodyn_surrogate::doe::{DesignRegion, fmt_num};
use exodyn_surrogate::rsm::{ModelFile, SurrogateModel};
use std::fmt::Write as _;

use crate::UsageError;

/// The options of a study, as the command line takes them (`exodyn optimize --help`).
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeOptions {
    /// Outputs to minimise (one objective each).
    pub minimize: Vec<String>,
    /// Outputs to maximise.
    pub maximize: Vec<String>,
    /// Outputs to bring to a target, `OUTPUT=TARGET` (target in the output's unit), e.g. `P8=0`.
    pub seek: Vec<String>,
    /// Importance of an objective, `OUTPUT=higher|default|lower`.
    pub importance: Vec<String>,
    /// Strict constraints on outputs, `OUTPUT<=VALUE` or `OUTPUT>=VALUE` (`<`, `>` alike), in
    /// the output's unit.
    pub constraint: Vec<String>,
    /// Search bounds of inputs, `NAME=LOW:HIGH` in the input's unit; an input not named is
    /// searched over the range of the design points.
    pub bounds: Vec<String>,
    /// Discrete levels of inputs, `NAME=V1,V2,...`, or `bounds` (every input at its two bounds).
    pub levels: Vec<String>,
    /// NSGA-II population size (4 to [`exodyn_optim::nsga2::MAX_POP_SIZE`]).
    pub pop: usize,
    /// NSGA-II generations.
    pub generations: usize,
    /// Seed of the random generator (a seed gives the same result on every run).
    pub seed: u64,
    /// Number of candidates to return.
    pub candidates: usize,
    /// Smallest distance between two candidates, coded units (negative is taken as 0).
    pub separation: f64,
    /// Coverage of the prediction intervals, between 0 and 1 exclusive.
    pub interval: f64,
}

impl Default for OptimizeOptions {
    /// No objectives yet; the command line's defaults for the rest (population 100,
    /// 200 generations, seed 1, 3 candidates, separation 0.05, 95 % intervals).
    fn default() -> Self {
        OptimizeOptions {
            minimize: Vec::new(),
            maximize: Vec::new(),
            seek: Vec::new(),
            importance: Vec::new(),
            constraint: Vec::new(),
            bounds: Vec::new(),
            levels: Vec::new(),
            pop: 100,
            generations: 200,
            seed: 1,
            candidates: 3,
            separation: 0.05,
            interval: 0.95,
        }
    }
}

/// Largest level grid that is enumerated instead of searched.
pub const ENUMERATION_LIMIT: usize = 4096;

/// A strict constraint on an output.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// Output index in the model file.
    pub output: usize,
    /// True for `≤ value`, false for `≥ value`.
    pub upper: bool,
    /// The limit, in the output's unit.
    pub value: f64,
}

/// The optimisation study, resolved against a model file.
#[derive(Debug, Clone)]
pub struct Study {
    /// Objectives (output index, kind, importance).
    pub goals: Vec<Goal>,
    /// Strict constraints.
    pub constraints: Vec<Constraint>,
    /// One variable per model input.
    pub variables: Vec<Variable>,
    /// NSGA-II settings.
    pub nsga2: Nsga2Settings,
    /// Candidates to return.
    pub n_candidates: usize,
    /// Prediction-interval coverage.
    pub interval: f64,
    /// Smallest coded distance between two candidates.
    pub separation: f64,
}

/// One reported candidate.
#[derive(Debug, Clone)]
pub struct Candidate {
    /// Inputs (natural units).
    pub x: Vec<f64>,
    /// Every output predicted by its surrogate (the outputs' units).
    pub y: Vec<f64>,
    /// Prediction interval (low, high) of every output in its unit, when the model has one.
    pub intervals: Vec<Option<(f64, f64)>>,
    /// Candidate score, dimensionless (0 best): importance-weighted mean of |distance to goal|
    /// over the range of each objective among the evaluated points.
    pub score: f64,
    /// Nearest design point (index into the design points) and its distance, coded units.
    pub nearest: Option<(usize, f64)>,
    /// Inside the convex hull of the design points.
    pub inside_hull: bool,
    /// Inputs beyond the factorial core of a CCD-like design.
    pub beyond_core: Vec<String>,
}

/// The result of a study.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// `enumeration` or `nsga2`.
    pub mode: &'static str,
    /// The searched population (all grid points for enumeration).
    pub population: Population,
    /// Predicted outputs of each member (the outputs' units), in population order.
    pub outputs: Vec<Vec<f64>>,
    /// The candidates, best first.
    pub candidates: Vec<Candidate>,
}

struct SurrogateProblem<'a> {
    vars: &'a [Variable],
    models: &'a [SurrogateModel],
    goals: &'a [Goal],
    constraints: &'a [Constraint],
}

impl Problem for SurrogateProblem<'_> {
    fn variables(&self) -> &[Variable] {
        self.vars
    }
    fn n_obj(&self) -> usize {
        self.goals.len()
    }
    fn n_con(&self) -> usize {
        self.constraints.len()
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64], g: &mut [f64]) {
        for (fi, goal) in f.iter_mut().zip(self.goals) {
            let y = self.models.get(goal.column).map_or(f64::NAN, |m| m.surrogate().predict(x));
            *fi = match goal.kind {
                ObjectiveKind::Minimize => y,
                ObjectiveKind::Maximize => -y,
                ObjectiveKind::Seek(t) => (y - t).abs(),
            };
        }
        for (gi, c) in g.iter_mut().zip(self.constraints) {
            let y = self.models.get(c.output).map_or(f64::NAN, |m| m.surrogate().predict(x));
            *gi = if c.upper { y - c.value } else { c.value - y };
        }
    }
}

fn output_index(file: &ModelFile, name: &str, flag: &str) -> Result<usize, UsageError> {
    file.outputs.iter().position(|o| o == name).ok_or_else(|| {
        UsageError(format!(
            "{flag} {name}: not an output of the model file (outputs: {})",
            file.outputs.join(",")
        ))
    })
}

/// Parses `OUTPUT<=VALUE` / `OUTPUT>=VALUE` (also `<`, `>`).
pub fn parse_constraint(file: &ModelFile, text: &str) -> Result<Constraint, UsageError> {
    let bad = || {
        UsageError(format!(
            "--constraint {text:?}: write OUTPUT<=VALUE or OUTPUT>=VALUE, e.g. 'P7<=0.2'"
        ))
    };
    let (name, upper, value) =
        if let Some((n, v)) = text.split_once("<=").or_else(|| text.split_once('<')) {
            (n, true, v)
        } else if let Some((n, v)) = text.split_once(">=").or_else(|| text.split_once('>')) {
            (n, false, v)
        } else {
            return Err(bad());
        };
    let value: f64 = value.trim().parse().map_err(|_| bad())?;
    Ok(Constraint { output: output_index(file, name.trim(), "--constraint")?, upper, value })
}

impl Study {
    /// Resolves the options against the model file: every output and input they name must be
    /// in it; refusals are [`UsageError`]s naming the option as the command line spells it.
    pub fn from_options(file: &ModelFile, a: &OptimizeOptions) -> Result<Study, UsageError> {
        let mut goals = Vec::new();
        for n in &a.minimize {
            goals.push(Goal {
                column: output_index(file, n, "--minimize")?,
                kind: ObjectiveKind::Minimize,
                importance: Importance::Default,
            });
        }
        for n in &a.maximize {
            goals.push(Goal {
                column: output_index(file, n, "--maximize")?,
                kind: ObjectiveKind::Maximize,
                importance: Importance::Default,
            });
        }
        for s in &a.seek {
            let (n, t) = s
                .split_once('=')
                .ok_or_else(|| UsageError(format!("--seek {s:?}: write OUTPUT=TARGET")))?;
            let t: f64 = t
                .trim()
                .parse()
                .map_err(|_| UsageError(format!("--seek {s:?}: the target is not a number")))?;
            goals.push(Goal {
                column: output_index(file, n.trim(), "--seek")?,
                kind: ObjectiveKind::Seek(t),
                importance: Importance::Default,
            });
        }
        if goals.is_empty() {
            return Err(UsageError(
                "give at least one objective: --minimize, --maximize or --seek".into(),
            ));
        }
        for s in &a.importance {
            let (n, l) = s.split_once('=').ok_or_else(|| {
                UsageError(format!("--importance {s:?}: write OUTPUT=higher|default|lower"))
            })?;
            let level = match l.trim() {
                "higher" => Importance::Higher,
                "default" => Importance::Default,
                "lower" => Importance::Lower,
                _ => {
                    return Err(UsageError(format!(
                        "--importance {s:?}: use higher, default or lower"
                    )));
                }
            };
            let col = output_index(file, n.trim(), "--importance")?;
            let mut found = false;
            for g in goals.iter_mut().filter(|g| g.column == col) {
                g.importance = level;
                found = true;
            }
            if !found {
                return Err(UsageError(format!("--importance {s:?}: {n} is not an objective")));
            }
        }
        let constraints = a
            .constraint
            .iter()
            .map(|c| parse_constraint(file, c))
            .collect::<Result<Vec<_>, _>>()?;
        let variables = variables(file, &a.bounds, &a.levels)?;
        if !(4..=exodyn_optim::nsga2::MAX_POP_SIZE).contains(&a.pop) {
            return Err(UsageError(format!(
                "--population {}: use a population of 4 to {}",
                a.pop,
                exodyn_optim::nsga2::MAX_POP_SIZE
            )));
        }
        if !(a.interval > 0.0 && a.interval < 1.0) {
            return Err(UsageError(format!(
                "--interval {}: give a coverage between 0 and 1, e.g. 0.95",
                a.interval
            )));
        }
        Ok(Study {
            goals,
            constraints,
            variables,
            nsga2: Nsga2Settings {
                pop_size: a.pop,
                generations: a.generations,
                seed: a.seed,
                ..Default::default()
            },
            n_candidates: a.candidates,
            interval: a.interval,
            separation: a.separation.max(0.0),
        })
    }
}

/// Builds one variable per model input from `--bounds` and `--levels`.
pub fn variables(
    file: &ModelFile,
    bounds: &[String],
    levels: &[String],
) -> Result<Vec<Variable>, UsageError> {
    let k = file.inputs.len();
    // default bounds: the range of the design points
    let mut lo: Vec<f64> = (0..k)
        .map(|j| file.design_inputs.iter().map(|r| r[j]).fold(f64::INFINITY, f64::min))
        .collect();
    let mut hi: Vec<f64> = (0..k)
        .map(|j| file.design_inputs.iter().map(|r| r[j]).fold(f64::NEG_INFINITY, f64::max))
        .collect();
    let input = |name: &str, flag: &str| {
        file.inputs.iter().position(|i| i == name).ok_or_else(|| {
            UsageError(format!(
                "{flag} {name}: not an input of the model file (inputs: {})",
                file.inputs.join(",")
            ))
        })
    };
    for b in bounds {
        let f = crate::doe::parse_bound(b)?;
        let j = input(&f.name, "--bounds")?;
        if !(f.low.is_finite() && f.high.is_finite() && f.low <= f.high) {
            return Err(UsageError(format!("--bounds {b}: need LOW ≤ HIGH")));
        }
        lo[j] = f.low;
        hi[j] = f.high;
    }
    let mut vars: Vec<Variable> = (0..k).map(|j| Variable::real(lo[j], hi[j])).collect();
    for l in levels {
        if l == "bounds" {
            for j in 0..k {
                vars[j] = Variable::levels(vec![lo[j], hi[j]]);
            }
            continue;
        }
        let (n, vals) = l
            .split_once('=')
            .ok_or_else(|| UsageError(format!("--levels {l:?}: write NAME=V1,V2,... or bounds")))?;
        let j = input(n.trim(), "--levels")?;
        let v: Vec<f64> = vals
            .split(',')
            .map(|s| s.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| UsageError(format!("--levels {l:?}: a level is not a number")))?;
        if v.is_empty() || v.iter().any(|x| !x.is_finite()) {
            return Err(UsageError(format!("--levels {l:?}: give finite levels")));
        }
        vars[j] = Variable::levels(v);
    }
    Ok(vars)
}

/// Runs the study: enumeration when every input is discrete and the grid is small, else NSGA-II.
pub fn search(file: &ModelFile, study: &Study) -> anyhow::Result<Outcome> {
    let problem = SurrogateProblem {
        vars: &study.variables,
        models: &file.models,
        goals: &study.goals,
        constraints: &study.constraints,
    };
    let (mode, population) = match grid_size(&study.variables) {
        Some(n) if n <= ENUMERATION_LIMIT => {
            ("enumeration", enumerate_levels(&problem, ENUMERATION_LIMIT, true)?)
        }
        _ => ("nsga2", nsga2(&problem, &study.nsga2)?),
    };
    let outputs: Vec<Vec<f64>> = population
        .members
        .iter()
        .map(|m| file.models.iter().map(|s| s.surrogate().predict(&m.x)).collect())
        .collect();
    let feasible: Vec<bool> = population.members.iter().map(|m| m.feasible()).collect();
    let region = DesignRegion::new(&file.design_inputs);
    let mut ranked = Vec::new();
    for r in select_candidates(&outputs, &feasible, &study.goals, usize::MAX) {
        if ranked.len() == study.n_candidates {
            break;
        }
        let z = region.coded(&population.members[r.index].x);
        let near = |o: &exodyn_optim::Ranked| {
            let zo = region.coded(&population.members[o.index].x);
            z.iter().zip(&zo).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt() < study.separation
        };
        if !ranked.iter().any(near) {
            ranked.push(r);
        }
    }
    let candidates = ranked
        .iter()
        .map(|r| {
            let x = population.members[r.index].x.clone();
            Candidate {
                intervals: file
                    .models
                    .iter()
                    .map(|m| m.prediction_interval(&x, study.interval))
                    .collect(),
                y: outputs[r.index].clone(),
                score: r.score,
                nearest: region.nearest(&x),
                inside_hull: region.inside_hull(&x),
                beyond_core: region
                    .beyond_core(&x)
                    .unwrap_or_default()
                    .iter()
                    .filter_map(|&j| file.inputs.get(j).cloned())
                    .collect(),
                x,
            }
        })
        .collect();
    Ok(Outcome { mode, population, outputs, candidates })
}

/// The candidates CSV: rank, inputs, outputs, prediction intervals, score and checks.
pub fn candidates_csv(file: &ModelFile, out: &Outcome) -> String {
    let mut s = String::from("rank");
    for n in file.inputs.iter().chain(&file.outputs) {
        let _ = write!(s, ",{n}");
    }
    for n in &file.outputs {
        let _ = write!(s, ",{n}_pi_low,{n}_pi_high");
    }
    s.push_str(",score,nearest_design_point,nearest_distance_coded,inside_hull,beyond_ccd_core\n");
    for (r, c) in out.candidates.iter().enumerate() {
        let _ = write!(s, "{}", r + 1);
        for v in c.x.iter().chain(&c.y) {
            let _ = write!(s, ",{}", fmt_num(*v));
        }
        for iv in &c.intervals {
            match iv {
                Some((lo, hi)) => {
                    let _ = write!(s, ",{},{}", fmt_num(*lo), fmt_num(*hi));
                }
                None => s.push_str(",,"),
            }
        }
        let (np, nd) = c
            .nearest
            .map_or((String::new(), String::new()), |(i, d)| ((i + 1).to_string(), fmt_num(d)));
        let _ = writeln!(
            s,
            ",{},{np},{nd},{},{}",
            fmt_num(c.score),
            c.inside_hull,
            c.beyond_core.join(" ")
        );
    }
    s
}

/// The distinct feasible members of rank 0 (the Pareto front of the feasible designs), as
/// indices into `out.population.members`, sorted by the first objective; members with the same
/// inputs are listed once.
pub fn pareto_front(out: &Outcome) -> Vec<usize> {
    let pop = &out.population;
    let mut front: Vec<usize> = (0..pop.members.len())
        .filter(|&i| pop.members[i].rank == 0 && pop.members[i].feasible())
        .collect();
    front.sort_by(|&a, &b| pop.members[a].f[0].total_cmp(&pop.members[b].f[0]));
    front.dedup_by(|a, b| pop.members[*a].x == pop.members[*b].x);
    front
}

/// Resolves `opts` against `file` ([`Study::from_options`]) and runs it ([`search`]).
pub fn optimize(file: &ModelFile, opts: &OptimizeOptions) -> anyhow::Result<(Study, Outcome)> {
    let study = Study::from_options(file, opts)?;
    let out = search(file, &study)?;
    Ok((study, out))
}
