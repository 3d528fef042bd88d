//! The first-order Takagi–Sugeno model: input variables with their membership functions,
//! and rules "if x₁ is A₁ and … then f = p·x + s" (seed 000 §4, Jang 1993).

use super::error::AnfisError;
use super::membership::MembershipFunction;
use serde::{Deserialize, Serialize};

/// One input of the model: its name, the data range it was identified on, and its
/// membership functions (layer 1 nodes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputVariable {
    /// Column name.
    pub name: String,
    /// (min, max) of the training data of this input, input unit.
    pub range: [f64; 2],
    /// Membership functions; rules refer to them by index.
    pub mfs: Vec<MembershipFunction>,
}

/// One rule: the index of a membership function per input (antecedent) and the linear
/// consequent f = Σⱼ pⱼ xⱼ + s, stored as `[p₁, …, pₙ, s]` (output unit per input unit,
/// output unit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rule {
    /// Membership-function index per input.
    pub antecedent: Vec<usize>,
    /// Consequent coefficients `[p₁, …, pₙ, s]`.
    pub consequent: Vec<f64>,
}

/// A first-order Takagi–Sugeno fuzzy model (ANFIS): five layers, product t-norm,
/// normalised firing strengths, linear consequents (docs/theory/anfis.md Eqs. 1–5).
///
/// Invariants (checked by [`Anfis::new`] and on loading a model file): every rule has one
/// antecedent index per input, each in range, and `n_inputs + 1` finite consequents; every
/// membership function has finite parameters and positive width.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "AnfisRaw")]
pub struct Anfis {
    inputs: Vec<InputVariable>,
    output: String,
    rules: Vec<Rule>,
    #[serde(skip)]
    input_names: Vec<String>,
}

#[derive(Deserialize)]
struct AnfisRaw {
    inputs: Vec<InputVariable>,
    output: String,
    rules: Vec<Rule>,
}

impl TryFrom<AnfisRaw> for Anfis {
    type Error = AnfisError;
    fn try_from(r: AnfisRaw) -> Result<Self, AnfisError> {
        Anfis::new(r.inputs, r.output, r.rules)
    }
}

impl Anfis {
    /// Builds a model and checks its invariants.
    pub fn new(
        inputs: Vec<InputVariable>,
        output: String,
        rules: Vec<Rule>,
    ) -> Result<Self, AnfisError> {
        let n = inputs.len();
        if n == 0 {
            return Err(AnfisError::InvalidModel("no inputs".into()));
        }
        if rules.is_empty() {
            return Err(AnfisError::InvalidModel("no rules".into()));
        }
        for inp in &inputs {
            if inp.mfs.is_empty() {
                return Err(AnfisError::InvalidModel(format!(
                    "input '{}' has no membership functions",
                    inp.name
                )));
            }
            if let Some(k) = inp.mfs.iter().position(|m| !m.is_valid()) {
                return Err(AnfisError::InvalidModel(format!(
                    "input '{}', membership function {}: non-finite parameter or width ≤ 0",
                    inp.name,
                    k + 1
                )));
            }
        }
        for (r, rule) in rules.iter().enumerate() {
            if rule.antecedent.len() != n || rule.consequent.len() != n + 1 {
                return Err(AnfisError::InvalidModel(format!(
                    "rule {}: {} antecedents and {} consequents, expected {} and {}",
                    r + 1,
                    rule.antecedent.len(),
                    rule.consequent.len(),
                    n,
                    n + 1
                )));
            }
            for (inp, &m) in inputs.iter().zip(&rule.antecedent) {
                if m >= inp.mfs.len() {
                    return Err(AnfisError::InvalidModel(format!(
                        "rule {}: membership function {} of input '{}' does not exist (it has {})",
                        r + 1,
                        m + 1,
                        inp.name,
                        inp.mfs.len()
                    )));
                }
            }
            if rule.consequent.iter().any(|v| !v.is_finite()) {
                return Err(AnfisError::InvalidModel(format!(
                    "rule {}: non-finite consequent",
                    r + 1
                )));
            }
        }
        let input_names = inputs.iter().map(|i| i.name.clone()).collect();
        Ok(Anfis { inputs, output, rules, input_names })
    }

    /// The input variables.
    pub fn inputs(&self) -> &[InputVariable] {
        &self.inputs
    }
    /// The rules.
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }
    /// The output's name.
    pub fn output(&self) -> &str {
        &self.output
    }
    /// Number of rules.
    pub fn n_rules(&self) -> usize {
        self.rules.len()
    }
    /// Number of linear consequent parameters, rules × (inputs + 1).
    pub fn n_consequent_params(&self) -> usize {
        self.rules.len() * (self.inputs.len() + 1)
    }
    /// Total number of membership functions over all inputs.
    pub fn n_mfs(&self) -> usize {
        self.inputs.iter().map(|i| i.mfs.len()).sum()
    }
    /// Number of premise (membership-function) parameters.
    pub fn n_premise_params(&self) -> usize {
        self.mfs().map(|m| m.n_params()).sum()
    }
    /// All membership functions, input by input.
    pub fn mfs(&self) -> impl Iterator<Item = &MembershipFunction> {
        self.inputs.iter().flat_map(|i| i.mfs.iter())
    }

    /// Premise parameters, input by input, MF by MF, in [`MembershipFunction::params`] order.
    pub fn premise_params(&self) -> Vec<f64> {
        let mut v = vec![0.0; self.n_premise_params()];
        let mut k = 0;
        for mf in self.mfs() {
            let n = mf.n_params();
            if let Some(s) = v.get_mut(k..k + n) {
                mf.params(s);
            }
            k += n;
        }
        v
    }

    /// Sets the premise parameters (layout of [`Anfis::premise_params`]). Widths are kept
    /// positive. Errors when `p` has the wrong length.
    pub fn set_premise_params(&mut self, p: &[f64]) -> Result<(), AnfisError> {
        if p.len() != self.n_premise_params() {
            return Err(AnfisError::Shape(format!(
                "{} premise parameters given, model has {}",
                p.len(),
                self.n_premise_params()
            )));
        }
        let mut k = 0;
        for mf in self.inputs.iter_mut().flat_map(|i| i.mfs.iter_mut()) {
            let n = mf.n_params();
            if let Some(s) = p.get(k..k + n) {
                mf.set_params(s);
            }
            k += n;
        }
        Ok(())
    }

    /// Consequent parameters, rule by rule `[p₁ … pₙ s]`.
    pub fn consequent_params(&self) -> Vec<f64> {
        self.rules.iter().flat_map(|r| r.consequent.iter().copied()).collect()
    }

    /// Sets the consequent parameters (layout of [`Anfis::consequent_params`]).
    pub fn set_consequent_params(&mut self, theta: &[f64]) -> Result<(), AnfisError> {
        if theta.len() != self.n_consequent_params() {
            return Err(AnfisError::Shape(format!(
                "{} consequent parameters given, model has {}",
                theta.len(),
                self.n_consequent_params()
            )));
        }
        if theta.iter().any(|v| !v.is_finite()) {
            return Err(AnfisError::LeastSquares("non-finite consequent parameters".into()));
        }
        let per = self.inputs.len() + 1;
        for (rule, c) in self.rules.iter_mut().zip(theta.chunks_exact(per)) {
            rule.consequent.copy_from_slice(c);
        }
        Ok(())
    }

    /// Mutable access for structure edits inside the crate (pruning); callers must keep
    /// the invariants.
    pub(crate) fn parts_mut(&mut self) -> (&mut Vec<InputVariable>, &mut Vec<Rule>) {
        (&mut self.inputs, &mut self.rules)
    }

    /// Offset of the first membership function of each input in the flat MF list.
    pub(crate) fn mf_offsets(&self) -> Vec<usize> {
        let mut off = Vec::with_capacity(self.inputs.len());
        let mut k = 0;
        for i in &self.inputs {
            off.push(k);
            k += i.mfs.len();
        }
        off
    }

    /// Renames the inputs' cached names after a structure edit.
    pub(crate) fn refresh(&mut self) {
        self.input_names = self.inputs.iter().map(|i| i.name.clone()).collect();
    }

    /// Input names in order.
    pub fn input_names(&self) -> &[String] {
        &self.input_names
    }

    /// Checks that a dataset's columns match this model's inputs, by name and order.
    pub fn check_columns(&self, data: &super::Dataset) -> Result<(), AnfisError> {
        if data.input_names() != self.input_names() {
            return Err(AnfisError::Shape(format!(
                "data inputs [{}] do not match the model's inputs [{}]",
                data.input_names().join(", "),
                self.input_names().join(", ")
            )));
        }
        Ok(())
    }
}
