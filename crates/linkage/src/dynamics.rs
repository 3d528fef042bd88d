//! Forward dynamics of a one-degree-of-freedom mechanism driven by a crank torque
//! (docs/theory/linkage.md §3, Eqs. 32–34), in the crank angle φ as generalised coordinate:
//! with the velocity influence V(φ) (q̇ = V φ̇, Eq. 18 at φ̇ = 1) and the bias acceleration
//! A(φ, φ̇) (q̈ = V φ̈ + A, Eq. 19 at φ̈ = 0),
//!
//!   (Vᵀ M V) φ̈ = τ + Vᵀ (Q − M A)                                              (Eq. 33)
//!
//! integrated by classical Runge–Kutta (RK4) with a fixed step (Eq. 34). This is the
//! one-degree-of-freedom reduction of `[M Φ_qᵀ; Φ_q 0][q̈; λ] = [Q; γ]` on a fixed frame; a
//! moving frame, ground contact and strapped human legs are in [`crate::walker`].

use crate::analysis::Analysis;
use crate::error::LinkageError;
use crate::kinetostatics::generalized_forces;
use crate::mechanism::Mechanism;

/// One sample of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrankState {
    /// Time [s].
    pub t: f64,
    /// Crank angle φ [rad].
    pub phi: f64,
    /// Crank rate φ̇ [rad/s].
    pub rate: f64,
    /// Crank acceleration φ̈ [rad/s²].
    pub accel: f64,
}

impl Analysis<'_> {
    /// Crank acceleration φ̈ [rad/s²] at crank angle `phi` [rad] and rate `rate` [rad/s] under the
    /// drive torque `torque` [N m] (Eq. 33). Leaves the analysis at that state: positions,
    /// velocities and accelerations consistent with the returned φ̈, so that
    /// [`Analysis::solve_loads`] gives the joint reactions (and `drive_torque()` = `torque`).
    pub fn crank_acceleration(
        &mut self,
        phi: f64,
        rate: f64,
        torque: f64,
    ) -> Result<f64, LinkageError> {
        let mech = self.mech;
        self.solve_position(phi)?;
        // V: velocities at unit crank rate
        self.set_crank_motion(1.0, 0.0);
        self.solve_velocity()?;
        self.vel_unit.copy_from_slice(&self.qd);
        // A: accelerations at the actual rate with φ̈ = 0
        self.set_crank_motion(rate, 0.0);
        self.solve_velocity()?;
        self.solve_acceleration()?;
        generalized_forces(mech, &self.q, &mut self.generalized);
        // m* = Vᵀ M V, f* = τ + Vᵀ (Q − M A)
        let mut m_red = 0.0;
        let mut f_red = torque;
        for (b, l) in mech.links.iter().enumerate().skip(1) {
            let Some(c) = mech.coord(b) else { continue };
            let mass = [l.mass, l.mass, l.inertia];
            for k in 0..3 {
                let v = self.vel_unit[c + k];
                m_red += mass[k] * v * v;
                f_red += v * (self.generalized[c + k] - mass[k] * self.qdd[c + k]);
            }
        }
        if !(m_red > 0.0) {
            return Err(LinkageError::Invalid {
                file: mech.name.clone(),
                field: "link masses".into(),
                message: format!(
                    "the reduced mass of the chain at crank angle {phi:.6} rad is {m_red:e}: \
                     give the links mass and inertia for forward dynamics"
                ),
            });
        }
        let accel = f_red / m_red;
        // q̈ = V φ̈ + A
        for (a, v) in self.qdd.iter_mut().zip(&self.vel_unit) {
            *a += v * accel;
        }
        self.crank_accel = accel;
        Ok(accel)
    }
}

/// Simulates the torque-driven crank of `mech` (its `driver.torque`, else `torque` [N m]) from
/// `phi0` [rad] and `rate0` [rad/s] for `steps` RK4 steps of `dt` [s] (Eq. 34). Returns the
/// states at t = 0, dt, …, steps·dt.
pub fn simulate(
    mech: &Mechanism,
    torque: f64,
    phi0: f64,
    rate0: f64,
    dt: f64,
    steps: usize,
) -> Result<Vec<CrankState>, LinkageError> {
    if !(dt > 0.0 && dt.is_finite() && torque.is_finite()) {
        return Err(LinkageError::Invalid {
            file: mech.name.clone(),
            field: "simulation".into(),
            message: "time step must be positive and torque finite".into(),
        });
    }
    let mut an = Analysis::new(mech)?;
    let mut out = Vec::with_capacity(steps + 1);
    let (mut t, mut phi, mut w) = (0.0, phi0, rate0);
    let mut acc = an.crank_acceleration(phi, w, torque)?;
    out.push(CrankState { t, phi, rate: w, accel: acc });
    for _ in 0..steps {
        // RK4 on (φ, φ̇)' = (φ̇, φ̈(φ, φ̇))
        let (k1p, k1w) = (w, acc);
        let k2w = an.crank_acceleration(phi + 0.5 * dt * k1p, w + 0.5 * dt * k1w, torque)?;
        let k2p = w + 0.5 * dt * k1w;
        let k3w = an.crank_acceleration(phi + 0.5 * dt * k2p, w + 0.5 * dt * k2w, torque)?;
        let k3p = w + 0.5 * dt * k2w;
        let k4w = an.crank_acceleration(phi + dt * k3p, w + dt * k3w, torque)?;
        let k4p = w + dt * k3w;
        phi += dt / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
        w += dt / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
        t += dt;
        acc = an.crank_acceleration(phi, w, torque)?;
        out.push(CrankState { t, phi, rate: w, accel: acc });
    }
    Ok(out)
}
