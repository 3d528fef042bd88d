//! Designs of experiments: two-level full and fractional factorials, central composite designs,
//! Box–Behnken designs and maximin Latin hypercubes, in coded units (−1 … +1 between a factor's
//! bounds) and natural units, and CSV tables ready for an FE tool to fill in.
//! docs/theory/rsm-nsga2.md §1.

pub mod bbd;
pub mod ccd;
pub mod error;
pub mod factorial;
pub mod hull;
pub mod lhs;
pub mod region;

pub use bbd::box_behnken;
pub use ccd::{Alpha, CcdKind, central_composite};
pub use error::DoeError;
pub use factorial::{fractional_factorial, full_factorial, parse_generators};
pub use hull::in_convex_hull;
pub use lhs::maximin_lhs;
pub use region::DesignRegion;

/// The most centre points a CCD or Box–Behnken design takes (replicates of the centre beyond a
/// few dozen add nothing to the fit; this bounds the allocation a mistyped count asks for).
pub const MAX_CENTER_POINTS: usize = 10_000;

/// Rejects a centre-point count above [`MAX_CENTER_POINTS`].
fn check_center_points(n_center: usize) -> Result<(), DoeError> {
    if n_center > MAX_CENTER_POINTS {
        return Err(DoeError::BadSetting {
            what: format!(
                "{n_center} centre points is too many (limit {MAX_CENTER_POINTS}; a few are enough \
                 to estimate pure error)"
            ),
        });
    }
    Ok(())
}

/// One factor: a name and its bounds in natural units (coded −1 ↔ `low`, +1 ↔ `high`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Factor {
    /// Column name, e.g. `P1`.
    pub name: String,
    /// Lower bound (natural units).
    pub low: f64,
    /// Upper bound (natural units).
    pub high: f64,
}

impl Factor {
    /// Natural value of the coded value `z`: `x = c + z·h`, `c = (low+high)/2`, `h = (high−low)/2`.
    pub fn natural(&self, z: f64) -> f64 {
        0.5 * (self.low + self.high) + z * 0.5 * (self.high - self.low)
    }
    /// Coded value of the natural value `x`.
    pub fn coded(&self, x: f64) -> f64 {
        (x - 0.5 * (self.low + self.high)) / (0.5 * (self.high - self.low))
    }
}

/// Checks factor names and bounds.
pub fn validate_factors(factors: &[Factor]) -> Result<(), DoeError> {
    if factors.is_empty() {
        return Err(DoeError::NoFactors);
    }
    for f in factors {
        if !(f.low.is_finite() && f.high.is_finite() && f.low < f.high) {
            return Err(DoeError::BadBounds { factor: f.name.clone(), low: f.low, high: f.high });
        }
    }
    for (i, f) in factors.iter().enumerate() {
        if factors[..i].iter().any(|g| g.name == f.name) {
            return Err(DoeError::DuplicateName(f.name.clone()));
        }
    }
    Ok(())
}

/// What role a design point plays.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointType {
    /// Centre point (all factors at 0).
    Center,
    /// Corner of the (fractional) factorial.
    Factorial,
    /// Axial (star) point of a CCD.
    Axial,
    /// Edge midpoint of a Box–Behnken design.
    Edge,
    /// Latin-hypercube point.
    Lhs,
}

impl PointType {
    /// Label used in CSV output.
    pub fn label(self) -> &'static str {
        match self {
            PointType::Center => "center",
            PointType::Factorial => "factorial",
            PointType::Axial => "axial",
            PointType::Edge => "edge",
            PointType::Lhs => "lhs",
        }
    }
}

/// A design: points in coded units, one row per run, one column per factor.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Short description, e.g. `ccd inscribed alpha=1.7647 2^(6-1) F=ABCDE`.
    pub description: String,
    /// Coded coordinates, `points[run][factor]`.
    pub points: Vec<Vec<f64>>,
    /// Role of each run.
    pub types: Vec<PointType>,
    /// Largest |coded| coordinate of the factorial core (1 for factorials, circumscribed and
    /// face-centred CCDs, 1/α for inscribed ones); `None` for designs without a factorial core.
    pub factorial_level: Option<f64>,
}

impl Design {
    /// Number of runs.
    pub fn len(&self) -> usize {
        self.points.len()
    }
    /// True when the design has no runs.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
    /// Points in natural units.
    pub fn natural(&self, factors: &[Factor]) -> Vec<Vec<f64>> {
        self.points
            .iter()
            .map(|p| p.iter().zip(factors).map(|(&z, f)| f.natural(z)).collect())
            .collect()
    }

    /// CSV text: `point,type,<factors…>,<outputs…>`, the output columns left empty for the
    /// FE tool to fill in; `coded` selects coded instead of natural units. Numbers are written
    /// with up to 10 significant digits (shortest form).
    pub fn to_csv(&self, factors: &[Factor], outputs: &[String], coded: bool) -> String {
        let mut s = String::from("point,type");
        for f in factors {
            s.push(',');
            s.push_str(&f.name);
        }
        for o in outputs {
            s.push(',');
            s.push_str(o);
        }
        s.push('\n');
        for (i, (p, t)) in self.points.iter().zip(&self.types).enumerate() {
            s.push_str(&format!("{},{}", i + 1, t.label()));
            for (&z, f) in p.iter().zip(factors) {
                let v = if coded { z } else { f.natural(z) };
                s.push(',');
                s.push_str(&fmt_num(v));
            }
            for _ in outputs {
                s.push(',');
            }
            s.push('\n');
        }
        s
    }
}

/// Shortest decimal form after rounding to 10 significant digits (so 28.299999999 → 28.3).
pub fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let r: f64 = format!("{v:.9e}").parse().unwrap_or(v); // ok: a formatted f64 always parses
    format!("{r}")
}
