//! NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002, "A fast and elitist multiobjective genetic
//! algorithm: NSGA-II", IEEE TEC 6(2):182–197), with the constraint-domination rule of its §VI,
//! simulated binary crossover and polynomial mutation. docs/theory/rsm-nsga2.md §3.
//!
//! Randomness comes from one `ChaCha8Rng` seeded by [`Nsga2Settings::seed`] and is drawn on the
//! calling thread only; evaluation runs in parallel (rayon) but is a pure function of `x`, so a
//! run's result depends on the seed alone, whatever the number of threads.

use crate::OptimError;
use crate::polynomial_mutation::polynomial_mutation;
use crate::population::{Individual, Population};
use crate::problem::{self, Problem, VarKind};
use crate::sbx::sbx_pair;
use crate::sorting::{crowded_cmp, crowding_distance, non_dominated_sort};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// The largest population NSGA-II takes: it bounds the allocation a mistyped size asks for
/// (pymoo's examples use 40–500; a million members is already hours of evaluations).
pub const MAX_POP_SIZE: usize = 1_000_000;

/// Settings of an NSGA-II run. The defaults are pymoo 0.6's NSGA2 defaults (SBX η = 15 with
/// probability 0.9 and per-variable probability ½; polynomial mutation η = 20 with per-variable
/// probability 1/n) with population 100 and 200 generations.
#[derive(Debug, Clone, PartialEq)]
pub struct Nsga2Settings {
    /// Population size N (≥ 4, even numbers pair exactly).
    pub pop_size: usize,
    /// Number of generations (each makes N offspring).
    pub generations: usize,
    /// Probability that a pair of parents is crossed.
    pub crossover_probability: f64,
    /// Probability that one variable of a crossed pair is recombined.
    pub crossover_per_variable: f64,
    /// SBX distribution index η_c.
    pub crossover_eta: f64,
    /// Per-variable mutation probability; `None` = 1/n_var.
    pub mutation_probability: Option<f64>,
    /// Polynomial-mutation distribution index η_m.
    pub mutation_eta: f64,
    /// Seed of the ChaCha8 generator.
    pub seed: u64,
    /// Evaluate each generation's offspring in parallel (rayon).
    pub parallel: bool,
}

impl Default for Nsga2Settings {
    fn default() -> Self {
        Nsga2Settings {
            pop_size: 100,
            generations: 200,
            crossover_probability: 0.9,
            crossover_per_variable: 0.5,
            crossover_eta: 15.0,
            mutation_probability: None,
            mutation_eta: 20.0,
            seed: 1,
            parallel: true,
        }
    }
}

impl Nsga2Settings {
    fn validate(&self) -> Result<(), OptimError> {
        let bad = |name, value: f64, hint| {
            Err(OptimError::BadSetting { name, value: value.to_string(), hint })
        };
        if self.pop_size < 4 {
            return bad("pop_size", self.pop_size as f64, "use at least 4");
        }
        if self.pop_size > MAX_POP_SIZE {
            return bad("pop_size", self.pop_size as f64, "use at most 1000000 (MAX_POP_SIZE)");
        }
        let prob = |p: f64| (0.0..=1.0).contains(&p);
        if !prob(self.crossover_probability) {
            return bad("crossover_probability", self.crossover_probability, "must be in [0, 1]");
        }
        if !prob(self.crossover_per_variable) {
            return bad("crossover_per_variable", self.crossover_per_variable, "must be in [0, 1]");
        }
        if let Some(p) = self.mutation_probability.filter(|&p| !prob(p)) {
            return bad("mutation_probability", p, "must be in [0, 1]");
        }
        if !(self.crossover_eta >= 0.0 && self.crossover_eta.is_finite()) {
            return bad("crossover_eta", self.crossover_eta, "must be finite and ≥ 0");
        }
        if !(self.mutation_eta >= 0.0 && self.mutation_eta.is_finite()) {
            return bad("mutation_eta", self.mutation_eta, "must be finite and ≥ 0");
        }
        Ok(())
    }
}

/// Runs NSGA-II on `problem` and returns the final population (N members, sorted by rank and
/// decreasing crowding distance). Evaluations = N·(generations + 1).
pub fn nsga2<P: Problem + ?Sized>(
    problem: &P,
    settings: &Nsga2Settings,
) -> Result<Population, OptimError> {
    problem::validate_generic(problem)?;
    settings.validate()?;
    let vars = problem.variables();
    let n = settings.pop_size;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);

    // P_0: uniform random genes (uniform integers for Integer and Levels)
    let mut pop: Vec<Individual> = (0..n)
        .map(|_| {
            let genes = vars
                .iter()
                .map(|v| {
                    let (lo, hi) = v.gene_range();
                    match v.kind {
                        VarKind::Real => lo + (hi - lo) * rng.random::<f64>(),
                        _ => (lo + ((hi - lo + 1.0) * rng.random::<f64>()).floor()).min(hi),
                    }
                })
                .collect();
            Individual::from_genes(problem, genes)
        })
        .collect();
    evaluate_all(problem, &mut pop, settings.parallel);
    let mut evaluations = n;
    survive(&mut pop, n);

    let p_mut = settings.mutation_probability.unwrap_or(1.0 / vars.len() as f64);
    for _ in 0..settings.generations {
        // Q_t: binary crowded tournament, SBX, polynomial mutation, repair
        let mut offspring = Vec::with_capacity(n + 1);
        while offspring.len() < n {
            let a = tournament(&mut rng, &pop);
            let b = tournament(&mut rng, &pop);
            let (mut c1, mut c2) = (pop[a].genes.clone(), pop[b].genes.clone());
            if rng.random::<f64>() < settings.crossover_probability {
                for (j, v) in vars.iter().enumerate() {
                    if rng.random::<f64>() < settings.crossover_per_variable {
                        let (lo, hi) = v.gene_range();
                        (c1[j], c2[j]) =
                            sbx_pair(&mut rng, c1[j], c2[j], lo, hi, settings.crossover_eta);
                    }
                }
            }
            for child in [c1, c2] {
                if offspring.len() == n {
                    break;
                }
                let genes = vars
                    .iter()
                    .zip(child)
                    .map(|(v, g)| {
                        let (lo, hi) = v.gene_range();
                        let g = if rng.random::<f64>() < p_mut {
                            polynomial_mutation(&mut rng, g, lo, hi, settings.mutation_eta)
                        } else {
                            g
                        };
                        v.repair_gene(g)
                    })
                    .collect();
                offspring.push(Individual::from_genes(problem, genes));
            }
        }
        evaluate_all(problem, &mut offspring, settings.parallel);
        evaluations += offspring.len();
        // R_t = P_t ∪ Q_t → P_{t+1}: fill by fronts, the last front by crowding distance
        pop.append(&mut offspring);
        survive(&mut pop, n);
    }
    Ok(Population { members: pop, evaluations, generations: settings.generations })
}

/// Evaluates every member, in parallel when asked.
pub(crate) fn evaluate_all<P: Problem + ?Sized>(
    problem: &P,
    members: &mut [Individual],
    parallel: bool,
) {
    if parallel {
        members.par_iter_mut().for_each(|m| m.evaluate(problem));
    } else {
        members.iter_mut().for_each(|m| m.evaluate(problem));
    }
}

/// Binary tournament by the crowded-comparison operator; a full tie is decided at random.
fn tournament(rng: &mut ChaCha8Rng, pop: &[Individual]) -> usize {
    let a = rng.random_range(0..pop.len());
    let b = rng.random_range(0..pop.len());
    match crowded_cmp(pop[a].rank, pop[a].crowding, pop[b].rank, pop[b].crowding) {
        std::cmp::Ordering::Less => a,
        std::cmp::Ordering::Greater => b,
        std::cmp::Ordering::Equal => {
            if rng.random::<f64>() < 0.5 {
                a
            } else {
                b
            }
        }
    }
}

/// Sets rank and crowding of every member (constrained non-dominated sort), keeps the best
/// `keep` by the crowded-comparison order and sorts them in that order.
pub(crate) fn survive(members: &mut Vec<Individual>, keep: usize) {
    let f: Vec<&[f64]> = members.iter().map(|m| m.f.as_slice()).collect();
    let v: Vec<f64> = members.iter().map(|m| m.violation).collect();
    let fronts = non_dominated_sort(&f, &v);
    let mut rank = vec![0usize; members.len()];
    let mut crowd = vec![0.0f64; members.len()];
    for (r, front) in fronts.iter().enumerate() {
        // infeasible fronts are ordered by violation; crowding only matters among feasible ones
        let d = crowding_distance(&f, front);
        for (&i, di) in front.iter().zip(d) {
            rank[i] = r;
            crowd[i] = di;
        }
    }
    drop(f);
    for (i, m) in members.iter_mut().enumerate() {
        m.rank = rank[i];
        m.crowding = crowd[i];
    }
    // stable: equal keys keep their order, so the result is deterministic
    members.sort_by(|a, b| crowded_cmp(a.rank, a.crowding, b.rank, b.crowding));
    members.truncate(keep);
}
