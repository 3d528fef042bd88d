//! Generalized velocities and accelerations from sampled configurations by central
//! differences on the joint manifolds (theory Eqs. I4–I6), second order in the step `h`:
//!
//! - vector coordinates (revolute, prismatic, universal, planar, custom): `v = (q₊ − q₋)/2h`,
//!   `a = (q₊ − 2q + q₋)/h²`;
//! - spherical (ω in the child frame): `ω₊ = log(Rᵀ R₊)/h`, `ω₋ = log(R₋ᵀ R)/h`,
//!   `ω = (ω₊ + ω₋)/2`, `ω̇ = (ω₊ − ω₋)/h`;
//! - free (body-frame twist): angular part as spherical; `v_lin = Rᵀ (p₊ − p₋)/2h`,
//!   `a_lin = Rᵀ (p₊ − 2p + p₋)/h² − ω × v_lin` (the derivative of the body-frame components).

use exodyn_model::{JointModel, Model};
use exodyn_spatial::{Rot3, Vec3};

use crate::KineticsError;

fn quat(q: &[f64], o: usize) -> Rot3 {
    Rot3::from_quaternion(q[o], q[o + 1], q[o + 2], q[o + 3])
}

/// `v` and `a` (length `model.nv()`) at the middle of three configurations `h` [s] apart.
pub fn configuration_rates(
    model: &Model,
    q_prev: &[f64],
    q: &[f64],
    q_next: &[f64],
    h: f64,
    v: &mut [f64],
    a: &mut [f64],
) -> Result<(), KineticsError> {
    let (nq, nv) = (model.nq(), model.nv());
    for (name, len, want) in [
        ("q_prev", q_prev.len(), nq),
        ("q", q.len(), nq),
        ("q_next", q_next.len(), nq),
        ("v", v.len(), nv),
        ("a", a.len(), nv),
    ] {
        if len != want {
            return Err(KineticsError::Mismatch {
                what: format!("{name} has {len} values, the model needs {want}"),
            });
        }
    }
    if !(h.is_finite() && h > 0.0) {
        return Err(KineticsError::InvalidInput {
            what: format!("time step {h} s"),
            hint: "give a positive step".into(),
        });
    }
    for j in model.joints() {
        let (qo, vo) = (j.q_offset, j.v_offset);
        let angular = |o: usize| {
            let (r_m, r, r_p) = (quat(q_prev, o), quat(q, o), quat(q_next, o));
            let w_p = r.inverse().compose(&r_p).log() / h;
            let w_m = r_m.inverse().compose(&r).log() / h;
            ((w_p + w_m) * 0.5, (w_p - w_m) / h, r)
        };
        match j.model {
            JointModel::Spherical => {
                let (w, dw, _) = angular(qo);
                v[vo..vo + 3].copy_from_slice(w.as_slice());
                a[vo..vo + 3].copy_from_slice(dw.as_slice());
            }
            JointModel::Free => {
                let (w, dw, r) = angular(qo + 3);
                let p = |x: &[f64]| Vec3::new(x[qo], x[qo + 1], x[qo + 2]);
                let lin_v = r.apply_inv(&((p(q_next) - p(q_prev)) / (2.0 * h)));
                let lin_a = r.apply_inv(&((p(q_next) - p(q) * 2.0 + p(q_prev)) / (h * h)))
                    - w.cross(&lin_v);
                v[vo..vo + 3].copy_from_slice(lin_v.as_slice());
                v[vo + 3..vo + 6].copy_from_slice(w.as_slice());
                a[vo..vo + 3].copy_from_slice(lin_a.as_slice());
                a[vo + 3..vo + 6].copy_from_slice(dw.as_slice());
            }
            _ => {
                // nq = nv for every other joint kind: plain central differences.
                for k in 0..j.nv {
                    let (m, c, p) = (q_prev[qo + k], q[qo + k], q_next[qo + k]);
                    v[vo + k] = (p - m) / (2.0 * h);
                    a[vo + k] = (p - 2.0 * c + m) / (h * h);
                }
            }
        }
    }
    Ok(())
}
