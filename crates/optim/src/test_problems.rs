//! Standard test problems with known Pareto fronts, for tests and benchmarks:
//! ZDT1–ZDT3 (Zitzler, Deb & Thiele 2000, Evolutionary Computation 8(2)) and BNH
//! (Binh & Korn 1997; Deb 2001, "Multi-objective optimization using evolutionary algorithms").

use crate::{Problem, Variable};

/// ZDT1: `f₁ = x₁`, `g = 1 + 9 Σ_{i≥2} x_i/(n−1)`, `f₂ = g(1 − √(f₁/g))`, `x ∈ [0,1]ⁿ`.
/// Front: `f₂ = 1 − √f₁`, `f₁ ∈ [0, 1]`.
#[derive(Debug, Clone)]
pub struct Zdt1 {
    vars: Vec<Variable>,
}
/// ZDT2: as ZDT1 with `f₂ = g(1 − (f₁/g)²)`. Front: `f₂ = 1 − f₁²`.
#[derive(Debug, Clone)]
pub struct Zdt2 {
    vars: Vec<Variable>,
}
/// ZDT3: as ZDT1 with `f₂ = g(1 − √(f₁/g) − (f₁/g) sin 10πf₁)`; disconnected front.
#[derive(Debug, Clone)]
pub struct Zdt3 {
    vars: Vec<Variable>,
}

macro_rules! zdt {
    ($t:ident, $h:expr) => {
        impl $t {
            /// The problem with `n` variables (30 in the original).
            pub fn new(n: usize) -> Self {
                $t { vars: vec![Variable::real(0.0, 1.0); n.max(2)] }
            }
        }
        impl Problem for $t {
            fn variables(&self) -> &[Variable] {
                &self.vars
            }
            fn n_obj(&self) -> usize {
                2
            }
            fn evaluate(&self, x: &[f64], f: &mut [f64], _g: &mut [f64]) {
                let n = x.len();
                let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (n - 1) as f64;
                let h: fn(f64, f64) -> f64 = $h;
                f[0] = x[0];
                f[1] = g * h(x[0], g);
            }
        }
    };
}
zdt!(Zdt1, |f1, g| 1.0 - (f1 / g).sqrt());
zdt!(Zdt2, |f1, g| 1.0 - (f1 / g).powi(2));
zdt!(Zdt3, |f1, g| 1.0 - (f1 / g).sqrt() - (f1 / g) * (10.0 * std::f64::consts::PI * f1).sin());

/// BNH: `f₁ = 4x₁² + 4x₂²`, `f₂ = (x₁−5)² + (x₂−5)²`, `x₁ ∈ [0,5]`, `x₂ ∈ [0,3]`, subject to
/// `(x₁−5)² + x₂² ≤ 25` and `(x₁−8)² + (x₂+3)² ≥ 7.7`. Front: `x₁ = x₂ ∈ [0,3]`, then
/// `x₂ = 3`, `x₁ ∈ [3,5]`.
#[derive(Debug, Clone)]
pub struct Bnh {
    vars: Vec<Variable>,
}

impl Default for Bnh {
    fn default() -> Self {
        Bnh { vars: vec![Variable::real(0.0, 5.0), Variable::real(0.0, 3.0)] }
    }
}

impl Problem for Bnh {
    fn variables(&self) -> &[Variable] {
        &self.vars
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_con(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64], g: &mut [f64]) {
        let (a, b) = (x[0], x[1]);
        f[0] = 4.0 * a * a + 4.0 * b * b;
        f[1] = (a - 5.0).powi(2) + (b - 5.0).powi(2);
        g[0] = (a - 5.0).powi(2) + b * b - 25.0;
        g[1] = 7.7 - (a - 8.0).powi(2) - (b + 3.0).powi(2);
    }
}
