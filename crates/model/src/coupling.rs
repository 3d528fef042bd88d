//! Coordinate couplings: one coordinate of a model determined by others, as a mechanism ties
//! them (seed 001's ARGO reciprocal cable, OpenSim's `CoordinateCouplerConstraint`).
//!
//! A coupled model keeps all its coordinates, but the *dependent* coordinate of each coupling
//! follows from the *independent* ones; dynamics over the independent coordinates is in
//! `exodyn_dynamics::CoupledModel` (theory: docs/theory/coupling.md).

use crate::AxisFunction;

/// How the dependent coordinate follows from the others.
#[derive(Debug, Clone, PartialEq)]
pub enum CouplingLaw {
    /// `Σ_k a_k q_k = c` over the named coordinates, the dependent one among them with a
    /// non-zero coefficient (seed 001 Eq. 1, `θ6 − θ3 − 2 θp = 0`). Units: the coordinates'
    /// (rad or m); `c` in the same units.
    Linear {
        /// `(coordinate, a_k)` pairs; each coordinate once.
        terms: Vec<(String, f64)>,
        /// The constant `c`.
        constant: f64,
    },
    /// `q_dep = scale · f(q_ind)` (OpenSim's `CoordinateCouplerConstraint` with one independent
    /// coordinate and its `scale_factor`).
    Function {
        /// The independent coordinate.
        independent: String,
        /// `f` of the independent coordinate (rad or m to rad or m).
        function: AxisFunction,
        /// The scale factor (1 when the file gives none).
        scale: f64,
    },
}

/// One coupling of a model's coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingSpec {
    /// Name (for messages and `model show`).
    pub name: String,
    /// The coordinate that follows from the others.
    pub dependent: String,
    /// How it follows.
    pub law: CouplingLaw,
}

impl CouplingSpec {
    /// The coordinates the dependent one is computed from, in the order the law names them.
    pub fn independents(&self) -> Vec<&str> {
        match &self.law {
            CouplingLaw::Linear { terms, .. } => {
                terms.iter().map(|(n, _)| n.as_str()).filter(|n| *n != self.dependent).collect()
            }
            CouplingLaw::Function { independent, .. } => vec![independent.as_str()],
        }
    }

    /// One line for `model show`, e.g. `argo_cable: theta_p = 0.5·theta6 − 0.5·theta3`.
    pub fn describe(&self) -> String {
        match &self.law {
            CouplingLaw::Linear { terms, constant } => {
                let a_dep = terms
                    .iter()
                    .find(|(n, _)| *n == self.dependent)
                    .map(|(_, a)| *a)
                    .unwrap_or(f64::NAN);
                let mut rhs = String::new();
                for (n, a) in terms.iter().filter(|(n, _)| *n != self.dependent) {
                    let k = -a / a_dep;
                    let sign = if k < 0.0 { " − " } else { " + " };
                    if rhs.is_empty() {
                        rhs.push_str(if k < 0.0 { "−" } else { "" });
                    } else {
                        rhs.push_str(sign);
                    }
                    rhs.push_str(&format!("{}·{n}", fmt_num(k.abs())));
                }
                let c = constant / a_dep;
                if c != 0.0 {
                    rhs.push_str(&format!(
                        " {} {}",
                        if c < 0.0 { "−" } else { "+" },
                        fmt_num(c.abs())
                    ));
                }
                format!("{}: {} = {} (linear)", self.name, self.dependent, rhs)
            }
            CouplingLaw::Function { independent, function, scale } => {
                let kind = match function {
                    AxisFunction::Constant(_) => "constant",
                    AxisFunction::Linear { .. } => "linear function",
                    AxisFunction::NaturalCubicSpline(_) => "natural cubic spline",
                    AxisFunction::SimmSpline(_) => "SimmSpline",
                    AxisFunction::PiecewiseLinear(_) => "piecewise-linear function",
                    AxisFunction::Multiplier { .. } => "multiplier function",
                };
                let s =
                    if *scale == 1.0 { String::new() } else { format!("{} · ", fmt_num(*scale)) };
                format!("{}: {} = {s}f({independent}) ({kind})", self.name, self.dependent)
            }
        }
    }
}

fn fmt_num(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() { "0".into() } else { s.to_string() }
}

#[cfg(test)]
#[path = "tests/coupling_unit.rs"]
mod tests;
