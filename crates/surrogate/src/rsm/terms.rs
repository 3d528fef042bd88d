//! Polynomial terms: monomials `Π_k z_k^{e_k}` in the coded inputs z.

use super::RsmError;

/// One monomial: a list of (input index, power ≥ 1); empty = the intercept.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Term {
    /// Factors (input index, power), sorted by input index.
    pub factors: Vec<(usize, u32)>,
}

impl Term {
    /// The intercept.
    pub fn intercept() -> Self {
        Term { factors: Vec::new() }
    }
    /// Value at the coded point `z`.
    #[inline]
    pub fn eval(&self, z: &[f64]) -> f64 {
        let mut v = 1.0;
        for &(k, p) in &self.factors {
            v *= z.get(k).copied().unwrap_or(f64::NAN).powi(p as i32);
        }
        v
    }
    /// Total degree.
    pub fn degree(&self) -> u32 {
        self.factors.iter().map(|f| f.1).sum()
    }
    /// Name such as `1`, `P1`, `P1*P5`, `P1^2`.
    pub fn name(&self, inputs: &[String]) -> String {
        if self.factors.is_empty() {
            return "1".into();
        }
        let part = |&(k, p): &(usize, u32)| {
            let n = inputs.get(k).cloned().unwrap_or_else(|| format!("x{k}"));
            if p == 1 { n } else { format!("{n}^{p}") }
        };
        self.factors.iter().map(part).collect::<Vec<_>>().join("*")
    }
}

/// Which polynomial.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ModelKind {
    /// `β₀ + Σ βᵢ zᵢ`.
    Linear,
    /// Linear + all two-factor interactions `zᵢ zⱼ`.
    Interactions,
    /// Interactions + all squares `zᵢ²` (full second order).
    Quadratic,
    /// A user list of terms.
    Terms(Vec<Term>),
}

/// The terms of a model kind in `k` inputs: intercept, linear, interactions (i<j), squares.
pub fn build_terms(kind: &ModelKind, k: usize) -> Vec<Term> {
    if let ModelKind::Terms(t) = kind {
        return t.clone();
    }
    let mut t = vec![Term::intercept()];
    t.extend((0..k).map(|i| Term { factors: vec![(i, 1)] }));
    if matches!(kind, ModelKind::Interactions | ModelKind::Quadratic) {
        for i in 0..k {
            for j in (i + 1)..k {
                t.push(Term { factors: vec![(i, 1), (j, 1)] });
            }
        }
    }
    if matches!(kind, ModelKind::Quadratic) {
        t.extend((0..k).map(|i| Term { factors: vec![(i, 2)] }));
    }
    t
}

/// Parses a comma-separated term list such as `1,P1,P5,P1*P5,P1^2` over the named inputs.
pub fn parse_terms(text: &str, inputs: &[String]) -> Result<Vec<Term>, RsmError> {
    let mut out: Vec<Term> = Vec::new();
    for raw in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let bad = |reason: String| RsmError::BadTerm { text: raw.to_string(), reason };
        if raw == "1" {
            out.push(Term::intercept());
            continue;
        }
        let mut factors: Vec<(usize, u32)> = Vec::new();
        for f in raw.split('*').map(str::trim) {
            let (name, pow) = match f.split_once('^') {
                Some((n, p)) => {
                    let p: u32 = p
                        .trim()
                        .parse()
                        .map_err(|_| bad(format!("power {p:?} is not a whole number")))?;
                    (n.trim(), p)
                }
                None => (f, 1),
            };
            if pow == 0 || pow > 10 {
                return Err(bad("powers must be 1 … 10".into()));
            }
            let k = inputs.iter().position(|i| i == name).ok_or_else(|| {
                bad(format!("{name:?} is not an input (inputs: {})", inputs.join(",")))
            })?;
            match factors.iter_mut().find(|(j, _)| *j == k) {
                Some(e) => e.1 += pow,
                None => factors.push((k, pow)),
            }
        }
        factors.sort_unstable();
        let t = Term { factors };
        if out.contains(&t) {
            return Err(bad("term listed twice".into()));
        }
        out.push(t);
    }
    if out.is_empty() {
        return Err(RsmError::BadTerm { text: text.into(), reason: "no terms".into() });
    }
    Ok(out)
}
