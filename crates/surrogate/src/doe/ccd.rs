//! Central composite designs (Box & Wilson 1951; Montgomery 2017 §11.4): a two-level
//! (fractional) factorial core, 2k axial points and centre points.
//!
//! Coded units put ±1 at the factor bounds. Circumscribed: factorial at ±1, axial at ±α (outside
//! the bounds when α > 1). Inscribed: axial at ±1 (the bounds), factorial at ±1/α. Face-centred:
//! α = 1. Runs: centre points, then axial pairs (−, +) factor by factor, then the factorial core
//! in Yates order — the order of ANSYS DesignXplorer's CCD (seed 003, Table A1).

use super::factorial::{fractional_factorial, half_fraction_generator};
use super::{Design, DoeError, PointType};

/// Where the axial points go relative to the bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CcdKind {
    /// Factorial at the bounds, axial at ±α.
    Circumscribed,
    /// Axial at the bounds, factorial at ±1/α.
    Inscribed,
    /// α = 1: axial points at the centres of the faces.
    FaceCentred,
}

/// Choice of the axial distance α (in units of the factorial half-width).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Alpha {
    /// α = n_F^{1/4} (rotatable: prediction variance depends only on the distance from the centre).
    Rotatable,
    /// α = √k (all non-centre points on one sphere).
    Spherical,
    /// α = (Q·n_F/4)^{1/4}, Q = (√(n_F + 2k + n_c) − √n_F)² (orthogonal quadratic terms).
    Orthogonal,
    /// A given value (> 0).
    Value(f64),
}

/// A CCD in `k` factors. `generators` chooses a fractional core (`None`: full factorial for
/// k ≤ 4, the half fraction with the last factor = product of the others for 5 ≤ k ≤ 7, an
/// error beyond); `n_center` centre points.
pub fn central_composite(
    k: usize,
    kind: CcdKind,
    alpha: Alpha,
    generators: Option<&[String]>,
    n_center: usize,
) -> Result<Design, DoeError> {
    if k < 2 {
        return Err(DoeError::BadSetting {
            what: "a central composite design needs at least 2 factors".into(),
        });
    }
    super::check_center_points(n_center)?;
    let gens: Vec<String> = match generators {
        Some(g) => g.to_vec(),
        None if k <= 4 => Vec::new(),
        None if k <= 7 => half_fraction_generator(k),
        None => {
            return Err(DoeError::BadSetting {
                what: format!(
                    "for {k} factors give the generators of the factorial core (e.g. --generators G=ABCD,H=ABEF)"
                ),
            });
        }
    };
    let core = fractional_factorial(k, &gens)?;
    let nf = core.len() as f64;
    let a = match (kind, alpha) {
        (CcdKind::FaceCentred, _) => 1.0,
        (_, Alpha::Rotatable) => nf.powf(0.25),
        (_, Alpha::Spherical) => (k as f64).sqrt(),
        (_, Alpha::Orthogonal) => {
            let q = ((nf + 2.0 * k as f64 + n_center as f64).sqrt() - nf.sqrt()).powi(2);
            (q * nf / 4.0).powf(0.25)
        }
        (_, Alpha::Value(v)) => v,
    };
    if !(a.is_finite() && a > 0.0) {
        return Err(DoeError::BadSetting {
            what: format!("alpha = {a}: it must be finite and > 0"),
        });
    }
    let (axial, fact) = match kind {
        CcdKind::Inscribed => (1.0, 1.0 / a),
        _ => (a, 1.0),
    };
    let mut points = Vec::with_capacity(n_center + 2 * k + core.len());
    let mut types = Vec::with_capacity(points.capacity());
    for _ in 0..n_center {
        points.push(vec![0.0; k]);
        types.push(PointType::Center);
    }
    for j in 0..k {
        for s in [-1.0, 1.0] {
            let mut p = vec![0.0; k];
            p[j] = s * axial;
            points.push(p);
            types.push(PointType::Axial);
        }
    }
    for p in &core.points {
        points.push(p.iter().map(|z| z * fact).collect());
        types.push(PointType::Factorial);
    }
    let kind_name = match kind {
        CcdKind::Circumscribed => "circumscribed",
        CcdKind::Inscribed => "inscribed",
        CcdKind::FaceCentred => "face-centred",
    };
    Ok(Design {
        description: format!("ccd {kind_name} alpha={a:.6} core {}", core.description),
        points,
        types,
        factorial_level: Some(fact),
    })
}
