//! One crank turn sampled at equal crank steps: positions, velocities, accelerations and
//! (optionally) loads at every step, with the summary figures of a path and of angle ranges.

use crate::analysis::Analysis;
use crate::error::LinkageError;
use crate::mechanism::Mechanism;
use crate::vec2::Vec2;

/// Results of a sweep, one entry per crank position.
#[derive(Debug, Clone, Default)]
pub struct Sweep {
    /// Crank angle φ [rad].
    pub crank_angle: Vec<f64>,
    /// Time t = (φ − φ0)/ω [s].
    pub time: Vec<f64>,
    /// Named point positions `[step][point]` [m].
    pub points: Vec<Vec<Vec2>>,
    /// Named point velocities `[step][point]` [m/s].
    pub point_velocities: Vec<Vec<Vec2>>,
    /// Named point accelerations `[step][point]` [m/s²].
    pub point_accelerations: Vec<Vec<Vec2>>,
    /// Named angles `[step][angle]` [rad].
    pub angles: Vec<Vec<f64>>,
    /// Rates of the named angles `[step][angle]` [rad/s].
    pub angle_rates: Vec<Vec<f64>>,
    /// Drive torque on the crank [N m] (NaN without loads).
    pub drive_torque: Vec<f64>,
    /// Joint reactions `[step][joint]`: force of the first link on the second [N].
    pub reactions: Vec<Vec<Vec2>>,
    /// Relative power-balance residual per step (NaN without loads).
    pub power_residual: Vec<f64>,
    /// Largest loop-closure residual per step [m or rad].
    pub closure_residual: Vec<f64>,
    /// Smallest transmission |sine| over the turn, per group.
    pub min_transmission: Vec<f64>,
}

/// Solves `steps` equally spaced crank positions over one turn from φ0 (in the direction of ω),
/// with loads when `loads` is true.
pub fn sweep(mech: &Mechanism, steps: usize, loads: bool) -> Result<Sweep, LinkageError> {
    let mut an = Analysis::new(mech)?;
    let steps = steps.max(1);
    let np = mech.points.len();
    let mut s =
        Sweep { min_transmission: vec![f64::INFINITY; an.plan.groups.len()], ..Default::default() };
    let dir = mech.driver.omega.signum();
    for k in 0..steps {
        let phi = mech.driver.phi0 + dir * std::f64::consts::TAU * k as f64 / steps as f64;
        an.solve_position(phi)?;
        an.solve_velocity()?;
        an.solve_acceleration()?;
        if loads {
            an.solve_loads()?;
        }
        s.crank_angle.push(phi);
        s.time.push((phi - mech.driver.phi0) / mech.driver.omega);
        s.points.push((0..np).map(|p| an.point_position(p)).collect());
        s.point_velocities.push((0..np).map(|p| an.point_velocity(p)).collect());
        s.point_accelerations.push((0..np).map(|p| an.point_acceleration(p)).collect());
        s.angles.push((0..mech.angles.len()).map(|a| an.angle(a)).collect());
        s.angle_rates.push((0..mech.angles.len()).map(|a| an.angle_rate(a)).collect());
        s.closure_residual.push(an.closure_residual());
        for (m, t) in s.min_transmission.iter_mut().zip(&an.transmission) {
            *m = m.min(*t);
        }
        if loads {
            s.drive_torque.push(an.drive_torque());
            s.reactions.push((0..mech.joints.len()).map(|j| an.reaction(j).0).collect());
            s.power_residual.push(an.power_balance().relative_residual());
        } else {
            s.drive_torque.push(f64::NAN);
            s.power_residual.push(f64::NAN);
        }
    }
    Ok(s)
}

impl Sweep {
    /// (min, max) of named angle `k` over the turn [rad].
    pub fn angle_range(&self, k: usize) -> (f64, f64) {
        range(self.angles.iter().filter_map(|a| a.get(k).copied()))
    }

    /// (x range, y range) of named point `p` over the turn, each as (min, max) [m].
    pub fn point_range(&self, p: usize) -> ((f64, f64), (f64, f64)) {
        let xs = range(self.points.iter().filter_map(|v| v.get(p).map(|q| q.x)));
        let ys = range(self.points.iter().filter_map(|v| v.get(p).map(|q| q.y)));
        (xs, ys)
    }

    /// Number of local maxima of point `p`'s height over the (periodic) turn that rise above
    /// `min + fraction·(max − min)` (0.5: the clearance peaks, not small ripples).
    pub fn height_peaks(&self, p: usize, fraction: f64) -> usize {
        let y: Vec<f64> = self.points.iter().filter_map(|v| v.get(p).map(|q| q.y)).collect();
        let n = y.len();
        let (lo, hi) = range(y.iter().copied());
        let level = lo + fraction * (hi - lo);
        (0..n)
            .filter(|&i| y[i] > level && y[i] > y[(i + n - 1) % n] && y[i] >= y[(i + 1) % n])
            .count()
    }
}

fn range(it: impl Iterator<Item = f64>) -> (f64, f64) {
    it.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
}
