//! Backward pass: gradient of the squared error E = Σₚ (yₚ − oₚ)² (seed 000 Eqs. 12–13)
//! with respect to every premise parameter, by the chain rule through layers 5 → 1
//! (docs/theory/anfis.md Eqs. 9–11).

use super::data::Dataset;
use super::error::AnfisError;
use super::forward::Workspace;
use super::model::Anfis;

/// Buffers for [`premise_gradient`], sized once per model structure.
#[derive(Debug, Clone)]
pub struct GradWorkspace {
    fwd: Workspace,
    /// ∂μ/∂θ per MF, `3` slots each (bell a, b, c or Gaussian c, σ).
    dmu: Vec<f64>,
    /// ∂E/∂μ per MF for the current sample.
    de_dmu: Vec<f64>,
    /// Offset of each MF's first parameter in the flat premise vector.
    param_offset: Vec<usize>,
}

impl GradWorkspace {
    /// Buffers for `model`.
    pub fn new(model: &Anfis) -> Self {
        let mut param_offset = Vec::with_capacity(model.n_mfs());
        let mut k = 0;
        for mf in model.mfs() {
            param_offset.push(k);
            k += mf.n_params();
        }
        GradWorkspace {
            fwd: Workspace::new(model),
            dmu: vec![0.0; 3 * model.n_mfs()],
            de_dmu: vec![0.0; model.n_mfs()],
            param_offset,
        }
    }
}

/// Writes ∂E/∂α for every premise parameter α (layout of [`Anfis::premise_params`]) into
/// `grad` and returns E = Σₚ (yₚ − oₚ)² (output unit squared).
///
/// Per sample: ∂E/∂o = −2(y − o); ∂o/∂wᵢ = (fᵢ − o)/Σw; ∂wᵢ/∂μⱼ = Πₖ≠ⱼ μₖ (product t-norm);
/// ∂μ/∂α from [`super::MembershipFunction::eval_with_grad`]. Samples where no rule fires
/// contribute to E but not to the gradient.
pub fn premise_gradient(
    model: &Anfis,
    data: &Dataset,
    ws: &mut GradWorkspace,
    grad: &mut [f64],
) -> Result<f64, AnfisError> {
    model.check_columns(data)?;
    if grad.len() != model.n_premise_params() {
        return Err(AnfisError::Shape(format!(
            "gradient buffer of {} for {} premise parameters",
            grad.len(),
            model.n_premise_params()
        )));
    }
    grad.fill(0.0);
    let n = model.inputs().len();
    let mut sse = 0.0;
    for (x, y) in data.rows() {
        // layer 1 grades and their parameter derivatives
        let mut k = 0;
        for (inp, &v) in model.inputs().iter().zip(x) {
            for mf in &inp.mfs {
                let g = ws.dmu.get_mut(3 * k..3 * k + 3).unwrap_or_default();
                let mu = mf.eval_with_grad(v, g);
                if let Some(m) = ws.fwd.mu.get_mut(k) {
                    *m = mu;
                }
                k += 1;
            }
        }
        // layers 2–5
        let mut sw = 0.0;
        let mut swf = 0.0;
        for ((rule, w), f) in model.rules().iter().zip(ws.fwd.w.iter_mut()).zip(ws.fwd.f.iter_mut())
        {
            let mut wi = 1.0;
            for (&m, off) in rule.antecedent.iter().zip(&ws.fwd.mf_offset) {
                wi *= ws.fwd.mu.get(off + m).copied().unwrap_or(0.0);
            }
            let (p, s) = rule.consequent.split_at(n);
            let mut fi = s.first().copied().unwrap_or(0.0);
            for (pj, xj) in p.iter().zip(x) {
                fi += pj * xj;
            }
            *w = wi;
            *f = fi;
            sw += wi;
            swf += wi * fi;
        }
        if sw <= 0.0 {
            let r = model.n_rules() as f64;
            let o = ws.fwd.f.iter().sum::<f64>() / r;
            sse += (y - o).powi(2);
            continue;
        }
        let o = swf / sw;
        let e = y - o;
        sse += e * e;
        // ∂E/∂μ accumulated over the rules that use each MF
        ws.de_dmu.fill(0.0);
        for (rule, &fi) in model.rules().iter().zip(&ws.fwd.f) {
            let g_w = -2.0 * e * (fi - o) / sw;
            for (j, (&m, off)) in rule.antecedent.iter().zip(&ws.fwd.mf_offset).enumerate() {
                // Πₖ≠ⱼ μₖ, recomputed (not wᵢ/μⱼ) so that μⱼ = 0 is handled
                let mut others = 1.0;
                for (k2, (&m2, off2)) in rule.antecedent.iter().zip(&ws.fwd.mf_offset).enumerate() {
                    if k2 != j {
                        others *= ws.fwd.mu.get(off2 + m2).copied().unwrap_or(0.0);
                    }
                }
                if let Some(d) = ws.de_dmu.get_mut(off + m) {
                    *d += g_w * others;
                }
            }
        }
        // ∂E/∂α = ∂E/∂μ · ∂μ/∂α
        for (k, mf) in model.mfs().enumerate() {
            let d = ws.de_dmu.get(k).copied().unwrap_or(0.0);
            let base = ws.param_offset.get(k).copied().unwrap_or(0);
            for q in 0..mf.n_params() {
                if let (Some(gq), Some(dq)) = (grad.get_mut(base + q), ws.dmu.get(3 * k + q)) {
                    *gq += d * dq;
                }
            }
        }
    }
    Ok(sse)
}
