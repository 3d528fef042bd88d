//! Training an ANFIS surrogate (`exodyn anfis train`): the initial structure (grid partition,
//! subtractive clustering or fuzzy c-means, `exodyn_surrogate::anfis`), Jang's hybrid learning,
//! optional pruning of similar membership functions, and the training record of the model file.

use anyhow::Context;
use exodyn_surrogate::anfis::fcm::genfis3;
use exodyn_surrogate::anfis::file::TrainingInfo;
use exodyn_surrogate::anfis::prune::{PruneOptions, prune};
use exodyn_surrogate::anfis::subclust::genfis2;
use exodyn_surrogate::anfis::{
    Anfis, Dataset, GridOptions, LseMethod, MfKind, TrainOptions, grid_partition, train,
};

/// The initial structure of the rule base.
#[derive(Debug, Clone, PartialEq)]
pub enum Structure {
    /// Grid partition: membership functions per input (one value for all, or one per input).
    Grid(Vec<usize>),
    /// Subtractive clustering (genfis2) with this radius (fraction of each column's range).
    Clusters(f64),
    /// Fuzzy c-means (genfis3) with this many clusters, seeded.
    Fcm(usize),
}

/// Options of [`anfis_fit`] (the command line's defaults in [`Default`]).
#[derive(Debug, Clone)]
pub struct AnfisFitOptions {
    /// Initial structure (default: a grid of 3 membership functions per input).
    pub structure: Structure,
    /// Membership-function family (default bell).
    pub kind: MfKind,
    /// Training epochs (default 100).
    pub epochs: usize,
    /// Initial step size k of Jang's rule, premise-parameter units (default 0.01).
    pub step_size: f64,
    /// Least-squares method for the consequents (default normal equations).
    pub lse: LseMethod,
    /// Merge similar membership functions after training while the error stays within
    /// `prune_tolerance` (default off).
    pub prune: bool,
    /// Allowed relative rise of the (checking) error while pruning (default 0.1).
    pub prune_tolerance: f64,
    /// Seed of randomised steps (fuzzy c-means initialisation).
    pub seed: u64,
}

impl Default for AnfisFitOptions {
    fn default() -> Self {
        AnfisFitOptions {
            structure: Structure::Grid(vec![3]),
            kind: MfKind::Bell,
            epochs: 100,
            step_size: 0.01,
            lse: LseMethod::NormalEquations,
            prune: false,
            prune_tolerance: 0.1,
            seed: 0,
        }
    }
}

/// A trained model and how it was trained.
#[derive(Debug, Clone)]
pub struct AnfisFit {
    /// The model (of least checking error when checking data were given).
    pub model: Anfis,
    /// The training record of the model file.
    pub info: TrainingInfo,
    /// The structure in words, e.g. `grid 3 MFs per input`.
    pub structure: String,
    /// Epochs run.
    pub epochs_run: usize,
    /// 0-based epoch of the model kept.
    pub best_epoch: usize,
    /// One line per pruning step.
    pub pruning: Vec<String>,
}

/// Trains an ANFIS on `data` (checking data `check`: the model of least checking error is
/// kept); `source` names the data in errors.
pub fn anfis_fit(
    data: &Dataset,
    check: Option<&Dataset>,
    opts: &AnfisFitOptions,
    source: &str,
) -> anyhow::Result<AnfisFit> {
    let kind = opts.kind;
    let (mut model, structure) = match &opts.structure {
        Structure::Clusters(r) => {
            (genfis2(data, *r, kind)?, format!("subtractive clustering radius {r}"))
        }
        Structure::Fcm(c) => {
            (genfis3(data, *c, kind, opts.seed)?, format!("fuzzy c-means {c} clusters"))
        }
        Structure::Grid(mfs) => {
            let m = grid_partition(data, mfs, &GridOptions { kind, ..Default::default() })
                .with_context(|| format!("{source}: grid partition"))?;
            let s = mfs.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(",");
            (m, format!("grid {s} MFs per input"))
        }
    };
    let topts = TrainOptions {
        epochs: opts.epochs,
        step_size: opts.step_size,
        lse: opts.lse,
        ..Default::default()
    };
    let rep =
        train(&mut model, data, check, &topts).with_context(|| format!("training on {source}"))?;
    let mut pruning = Vec::new();
    if opts.prune {
        let popts = PruneOptions { tolerance: opts.prune_tolerance, ..Default::default() };
        for s in prune(&mut model, data, check, &topts, &popts)? {
            pruning.push(format!(
                "merge MFs {} and {} of '{}' (Jaccard {:.3}) → {} rules, error {:.6}: {}",
                s.merged[0] + 1,
                s.merged[1] + 1,
                s.input,
                s.similarity,
                s.rules,
                s.error,
                if s.accepted { "kept" } else { "rejected, stop" }
            ));
        }
    }
    let train_rmse = model.rmse(data);
    let check_rmse = check.map(|c| model.rmse(c));
    let info = TrainingInfo {
        structure: format!(
            "{structure} ({})",
            if matches!(kind, MfKind::Bell) { "bell" } else { "gaussian" }
        ),
        epochs: opts.epochs,
        n_train: data.n_samples(),
        n_check: check.map_or(0, Dataset::n_samples),
        train_rmse,
        check_rmse,
        seed: opts.seed,
        pruning: pruning.clone(),
    };
    Ok(AnfisFit {
        model,
        info,
        structure,
        epochs_run: rep.train_rmse.len(),
        best_epoch: rep.best_epoch,
        pruning,
    })
}
