//! First-order propagation of segment mass/inertia uncertainty to joint torques (seed 000 §3,
//! Eq. 8) and the actuator correction factors it implies.
//!
//! The joint torques are linear in the inertial parameters, `τ = Y(q, v, a) π`
//! (`exodyn_dynamics::regressor`), and `π` is linear in a segment's mass `m` (centre of mass
//! `c` and inertia about it `I_c` fixed) and in `I_c`:
//! `π = (m, m c, I_c + m (|c|² E − c cᵀ))`. So the sensitivities of Eq. 8 are exact:
//! `∂τ/∂m = Y ∂π/∂m` with `∂π/∂m = (1, c, |c|² E − c cᵀ)`, and for an inertia uncertainty
//! `u_I = p I_c` (the whole tensor scaled) `∂τ/∂I · u_I = p · Y (0, 0, I_c)`.
//! Eq. 8 is then `u_τ = [Σ_s (∂τ/∂m_s · p m_s)² + (∂τ/∂I_s · p I_s)²]^½`, which scales with `p`.

use crate::DeviceError;
use exodyn_dynamics::{Workspace, regressor, rnea};
use exodyn_model::{Model, SegmentId, SpatialInertia};

/// `∂π/∂m` for a segment: its 10 parameters' change per kg of mass added at its centre of mass
/// with the inertia about the centre of mass unchanged. A massless segment has no centre of
/// mass; its direction is that of a point mass at the body-frame origin.
pub fn mass_direction(inertia: &SpatialInertia) -> [f64; 10] {
    let p = inertia.to_parameters();
    if p[0] <= 0.0 {
        let mut d = [0.0; 10];
        d[0] = 1.0;
        return d;
    }
    let c = [p[1] / p[0], p[2] / p[0], p[3] / p[0]];
    let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    // (m, mc, Ixx, Ixy, Ixz, Iyy, Iyz, Izz) of |c|² E − c cᵀ
    [
        1.0,
        c[0],
        c[1],
        c[2],
        cc - c[0] * c[0],
        -c[0] * c[1],
        -c[0] * c[2],
        cc - c[1] * c[1],
        -c[1] * c[2],
        cc - c[2] * c[2],
    ]
}

/// `∂π/∂s` for `I_c → (1 + s) I_c`: the segment's inertia about its centre of mass, placed in
/// the rotational entries (mass and first moment unchanged).
pub fn inertia_direction(inertia: &SpatialInertia) -> [f64; 10] {
    let p = inertia.to_parameters();
    let mut d = [0.0; 10];
    let origin_part = mass_direction(inertia);
    for k in 4..10 {
        // I_c = I_O − m (|c|² E − c cᵀ)
        d[k] = if p[0] > 0.0 { p[k] - p[0] * origin_part[k] } else { p[k] };
    }
    d
}

/// Torque sensitivities of one state to the mass and inertia of the given segments.
///
/// Writes `d_mass[s * nv + k] = ∂τ_k/∂m_s` [N m/kg] and `d_inertia[s * nv + k] = ∂τ_k/∂s_s`
/// [N m per unit scale of I_c] for `s` indexing `segments`.
pub fn sensitivities(
    model: &Model,
    ws: &mut Workspace,
    state: (&[f64], &[f64], &[f64]),
    segments: &[SegmentId],
    d_mass: &mut [f64],
    d_inertia: &mut [f64],
) -> Result<(), DeviceError> {
    let nv = model.nv();
    let n = segments.len() * nv;
    if d_mass.len() != n || d_inertia.len() != n {
        return Err(DeviceError::Mismatch {
            what: format!("sensitivity buffers must hold {n} values (segments × DOFs)"),
        });
    }
    let (q, v, a) = state;
    let y = regressor(model, ws, q, v, a)?;
    for (si, seg) in segments.iter().enumerate() {
        let s = model.segments().get(seg.index()).ok_or_else(|| DeviceError::InvalidInput {
            what: format!("segment index {} (the model has {})", seg.index(), model.n_segments()),
            hint: "name segments of this model".into(),
        })?;
        let dm = mass_direction(&s.inertia);
        let di = inertia_direction(&s.inertia);
        for k in 0..nv {
            let (mut gm, mut gi) = (0.0, 0.0);
            for p in 0..10 {
                let yk = y[(k, 10 * seg.index() + p)];
                gm += yk * dm[p];
                gi += yk * di[p];
            }
            d_mass[si * nv + k] = gm;
            d_inertia[si * nv + k] = gi;
        }
    }
    Ok(())
}

/// Nominal torques and their Eq. 8 uncertainty over a motion, for an uncertainty of 100 % of
/// each segment's mass and inertia (`u_m = m`, `u_I = I_c`); the band for a fraction `p` is
/// `nominal ± p · unit_uncertainty` because Eq. 8 is linear in `p`.
#[derive(Debug, Clone, PartialEq)]
pub struct UncertaintyBands {
    /// Number of DOFs (columns).
    pub nv: usize,
    /// Nominal torques, row-major `[frame * nv + dof]` [N m or N].
    pub nominal: Vec<f64>,
    /// Eq. 8 uncertainty at `p = 1`, same layout [N m or N].
    pub unit_uncertainty: Vec<f64>,
}

impl UncertaintyBands {
    /// Number of frames.
    pub fn n_frames(&self) -> usize {
        self.nominal.len().checked_div(self.nv).unwrap_or(0)
    }

    /// Actuator correction factor of every DOF at fraction `p`: the peak of the band's outer
    /// edge over the nominal peak, `max_t(|τ| + p u) / max_t |τ|` (seed 000: "a correction
    /// factor of 1.3 for the knee and hip joints … up to 90 %"). NaN for a DOF whose nominal
    /// torque is zero throughout.
    pub fn correction_factors(&self, p: f64) -> Vec<f64> {
        (0..self.nv)
            .map(|k| {
                let (mut peak, mut outer) = (0.0f64, 0.0f64);
                for (t, u) in
                    self.nominal.iter().zip(&self.unit_uncertainty).skip(k).step_by(self.nv)
                {
                    peak = peak.max(t.abs());
                    outer = outer.max(t.abs() + p * u);
                }
                if peak > 0.0 { outer / peak } else { f64::NAN }
            })
            .collect()
    }
}

/// Eq. 8 bands over a motion: `q`, `v`, `a` row-major (`[frame * nq + i]`, `[frame * nv + k]`).
/// `segments` are those whose mass and inertia are uncertain (seed 000: foot, shank, thigh,
/// HAT).
pub fn uncertainty_bands(
    model: &Model,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    segments: &[SegmentId],
) -> Result<UncertaintyBands, DeviceError> {
    let (nq, nv) = (model.nq(), model.nv());
    let frames = q.len().checked_div(nq).unwrap_or(0);
    if nq == 0 || q.len() != frames * nq || v.len() != frames * nv || a.len() != frames * nv {
        return Err(DeviceError::Mismatch {
            what: format!(
                "q, v, a hold {}, {}, {} values; need frames × {nq}, frames × {nv}, frames × {nv}",
                q.len(),
                v.len(),
                a.len()
            ),
        });
    }
    let mut ws = Workspace::new(model);
    let mut nominal = vec![0.0; frames * nv];
    let mut unit = vec![0.0; frames * nv];
    let mut dm = vec![0.0; segments.len() * nv];
    let mut di = vec![0.0; segments.len() * nv];
    let masses: Vec<f64> = segments
        .iter()
        .map(|s| model.segments().get(s.index()).map_or(0.0, |seg| seg.inertia.to_parameters()[0]))
        .collect();
    for f in 0..frames {
        let state = (&q[f * nq..(f + 1) * nq], &v[f * nv..(f + 1) * nv], &a[f * nv..(f + 1) * nv]);
        let tau = rnea(model, &mut ws, state.0, state.1, state.2, None)?;
        nominal[f * nv..(f + 1) * nv].copy_from_slice(tau);
        sensitivities(model, &mut ws, state, segments, &mut dm, &mut di)?;
        for k in 0..nv {
            let mut sum = 0.0;
            for (s, m) in masses.iter().enumerate() {
                let (gm, gi) = (dm[s * nv + k] * m, di[s * nv + k]);
                sum += gm * gm + gi * gi;
            }
            unit[f * nv + k] = sum.sqrt();
        }
    }
    Ok(UncertaintyBands { nv, nominal, unit_uncertainty: unit })
}
