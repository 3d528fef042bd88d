//! Training an ANFIS surrogate (`exodyn anfis train`): the initial structure (grid partition,
//! subtractive clustering or fuzzy c-means, `exodyn_surrogate::anfis`), Jang's hybrid learning,
//! optional pruning of similar membership functions, and the training record of the model file.

use anyhow::{Context, bail};
use exodyn_surrogate::anfis::fcm::genfis3;
use exodyn_surrogate::anfis::file::ModelFile;
use exodyn_surrogate::anfis::file::TrainingInfo;
use exodyn_surrogate::anfis::prune::{PruneOptions, prune};
use exodyn_surrogate::anfis::subclust::genfis2;
use exodyn_surrogate::anfis::{
    Anfis, Dataset, GridOptions, LseMethod, MfKind, TrainOptions, grid_partition, train,
};
use std::path::Path;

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

/// A CSV table: header names and numeric columns (every cell must parse as a finite number).
pub struct Table {
    /// Header names.
    pub names: Vec<String>,
    /// Columns, one per name.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// Reads `path`; rejects ragged rows and non-numeric or non-finite cells with the line
    /// number and column name.
    pub fn read(path: &Path) -> anyhow::Result<Table> {
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_path(path)
            .with_context(|| format!("cannot open {}", path.display()))?;
        let names: Vec<String> = rdr
            .headers()
            .with_context(|| format!("{}: cannot read the header row", path.display()))?
            .iter()
            .map(str::to_string)
            .collect();
        if names.iter().all(|n| n.is_empty()) {
            bail!(
                "{} is empty: a CSV needs a header row naming the columns, then one row per sample",
                path.display()
            );
        }
        let mut columns = vec![Vec::new(); names.len()];
        for rec in rdr.records() {
            let rec = rec.with_context(|| format!("{}: malformed CSV", path.display()))?;
            let line = rec.position().map(|p| p.line()).unwrap_or(0);
            for ((cell, col), name) in rec.iter().zip(columns.iter_mut()).zip(&names) {
                let v: f64 = cell.parse().map_err(|_| {
                    anyhow::anyhow!(
                        "{} line {line}, column '{name}': '{cell}' is not a number",
                        path.display()
                    )
                })?;
                if !v.is_finite() {
                    bail!(
                        "{} line {line}, column '{name}': {cell} is not finite; remove or fill that row",
                        path.display()
                    );
                }
                col.push(v);
            }
        }
        Ok(Table { names, columns })
    }

    /// The column called `name`, or an error listing the columns there are.
    pub fn column(&self, name: &str, path: &Path) -> anyhow::Result<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .and_then(|j| self.columns.get(j))
            .map(Vec::as_slice)
            .ok_or_else(|| {
                anyhow::anyhow!(
                    "{}: no column '{name}'; columns are: {}",
                    path.display(),
                    self.names.join(", ")
                )
            })
    }

    /// A dataset of the named inputs and output.
    pub fn dataset(&self, inputs: &[String], output: &str, path: &Path) -> anyhow::Result<Dataset> {
        let cols = inputs
            .iter()
            .map(|n| self.column(n, path).map(<[f64]>::to_vec))
            .collect::<anyhow::Result<Vec<_>>>()?;
        let y = self.column(output, path)?.to_vec();
        Dataset::from_columns(inputs.to_vec(), &cols, output.to_string(), y)
            .with_context(|| format!("{}: rejected", path.display()))
    }
}

/// Reads an ANFIS model file (JSON of `exodyn anfis train`); an unusable one names the file.
pub fn read_model(path: &Path) -> anyhow::Result<ModelFile> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    ModelFile::from_json(&text).with_context(|| format!("{} is not a usable model", path.display()))
}

/// Predictions of an ANFIS model file for the rows of a CSV (`exodyn anfis predict`).
#[derive(Debug, Clone)]
pub struct Prediction {
    /// The CSV: `time` (when the data has it), the model's inputs copied, the prediction
    /// column named after the model's output (its training unit).
    pub csv: String,
    /// Rows predicted.
    pub rows: usize,
    /// Smallest and largest prediction (output unit).
    pub range: (f64, f64),
    /// The model's output name.
    pub output: String,
}

/// Predicts with the model file `model_path` for the rows of the CSV `data` (columns named as
/// the model's inputs, in the training units).
pub fn anfis_predict(model_path: &Path, data: &Path) -> anyhow::Result<Prediction> {
    let mf = read_model(model_path)?;
    let model: &Anfis = &mf.model;
    let table = Table::read(data)?;
    let cols: Vec<&[f64]> =
        model.input_names().iter().map(|n| table.column(n, data)).collect::<anyhow::Result<_>>()?;
    let time = table.column("time", data).ok();
    let rows = table.columns.first().map_or(0, Vec::len);
    let mut out = String::new();
    let mut head: Vec<&str> = Vec::new();
    if time.is_some() {
        head.push("time");
    }
    head.extend(model.input_names().iter().map(String::as_str));
    if head.contains(&model.output()) {
        bail!("model output '{}' has the name of one of its inputs", model.output());
    }
    head.push(model.output());
    out.push_str(&head.join(","));
    out.push('\n');
    let mut x = vec![0.0; cols.len()];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..rows {
        for (xj, c) in x.iter_mut().zip(&cols) {
            *xj = c.get(i).copied().unwrap_or(f64::NAN);
        }
        let y = model.eval(&x);
        lo = lo.min(y);
        hi = hi.max(y);
        let mut cells: Vec<String> = Vec::with_capacity(head.len());
        if let Some(t) = time {
            cells.push(format!("{}", t.get(i).copied().unwrap_or(f64::NAN)));
        }
        cells.extend(x.iter().map(|v| format!("{v}")));
        cells.push(format!("{y}"));
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    Ok(Prediction { csv: out, rows, range: (lo, hi), output: model.output().to_string() })
}
