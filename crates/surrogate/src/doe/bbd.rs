//! Box–Behnken designs (Box & Behnken 1960): for every pair of factors a 2² factorial at ±1
//! with the other factors at 0, plus centre points. For 3, 4 and 5 factors this is the
//! published design (12, 24, 40 runs + centres); for 6 and more factors the published designs
//! use balanced incomplete blocks with fewer runs, while this one keeps all pairs
//! (2k(k−1) runs), which is larger but still second-order and orthogonal.

use super::{Design, DoeError, PointType};

/// Box–Behnken design in `k ≥ 3` factors with `n_center` centre points (placed last).
pub fn box_behnken(k: usize, n_center: usize) -> Result<Design, DoeError> {
    if k < 3 {
        return Err(DoeError::BadSetting {
            what: "a Box–Behnken design needs at least 3 factors".into(),
        });
    }
    super::check_center_points(n_center)?;
    let mut points = Vec::new();
    for i in 0..k {
        for j in (i + 1)..k {
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
                let mut p = vec![0.0; k];
                p[i] = a;
                p[j] = b;
                points.push(p);
            }
        }
    }
    let mut types = vec![PointType::Edge; points.len()];
    for _ in 0..n_center {
        points.push(vec![0.0; k]);
        types.push(PointType::Center);
    }
    Ok(Design { description: format!("box-behnken k={k}"), points, types, factorial_level: None })
}
