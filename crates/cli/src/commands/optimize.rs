//! `exodyn optimize`: multi-objective search on fitted surrogates (model file of `exodyn rsm
//! fit`): NSGA-II for continuous or mixed inputs, exhaustive enumeration when every input takes
//! listed levels and the grid is small; candidate selection with strict constraints; every
//! candidate checked against the nearest evaluated design point and the sampled region.

use crate::exit::UsageError;
use anyhow::Context;
use exodyn_optim::{
    Goal, Importance, Nsga2Settings, ObjectiveKind, Population, Problem, Variable,
    enumerate_levels, grid_size, nsga2, select_candidates,
};
use exodyn_report::Provenance;
use exodyn_surrogate::doe::{DesignRegion, fmt_num};
use exodyn_surrogate::rsm::{ModelFile, SurrogateModel};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Largest level grid that is enumerated instead of searched.
pub const ENUMERATION_LIMIT: usize = 4096;

/// Arguments of `exodyn optimize`.
#[derive(clap::Args)]
pub struct Args {
    /// Model file written by `exodyn rsm fit`.
    #[arg(long)]
    pub surrogate: PathBuf,
    /// Output to minimise (repeat for several objectives).
    #[arg(long, value_name = "OUTPUT")]
    pub minimize: Vec<String>,
    /// Output to maximise (repeatable).
    #[arg(long, value_name = "OUTPUT")]
    pub maximize: Vec<String>,
    /// Output to bring to a target, OUTPUT=TARGET (repeatable), e.g. P8=0.
    #[arg(long, value_name = "OUTPUT=TARGET")]
    pub seek: Vec<String>,
    /// Importance of an objective, OUTPUT=higher|default|lower (repeatable).
    #[arg(long, value_name = "OUTPUT=LEVEL")]
    pub importance: Vec<String>,
    /// Strict constraint on an output, e.g. 'P7<=0.2' or 'P8>=10' (repeatable).
    #[arg(long, value_name = "OUTPUT<=VALUE")]
    pub constraint: Vec<String>,
    /// Search bounds of an input, NAME=LOW:HIGH (repeatable); default: the range of the design points.
    #[arg(long, value_name = "NAME=LOW:HIGH")]
    pub bounds: Vec<String>,
    /// Discrete levels of an input, NAME=V1,V2,... (repeatable), or `bounds`: every input at its
    /// two bounds. All inputs discrete and at most 4096 combinations: every combination is evaluated
    /// (else NSGA-II searches the levels).
    #[arg(long, value_name = "NAME=V1,V2,...|bounds")]
    pub levels: Vec<String>,
    /// NSGA-II population size.
    #[arg(long = "population", alias = "pop", default_value_t = 100)]
    pub pop: usize,
    /// NSGA-II generations.
    #[arg(long, default_value_t = 200)]
    pub generations: usize,
    /// Seed of the random generator (results are deterministic for a seed).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Number of candidates to report.
    #[arg(long, default_value_t = 3)]
    pub candidates: usize,
    /// Smallest distance between two candidates, in coded units of the design (a candidate
    /// closer than this to a better one is skipped: the final population holds near-copies).
    #[arg(long, default_value_t = 0.05)]
    pub separation: f64,
    /// Coverage of the prediction intervals (0–1).
    #[arg(long, default_value_t = 0.95)]
    pub interval: f64,
    /// Candidates CSV (one row per candidate, best first); a provenance sidecar <file>.json is written beside it.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
}

/// A strict constraint on an output.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// Output index in the model file.
    pub output: usize,
    /// True for `≤ value`, false for `≥ value`.
    pub upper: bool,
    /// The limit.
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
    /// Every output predicted by its surrogate.
    pub y: Vec<f64>,
    /// Prediction interval of every output, when the model has one.
    pub intervals: Vec<Option<(f64, f64)>>,
    /// Candidate score (0 best).
    pub score: f64,
    /// Nearest design point (index) and its coded distance.
    pub nearest: Option<(usize, f64)>,
    /// Inside the convex hull of the design points.
    pub inside_hull: bool,
    /// Inputs beyond the factorial core of a CCD-like design.
    pub beyond_core: Vec<String>,
}

/// The result of a study.
pub struct Outcome {
    /// `enumeration` or `nsga2`.
    pub mode: &'static str,
    /// The searched population (all grid points for enumeration).
    pub population: Population,
    /// Predicted outputs of each member, in population order.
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
    /// Resolves the command-line options against the model file.
    pub fn from_args(file: &ModelFile, a: &Args) -> Result<Study, UsageError> {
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
                "--pop {}: use a population of 4 to {}",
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
        let f = super::doe::parse_bound(b)?;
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

fn num(v: f64) -> String {
    if v.is_nan() { "-".into() } else { fmt_num((v * 1e6).round() / 1e6) }
}

/// The printed summary: mode, Pareto front and candidates with their checks.
pub fn summary(file: &ModelFile, study: &Study, out: &Outcome) -> String {
    let mut o = String::new();
    let pop = &out.population;
    let n_feasible = pop.members.iter().filter(|m| m.feasible()).count();
    match out.mode {
        "enumeration" => {
            let _ = writeln!(
                o,
                "discrete mode: all {} level combinations evaluated on the surrogates",
                pop.evaluations
            );
        }
        _ => {
            let _ = writeln!(
                o,
                "NSGA-II: population {} × {} generations = {} evaluations, seed {}",
                study.nsga2.pop_size, study.nsga2.generations, pop.evaluations, study.nsga2.seed
            );
        }
    }
    let _ = writeln!(o, "feasible: {n_feasible} of {}", pop.members.len());
    let names: Vec<&String> = file.inputs.iter().chain(&file.outputs).collect();
    let mut front: Vec<usize> = (0..pop.members.len())
        .filter(|&i| pop.members[i].rank == 0 && pop.members[i].feasible())
        .collect();
    front.sort_by(|&a, &b| pop.members[a].f[0].total_cmp(&pop.members[b].f[0]));
    front.dedup_by(|a, b| pop.members[*a].x == pop.members[*b].x);
    let _ = writeln!(
        o,
        "Pareto front ({} distinct feasible points, by the first objective):",
        front.len()
    );
    let _ = writeln!(o, "  {}", names.iter().map(|n| format!("{n:>10}")).collect::<String>());
    for &i in front.iter().take(12) {
        let vals: String = pop.members[i]
            .x
            .iter()
            .chain(&out.outputs[i])
            .map(|v| format!("{:>10}", num(*v)))
            .collect();
        let _ = writeln!(o, "  {vals}");
    }
    if front.len() > 12 {
        let _ = writeln!(o, "  … {} more", front.len() - 12);
    }
    let _ = writeln!(
        o,
        "candidates (strict constraints; best first; {:.0} % prediction intervals):",
        study.interval * 100.0
    );
    if out.candidates.is_empty() {
        let _ = writeln!(o, "  none: no design satisfies every constraint under the surrogates");
    }
    for (r, c) in out.candidates.iter().enumerate() {
        let xs: Vec<String> =
            file.inputs.iter().zip(&c.x).map(|(n, v)| format!("{n}={}", num(*v))).collect();
        let _ = writeln!(o, "  #{} {}  (score {:.4})", r + 1, xs.join(" "), c.score);
        let ys: Vec<String> = file
            .outputs
            .iter()
            .zip(c.y.iter().zip(&c.intervals))
            .map(|(n, (y, iv))| match iv {
                Some((lo, hi)) => format!("{n}={} [{}, {}]", num(*y), num(*lo), num(*hi)),
                None => format!("{n}={}", num(*y)),
            })
            .collect();
        let _ = writeln!(o, "     {}", ys.join("  "));
        if let Some((i, d)) = c.nearest {
            let measured: Vec<String> = file
                .outputs
                .iter()
                .zip(&file.design_outputs[i])
                .map(|(n, v)| format!("{n}={}", num(*v)))
                .collect();
            let fitted: Vec<String> = file
                .outputs
                .iter()
                .zip(&file.models)
                .map(|(n, m)| format!("{n}={}", num(m.surrogate().predict(&file.design_inputs[i]))))
                .collect();
            let _ = writeln!(
                o,
                "     nearest design point {} (coded distance {:.3}): evaluated {}; surrogate there {}",
                i + 1,
                d,
                measured.join(" "),
                fitted.join(" ")
            );
        }
        if !c.inside_hull {
            let _ = writeln!(
                o,
                "     warning: outside the convex hull of the design points: the surrogate extrapolates here; verify with an FE run"
            );
        }
        if !c.beyond_core.is_empty() {
            let _ = writeln!(
                o,
                "     warning: beyond the factorial core of the CCD in {}: verify with an FE run",
                c.beyond_core.join(",")
            );
        }
    }
    o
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

/// Runs `exodyn optimize`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(&args.surrogate)
        .with_context(|| format!("cannot read {}", args.surrogate.display()))?;
    let file =
        ModelFile::from_json(&text).with_context(|| format!("{}", args.surrogate.display()))?;
    let study = Study::from_args(&file, &args)?;
    let out = search(&file, &study)?;
    super::doe::print_out(&summary(&file, &study, &out));
    let mut prov = Provenance::for_this_run()
        .unit("inputs and outputs", "units of the data the surrogates were fitted on")
        .setting("mode", out.mode)
        .setting("evaluations", out.population.evaluations)
        .setting("pop", study.nsga2.pop_size)
        .setting("generations", study.nsga2.generations)
        .setting("seed", study.nsga2.seed)
        .setting("prediction_interval_coverage", study.interval)
        .convention("constraints are strict: a candidate satisfies every constraint under the surrogates")
        .convention("score: importance-weighted mean of |distance to goal| / (range over all evaluated points); 0 is best");
    for c in &args.constraint {
        prov = prov.setting("constraint", c);
    }
    for m in &file.models {
        if let SurrogateModel::Polynomial(p) = m {
            prov = prov.setting(
                &format!("surrogate {}", p.output_name),
                format!("polynomial, output transform {}", p.transform.label()),
            );
        }
    }
    prov.add_input_bytes(&args.surrogate.display().to_string(), text.as_bytes());
    let side = exodyn_report::write_with_sidecar(
        &args.output,
        candidates_csv(&file, &out),
        &prov,
        args.force,
    )?;
    super::doe::print_out(&format!(
        "wrote {} ({} candidates) and {}\n",
        args.output.display(),
        out.candidates.len(),
        side.display()
    ));
    Ok(())
}
