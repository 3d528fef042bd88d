//! Fitting response surfaces to a table of design points (`exodyn rsm fit`): one model per
//! output column, a polynomial by QR least squares (with an optional Box-Cox or Yeo-Johnson
//! output transformation) or a Kriging surface (`exodyn_surrogate`), collected in a
//! [`ModelFile`].

use anyhow::{Context, bail};
use exodyn_surrogate::kriging::{KrigingSettings, fit_kriging};
use exodyn_surrogate::rsm::{
    LambdaMethod, ModelFile, ModelKind, SurrogateModel, TransformKind, TransformSpec,
    fit_response_surface_transformed, parse_terms,
};

use crate::UsageError;

/// Reads the named numeric columns of a CSV text; `source` names it in errors.
pub fn read_columns(text: &str, source: &str, columns: &[String]) -> anyhow::Result<Vec<Vec<f64>>> {
    let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
    let headers: Vec<String> = rdr
        .headers()
        .with_context(|| format!("{source}: cannot read the header row"))?
        .iter()
        .map(String::from)
        .collect();
    if headers.iter().all(|h| h.is_empty()) {
        bail!(
            "{source} is empty: a CSV of design points needs a header row naming the columns, then one row per point"
        );
    }
    let idx: Vec<usize> = columns
        .iter()
        .map(|c| {
            headers.iter().position(|h| h == c).ok_or_else(|| {
                anyhow::anyhow!("{source}: no column {c:?}; the columns are {}", headers.join(","))
            })
        })
        .collect::<anyhow::Result<_>>()?;
    let mut rows = Vec::new();
    for (i, rec) in rdr.records().enumerate() {
        let line = i + 2;
        let rec = rec.with_context(|| format!("{source}, line {line}: malformed CSV record"))?;
        let mut row = Vec::with_capacity(idx.len());
        for (&j, name) in idx.iter().zip(columns) {
            let cell = rec.get(j).unwrap_or("");
            if cell.is_empty() {
                bail!(
                    "{source}, line {line}, column {name}: empty cell; fill in the design point's result or delete the row"
                );
            }
            let v: f64 = cell.parse().map_err(|_| {
                anyhow::anyhow!("{source}, line {line}, column {name}: {cell:?} is not a number")
            })?;
            if !v.is_finite() {
                bail!("{source}, line {line}, column {name}: {cell} is not finite");
            }
            row.push(v);
        }
        rows.push(row);
    }
    if rows.is_empty() {
        bail!("{source}: no data rows");
    }
    Ok(rows)
}

/// Parses `--transform`, `--lambda` and `--lambda-method`.
pub fn parse_transform(
    transform: &str,
    lambda: Option<f64>,
    method: &str,
) -> Result<TransformSpec, UsageError> {
    let kind = match transform {
        "none" => TransformKind::None,
        "box-cox" => TransformKind::BoxCox,
        "yeo-johnson" => TransformKind::YeoJohnson,
        other => {
            return Err(UsageError(format!(
                "--transform {other}: use none, box-cox or yeo-johnson"
            )));
        }
    };
    let method = match method {
        "marginal" => LambdaMethod::Marginal,
        "regression" => LambdaMethod::Regression,
        other => {
            return Err(UsageError(format!("--lambda-method {other}: use marginal or regression")));
        }
    };
    if let Some(l) = lambda {
        if kind == TransformKind::None {
            return Err(UsageError("--lambda needs --transform box-cox or yeo-johnson".into()));
        }
        if !l.is_finite() {
            return Err(UsageError(format!("--lambda {l} is not a finite number")));
        }
    }
    Ok(TransformSpec { kind, lambda, method })
}

/// Most design points a Kriging fit takes unless its caller allows more (`rsm fit
/// --allow-large`): the fit's cost grows with the cube of the points (360 points took 18 s per
/// output, 748 over 300 s).
pub const KRIGING_POINTS: usize = 300;

/// Refuses a Kriging fit to more than [`KRIGING_POINTS`] design points of the CSV `text`
/// (its data rows: non-empty lines after the header) unless `allow_large`; `source` names the
/// file in the message.
pub fn check_kriging_size(
    text: &str,
    source: &str,
    model: &str,
    allow_large: bool,
) -> anyhow::Result<()> {
    let points = text.lines().filter(|l| !l.trim().is_empty()).count().saturating_sub(1);
    if model == "kriging" && points > KRIGING_POINTS && !allow_large {
        anyhow::bail!(
            "{source}: {points} design points for Kriging, whose fit costs grow with the cube of the points (about 18 s per output at 360 points, over 300 s at 748): fit --model quadratic, or a subset of at most {KRIGING_POINTS} points, or pass --allow-large"
        );
    }
    Ok(())
}

/// Fits the models of `outputs` over `inputs` on the rows of `text` (no output transformation).
pub fn fit_all(
    text: &str,
    source: &str,
    inputs: &[String],
    outputs: &[String],
    model: &str,
    terms: Option<&str>,
) -> anyhow::Result<ModelFile> {
    fit_all_with(text, source, inputs, outputs, model, terms, &TransformSpec::default())
}

/// Fits the models of `outputs` over `inputs` on the rows of `text`, polynomial surfaces with
/// the output transformation `spec`.
pub fn fit_all_with(
    text: &str,
    source: &str,
    inputs: &[String],
    outputs: &[String],
    model: &str,
    terms: Option<&str>,
    spec: &TransformSpec,
) -> anyhow::Result<ModelFile> {
    for name in outputs {
        if inputs.contains(name) {
            return Err(
                UsageError(format!("{name} is named both as an input and an output")).into()
            );
        }
    }
    let all: Vec<String> = inputs.iter().chain(outputs).cloned().collect();
    let rows = read_columns(text, source, &all)?;
    let k = inputs.len();
    let x: Vec<Vec<f64>> = rows.iter().map(|r| r[..k].to_vec()).collect();
    let y: Vec<Vec<f64>> = rows.iter().map(|r| r[k..].to_vec()).collect();
    let kind = match model {
        "linear" => Some(ModelKind::Linear),
        "interactions" => Some(ModelKind::Interactions),
        "quadratic" => Some(ModelKind::Quadratic),
        "terms" => {
            let t = terms
                .ok_or_else(|| UsageError("--model terms needs --terms \"1,P1,...\"".into()))?;
            Some(ModelKind::Terms(parse_terms(t, inputs).map_err(|e| UsageError(e.to_string()))?))
        }
        "kriging" if spec.kind != TransformKind::None => {
            return Err(UsageError(
                "--transform applies to polynomial models only (not --model kriging)".into(),
            )
            .into());
        }
        "kriging" => None,
        other => {
            return Err(UsageError(format!(
                "--model {other}: use linear, interactions, quadratic, terms or kriging"
            ))
            .into());
        }
    };
    let mut models = Vec::new();
    for (j, name) in outputs.iter().enumerate() {
        let yj: Vec<f64> = y.iter().map(|r| r[j]).collect();
        let m = match &kind {
            Some(kind) => SurrogateModel::Polynomial(Box::new(
                fit_response_surface_transformed(&x, &yj, inputs, name, kind, spec)
                    .with_context(|| format!("{source}: fitting {name}"))?,
            )),
            None => SurrogateModel::Kriging(Box::new(
                fit_kriging(&x, &yj, inputs, name, &KrigingSettings::default())
                    .with_context(|| format!("{source}: fitting {name}"))?,
            )),
        };
        models.push(m);
    }
    Ok(ModelFile::new(inputs.to_vec(), x, y, models)?)
}
