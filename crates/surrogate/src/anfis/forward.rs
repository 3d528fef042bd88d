//! Forward pass, layers 1–5 (docs/theory/anfis.md Eqs. 1–5):
//! μ (layer 1) → wᵢ = Πⱼ μ (layer 2) → w̄ᵢ = wᵢ / Σw (layer 3) → w̄ᵢ fᵢ (layer 4) → Σ (layer 5).

use super::model::Anfis;

/// Largest number of membership functions whose grades [`Anfis::eval`] keeps on the stack;
/// larger models recompute grades per rule (still without allocating).
pub const STACK_MFS: usize = 64;
/// Largest number of inputs handled by the stack path of [`Anfis::eval`].
pub const STACK_INPUTS: usize = 16;

/// Buffers for forward passes over many samples, sized once for a model.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// Offset of each input's first MF in `mu`.
    pub(crate) mf_offset: Vec<usize>,
    /// Layer-1 grades, flat over all MFs.
    pub(crate) mu: Vec<f64>,
    /// Layer-2 firing strengths per rule.
    pub(crate) w: Vec<f64>,
    /// Rule outputs fᵢ.
    pub(crate) f: Vec<f64>,
}

impl Workspace {
    /// Buffers for `model`.
    pub fn new(model: &Anfis) -> Self {
        Workspace {
            mf_offset: model.mf_offsets(),
            mu: vec![0.0; model.n_mfs()],
            w: vec![0.0; model.n_rules()],
            f: vec![0.0; model.n_rules()],
        }
    }
}

impl Anfis {
    /// Output at `x` (one value per input, in input units); output unit. Allocation-free.
    ///
    /// o = Σᵢ wᵢ fᵢ / Σᵢ wᵢ (seed 000 Eq. 10). If no rule fires at all (every wᵢ underflows
    /// to 0, far outside the data), the plain mean of the rule outputs is returned. An `x`
    /// shorter than the model's inputs gives NaN.
    #[inline]
    pub fn eval(&self, x: &[f64]) -> f64 {
        let inputs = self.inputs();
        if x.len() < inputs.len() {
            return f64::NAN;
        }
        let xj = |j: usize| x.get(j).copied().unwrap_or(f64::NAN);
        let mut mu = [0.0f64; STACK_MFS];
        let mut off = [0usize; STACK_INPUTS];
        let on_stack = self.n_mfs() <= STACK_MFS && inputs.len() <= STACK_INPUTS;
        if on_stack {
            // layer 1: every grade once
            let mut k = 0;
            for (j, inp) in inputs.iter().enumerate() {
                off[j] = k; // ok: j < STACK_INPUTS checked above
                let v = xj(j);
                for mf in &inp.mfs {
                    mu[k] = mf.eval(v); // ok: k < n_mfs ≤ STACK_MFS
                    k += 1;
                }
            }
        }
        let (mut sw, mut swf, mut sf) = (0.0, 0.0, 0.0);
        for rule in self.rules() {
            // layer 2: product t-norm
            let mut w = 1.0;
            if on_stack {
                for (&m, &o) in rule.antecedent.iter().zip(&off) {
                    w *= mu[o + m]; // ok: antecedent indices validated by Anfis::new
                }
            } else {
                for (j, &m) in rule.antecedent.iter().enumerate() {
                    w *= inputs[j].mfs[m].eval(xj(j)); // ok: validated by Anfis::new
                }
            }
            // layer 4: f = p·x + s
            let (p, s) = rule.consequent.split_at(inputs.len());
            let mut f = s.first().copied().unwrap_or(0.0);
            for (pj, xv) in p.iter().zip(x) {
                f += pj * xv;
            }
            sw += w;
            swf += w * f;
            sf += f;
        }
        // layers 3 and 5
        if sw > 0.0 { swf / sw } else { sf / self.n_rules() as f64 }
    }

    /// Layers 1–2 and rule outputs at `x` into `ws`; returns Σw. `ws` must come from
    /// [`Workspace::new`] for this model.
    pub(crate) fn fire(&self, x: &[f64], ws: &mut Workspace) -> f64 {
        let mut k = 0;
        for (inp, &v) in self.inputs().iter().zip(x) {
            for mf in &inp.mfs {
                if let Some(m) = ws.mu.get_mut(k) {
                    *m = mf.eval(v);
                }
                k += 1;
            }
        }
        let n = self.inputs().len();
        let mut sw = 0.0;
        for ((rule, w), f) in self.rules().iter().zip(ws.w.iter_mut()).zip(ws.f.iter_mut()) {
            let mut wi = 1.0;
            for (&m, off) in rule.antecedent.iter().zip(&ws.mf_offset) {
                wi *= ws.mu.get(off + m).copied().unwrap_or(0.0);
            }
            let (p, s) = rule.consequent.split_at(n);
            let mut fi = s.first().copied().unwrap_or(0.0);
            for (pj, xj) in p.iter().zip(x) {
                fi += pj * xj;
            }
            *w = wi;
            *f = fi;
            sw += wi;
        }
        sw
    }

    /// Root-mean-square error of the model on `data`, output unit.
    pub fn rmse(&self, data: &super::Dataset) -> f64 {
        let n = data.n_samples();
        if n == 0 {
            return f64::NAN;
        }
        let sse: f64 = data.rows().map(|(x, y)| (y - self.eval(x)).powi(2)).sum();
        (sse / n as f64).sqrt()
    }
}

impl crate::Surrogate for Anfis {
    fn n_inputs(&self) -> usize {
        self.inputs().len()
    }
    fn input_names(&self) -> &[String] {
        Anfis::input_names(self)
    }
    fn output_name(&self) -> &str {
        self.output()
    }
    fn predict(&self, x: &[f64]) -> f64 {
        self.eval(x)
    }
}
