//! Matching the external loads to the differentiated kinematics.
//!
//! The second central difference of a sampled position is the acceleration averaged by a hat
//! kernel of half-width Δt. A ground reaction used as sampled is not averaged, so where it
//! changes within one sample (a stick–slip transition, an impact) the two disagree and the
//! Newton–Euler recursion shows a spike. Passing the loads through the discrete counterpart of
//! the same kernel, weights (1, 4, 1)/6 (the hat average of the piecewise-linear signal), makes
//! them consistent: the same principle as filtering markers and plates at the same cut-off
//! (van den Bogert & de Koning 1996, *Proc. CSB* 9; Bisseling & Hof 2006, *J Biomech*
//! 39:2438–2444). Theory Eq. D6.

use nalgebra::Vector3;

use crate::newton_euler::Wrench;

/// Applies the (1, 4, 1)/6 weighting to a sampled load in place. Forces and moments about the
/// lab origin are averaged (a centre of pressure cannot be averaged directly); each result is
/// expressed as the averaged force at the frame's original point plus the matching free
/// moment, so the load stays at the centre of pressure. End samples are left unchanged.
/// Non-finite samples are left unchanged as are their neighbours' weights from them.
pub fn match_to_central_differences(loads: &mut [Wrench]) {
    let n = loads.len();
    if n < 3 {
        return;
    }
    let about_origin = |w: &Wrench| w.moment + w.point.cross(&w.force);
    let mut prev = (loads[0].force, about_origin(&loads[0]));
    for k in 1..n - 1 {
        let cur = (loads[k].force, about_origin(&loads[k]));
        let next = (loads[k + 1].force, about_origin(&loads[k + 1]));
        let f: Vector3<f64> = (prev.0 + cur.0 * 4.0 + next.0) / 6.0;
        let m: Vector3<f64> = (prev.1 + cur.1 * 4.0 + next.1) / 6.0;
        prev = cur;
        if f.iter().chain(m.iter()).all(|v| v.is_finite()) {
            let p = loads[k].point;
            loads[k] = Wrench { force: f, moment: m - p.cross(&f), point: p };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_loads_are_unchanged_and_steps_are_spread() {
        let mut w: Vec<Wrench> = (0..5)
            .map(|k| Wrench {
                force: Vector3::new(k as f64, 2.0, 0.0),
                moment: Vector3::zeros(),
                point: Vector3::new(0.1, 0.0, 0.0),
            })
            .collect();
        let before = w.clone();
        match_to_central_differences(&mut w);
        for (a, b) in w.iter().zip(&before) {
            assert!((a.force - b.force).norm() < 1e-12 && (a.moment - b.moment).norm() < 1e-12);
        }
        let mut step: Vec<Wrench> = (0..4)
            .map(|k| Wrench {
                force: Vector3::new(if k < 2 { 0.0 } else { 6.0 }, 0.0, 0.0),
                ..Default::default()
            })
            .collect();
        match_to_central_differences(&mut step);
        assert!((step[1].force.x - 1.0).abs() < 1e-12 && (step[2].force.x - 5.0).abs() < 1e-12);
    }
}
