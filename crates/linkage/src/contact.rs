//! Compliant ground contact at a point (docs/theory/walking.md §2): the Hunt–Crossley normal
//! force and regularised Coulomb friction,
//!
//!   F_n = max(0, k δⁿ (1 + (3/2) c δ̇))                                        (Eq. W4)
//!   F_t = −μ F_n v_t / √(v_t² + v_s²)                                          (Eq. W5)
//!
//! with δ the penetration [m], δ̇ its rate [m/s], k [N/mⁿ], c [s/m] (Hunt & Crossley 1975:
//! c ≈ (1 − e)/v_impact for a coefficient of restitution e), μ the friction coefficient and
//! v_s [m/s] the regularisation speed: below it friction grows linearly with the slip speed.

use crate::terrain::Penetration;
use crate::vec2::Vec2;

/// Parameters of the contact law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactModel {
    /// Stiffness k [N/mⁿ].
    pub stiffness: f64,
    /// Exponent n (1.5 for Hertzian contact).
    pub exponent: f64,
    /// Hunt–Crossley damping factor c [s/m].
    pub damping: f64,
    /// Friction coefficient μ.
    pub friction: f64,
    /// Regularisation speed v_s [m/s].
    pub stiction_velocity: f64,
}

impl Default for ContactModel {
    /// k = 2·10⁶ N/m^1.5, n = 1.5, c = 1 s/m, μ = 0.8, v_s = 0.01 m/s (a rubber sole on a hard
    /// floor: about 1.5 mm static penetration under 100 N).
    fn default() -> Self {
        ContactModel {
            stiffness: 2e6,
            exponent: 1.5,
            damping: 1.0,
            friction: 0.8,
            stiction_velocity: 0.01,
        }
    }
}

/// The force of the ground on a contact point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForce {
    /// Normal force F_n ≥ 0 [N].
    pub normal: f64,
    /// Tangential (friction) force along the tangent `t = (n_y, −n_x)` (+x on level ground) [N].
    pub tangential: f64,
    /// The total force in world axes [N].
    pub force: Vec2,
}

impl ContactModel {
    /// Checks that every parameter is finite and in range; the message names the parameter.
    pub fn validate(&self) -> Result<(), String> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if !(self.stiffness > 0.0 && self.stiffness.is_finite()) {
            return Err(format!("contact stiffness {} must be > 0 [N/m^n]", self.stiffness));
        }
        if !(self.exponent >= 1.0 && self.exponent <= 3.0) {
            return Err(format!("contact exponent {} must be within 1…3", self.exponent));
        }
        if !ok(self.damping) {
            return Err(format!("contact damping {} must be ≥ 0 [s/m]", self.damping));
        }
        if !ok(self.friction) {
            return Err(format!("friction coefficient {} must be ≥ 0", self.friction));
        }
        if !(self.stiction_velocity > 0.0 && self.stiction_velocity.is_finite()) {
            return Err(format!(
                "friction regularisation speed {} must be > 0 [m/s]",
                self.stiction_velocity
            ));
        }
        Ok(())
    }

    /// Force of the ground on a point at penetration `pen` moving with velocity `v` [m/s].
    pub fn force(&self, pen: &Penetration, v: Vec2) -> ContactForce {
        let n = pen.normal;
        let rate = -v.dot(n); // δ̇ > 0 while approaching
        let fk = self.stiffness * pen.depth.powf(self.exponent);
        let fnrm = (fk * (1.0 + 1.5 * self.damping * rate)).max(0.0);
        let t = Vec2::new(n.y, -n.x);
        let vt = v.dot(t);
        let ft = -self.friction * fnrm * vt / (vt * vt + self.stiction_velocity.powi(2)).sqrt();
        ContactForce { normal: fnrm, tangential: ft, force: n * fnrm + t * ft }
    }

    /// Static penetration under a normal load `f` [N]: `(f/k)^(1/n)` [m].
    pub fn static_depth(&self, f: f64) -> f64 {
        (f.max(0.0) / self.stiffness).powf(1.0 / self.exponent)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hunt_crossley_and_friction_limits() {
        let m = ContactModel::default();
        let pen = Penetration { depth: 0.001, normal: Vec2::new(0.0, 1.0) };
        let f = m.force(&pen, Vec2::ZERO);
        assert!((f.normal - 2e6 * 0.001f64.powf(1.5)).abs() < 1e-9);
        assert_eq!(f.tangential, 0.0);
        // sliding fast: |F_t| → μ F_n, opposing the slip
        let f = m.force(&pen, Vec2::new(10.0, 0.0));
        assert!((f.tangential.abs() / f.normal - 0.8).abs() < 1e-5);
        assert!(f.force.x < 0.0);
        // separating fast: no pull
        let f = m.force(&pen, Vec2::new(0.0, 5.0));
        assert_eq!(f.normal, 0.0);
        assert!((m.static_depth(m.force(&pen, Vec2::ZERO).normal) - 0.001).abs() < 1e-15);
    }
}
