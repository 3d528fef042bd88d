//! Seed 000 (000_537ab7e3507f57f2.txt), swing phase, equation (5):
//! `M(θ) θ̈ + C(θ, θ̇) + P(θ) = T` for the 6 absolute segment angles θ2..θ7 (stance shank,
//! stance thigh, HAT, swing thigh, swing shank, swing foot), stance foot flat on the ground.
//!
//! This test derives M, C and P independently, by Lagrange with hand-written terms, and compares
//! them with CRBA/RNEA on `samples::seven_segment_swing` (relative joint angles), mapped to
//! absolute angles. Geometry of the derivation (positions from the fixed stance ankle,
//! e_i = (cos θi, sin θi)): stance segments point from their distal joint to the proximal one,
//! so knee_r = L_s e2, hip = L_s e2 + L_t e3, HAT CG = hip + L_Gh e4; the swing segments hang
//! from the hip: knee_l = hip − L_t e5, ankle_l = knee_l − L_s e6, swing foot CG =
//! ankle_l − L_Gf e7 (θ7 is the direction from the foot CG to the ankle, the convention under
//! which the paper's p7 = −m_f L_Gf g cos θ7 holds). Then `M_ij = k_ij cos(θi − θj)` (plus
//! `I + m L_G²` terms on the diagonal), `C_i = Σ_j k_ij sin(θi − θj) θ̇j²` (= the paper's
//! `m_ij tan(θi − θj) θ̇j²`) and `P_i = ∂V/∂θi`.
//!
//! Where appendix A.1 disagrees with this derivation (asserted below, so a change of either side
//! is noticed), the paper has typos:
//! - m25, m26, m35, m36: sign (the swing thigh and shank hang below the hip, so these couplings
//!   are negative, as p5 and p6 are);
//! - m36: `L_s` where `L_t` belongs (it couples the stance thigh θ3, as m35 and m37 do);
//! - m57, m67: sign (swing knee/ankle and foot CG are both below; the product is positive);
//! - p5: the swing thigh's own `m_t (L_t − L_Gt)` term is missing;
//! - eq. (5), last row of M: printed `m72 m73 0 m74 m75 m76`; it must be `m72 m73 0 m75 m76 m77`
//!   (a 6×6 symmetric matrix; m74 = 0 and the diagonal m77 is otherwise missing).
//!
//! All other terms (m22, m23, m24, m27, m33, m34, m37, m44, m45 = m46 = m47 = 0, m55, m56, m66,
//! m77, p2, p3, p4, p6, p7 and the structure of C) agree.

#![allow(clippy::needless_range_loop)] // matrix index notation mirrors the paper's m_ij

mod common;
use exodyn_dynamics::*;
use exodyn_model::samples::{self, SEED000};
use nalgebra::{DMatrix, DVector};

/// Absolute angles θ2..θ7 from the model's relative joint angles
/// (ankle_r, knee_r, hip_r, hip_l, knee_l, ankle_l) and the map T = ∂θ/∂q.
fn absolute(q: &[f64]) -> ([f64; 6], DMatrix<f64>) {
    let (ankle, com, _) = SEED000.foot_points();
    let d = com - ankle;
    let foot_offset = (-d.y).atan2(-d.x);
    let half_pi = std::f64::consts::FRAC_PI_2;
    let t2 = half_pi - q[0];
    let t3 = t2 + q[1];
    let t4 = t3 - q[2];
    let t5 = t4 + q[3];
    let t6 = t5 - q[4];
    let t7 = (t6 - half_pi) + q[5] + foot_offset;
    #[rustfmt::skip]
    let t = DMatrix::from_row_slice(6, 6, &[
        -1.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        -1.0, 1.0, 0.0, 0.0, 0.0, 0.0,
        -1.0, 1.0, -1.0, 0.0, 0.0, 0.0,
        -1.0, 1.0, -1.0, 1.0, 0.0, 0.0,
        -1.0, 1.0, -1.0, 1.0, -1.0, 0.0,
        -1.0, 1.0, -1.0, 1.0, -1.0, 1.0,
    ]);
    ([t2, t3, t4, t5, t6, t7], t)
}

/// Hand-written corrected terms of appendix A.1: (k, the coupling coefficients with
/// M_ij = k_ij cos(θi − θj)), indices 0..6 for θ2..θ7.
fn corrected_k() -> [[f64; 6]; 6] {
    let a = SEED000;
    let (mf, ms, mt, mh) = (a.m_f, a.m_s, a.m_t, a.m_h);
    let (ls, lt, lgs, lgt, lgh, lgf) = (a.l_s, a.l_t, a.l_gs, a.l_gt, a.l_gh, a.l_gf);
    let mut k = [[0.0; 6]; 6];
    k[0][0] = a.i_s + ms * lgs * lgs + (mh + 2.0 * mt + ms + mf) * ls * ls;
    k[0][1] = (mt * lgt + (mh + mt + ms + mf) * lt) * ls;
    k[0][2] = mh * lgh * ls;
    k[0][3] = -(mt * (lt - lgt) + (ms + mf) * lt) * ls;
    k[0][4] = -(ms * (ls - lgs) + mf * ls) * ls;
    k[0][5] = -mf * lgf * ls;
    k[1][1] = a.i_t + mt * lgt * lgt + (mh + mt + ms + mf) * lt * lt;
    k[1][2] = mh * lgh * lt;
    k[1][3] = -(mt * (lt - lgt) + (ms + mf) * lt) * lt;
    k[1][4] = -(ms * (ls - lgs) + mf * ls) * lt;
    k[1][5] = -mf * lgf * lt;
    k[2][2] = a.i_h + mh * lgh * lgh;
    k[3][3] = a.i_t + mt * (lt - lgt).powi(2) + (ms + mf) * lt * lt;
    k[3][4] = (ms * (ls - lgs) + mf * ls) * lt;
    k[3][5] = mf * lgf * lt;
    k[4][4] = a.i_s + ms * (ls - lgs).powi(2) + mf * ls * ls;
    k[4][5] = mf * lgf * ls;
    k[5][5] = a.i_f + mf * lgf * lgf;
    for i in 0..6 {
        for j in 0..i {
            k[i][j] = k[j][i];
        }
    }
    k
}

/// Corrected potential terms: P_i = coefficient_i · g cos θi.
fn corrected_p_coeff() -> [f64; 6] {
    let a = SEED000;
    let (mf, ms, mt, mh) = (a.m_f, a.m_s, a.m_t, a.m_h);
    [
        ms * a.l_gs + (2.0 * mt + mh + ms + mf) * a.l_s,
        mt * a.l_gt + (mh + mt + ms + mf) * a.l_t,
        mh * a.l_gh,
        -(mt * (a.l_t - a.l_gt) + (ms + mf) * a.l_t),
        -(ms * (a.l_s - a.l_gs) + mf * a.l_s),
        -mf * a.l_gf,
    ]
}

#[test]
fn swing_phase_matches_lagrange_derivation() {
    let m = samples::seven_segment_swing();
    assert_eq!(m.nv(), 6);
    let mut ws = Workspace::new(&m);
    let k = corrected_k();
    let pc = corrected_p_coeff();
    let g = SEED000.g;
    let mut rng = common::Gen::new(0);
    for _ in 0..40 {
        let q: Vec<f64> = (0..6).map(|_| rng.uniform(-1.2, 1.2)).collect();
        let v: Vec<f64> = (0..6).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let (th, t) = absolute(&q);
        let thd = &t * DVector::from_column_slice(&v);
        // hand-derived M, C, P in absolute angles
        let mut m_abs = DMatrix::zeros(6, 6);
        let mut c_abs = DVector::zeros(6);
        let mut p_abs = DVector::zeros(6);
        for i in 0..6 {
            for j in 0..6 {
                m_abs[(i, j)] = k[i][j] * (th[i] - th[j]).cos();
                c_abs[i] += k[i][j] * (th[i] - th[j]).sin() * thd[j] * thd[j];
            }
            p_abs[i] = pc[i] * g * th[i].cos();
        }
        // exodyn, relative angles: M_rel = Tᵀ M_abs T, C_rel = Tᵀ C_abs, P_rel = Tᵀ P_abs
        let m_rel = crba(&m, &mut ws, &q).unwrap().clone();
        let c_rel = DVector::from_column_slice(coriolis_forces(&m, &mut ws, &q, &v).unwrap());
        let p_rel = DVector::from_column_slice(gravity_forces(&m, &mut ws, &q).unwrap());
        let tt = t.transpose();
        assert!((&m_rel - &tt * &m_abs * &t).amax() < 1e-12 * m_abs.amax(), "M");
        assert!((&c_rel - &tt * &c_abs).amax() < 1e-11 * (1.0 + c_abs.amax()), "C");
        assert!((&p_rel - &tt * &p_abs).amax() < 1e-11 * p_abs.amax(), "P");
        // and inverse dynamics: T_rel = Tᵀ (M θ̈ + C + P) with θ̈ = T q̈ (T constant)
        let a: Vec<f64> = (0..6).map(|_| rng.uniform(-5.0, 5.0)).collect();
        let thdd = &t * DVector::from_column_slice(&a);
        let tau_abs = &m_abs * thdd + &c_abs + &p_abs;
        let tau = DVector::from_column_slice(rnea(&m, &mut ws, &q, &v, &a, None).unwrap());
        assert!((tau - &tt * tau_abs).amax() < 1e-10 * (1.0 + p_abs.amax()));
    }
}

/// The printed appendix A.1 coefficients (as typeset) where they differ from the derivation;
/// each must differ (so the typo list above stays true), and the rest must agree.
#[test]
fn appendix_a1_typos_are_the_documented_ones() {
    let a = SEED000;
    let (mf, ms, mt, mh) = (a.m_f, a.m_s, a.m_t, a.m_h);
    let (ls, lt, lgs, lgt, lgh, lgf) = (a.l_s, a.l_t, a.l_gs, a.l_gt, a.l_gh, a.l_gf);
    let k = corrected_k();
    let p = corrected_p_coeff();
    // as printed
    let printed_m25 = (mt * (lt - lgt) + (ms + mf) * lt) * ls;
    let printed_m26 = (ms * (ls - lgs) + mf * ls) * ls;
    let printed_m35 = (mt * (lt - lgt) + (ms + mf) * lt) * lt;
    let printed_m36 = (ms * (ls - lgs) + mf * ls) * ls;
    let printed_m57 = -mf * lgf * lt;
    let printed_m67 = -mf * lgf * ls;
    let printed_p5 = -(ms + mf) * lt;
    let typo = |printed: f64, correct: f64| (printed - correct).abs() > 1e-3 * correct.abs();
    assert!(typo(printed_m25, k[0][3]) && (printed_m25 + k[0][3]).abs() < 1e-12, "m25: sign only");
    assert!(typo(printed_m26, k[0][4]) && (printed_m26 + k[0][4]).abs() < 1e-12, "m26: sign only");
    assert!(typo(printed_m35, k[1][3]) && (printed_m35 + k[1][3]).abs() < 1e-12, "m35: sign only");
    assert!(
        typo(printed_m36, k[1][4]) && (printed_m36 * lt / ls + k[1][4]).abs() < 1e-12,
        "m36: sign and L_s for L_t"
    );
    assert!(typo(printed_m57, k[3][5]) && (printed_m57 + k[3][5]).abs() < 1e-12, "m57: sign only");
    assert!(typo(printed_m67, k[4][5]) && (printed_m67 + k[4][5]).abs() < 1e-12, "m67: sign only");
    assert!(
        typo(printed_p5, p[3]) && (printed_p5 - mt * (lt - lgt) - p[3]).abs() < 1e-12,
        "p5: missing thigh term"
    );
    // the printed terms that agree
    let agree =
        |printed: f64, correct: f64| (printed - correct).abs() < 1e-12 * correct.abs().max(1.0);
    assert!(agree(a.i_s + ms * lgs * lgs + (mh + 2.0 * mt + ms + mf) * ls * ls, k[0][0]));
    assert!(agree((mt * lgt + (mh + mt + ms + mf) * lt) * ls, k[0][1]));
    assert!(agree(mh * lgh * ls, k[0][2]));
    assert!(agree(-mf * lgf * ls, k[0][5]));
    assert!(agree(a.i_t + mt * lgt * lgt + (mh + mt + ms + mf) * lt * lt, k[1][1]));
    assert!(agree(mh * lgh * lt, k[1][2]));
    assert!(agree(-mf * lgf * lt, k[1][5]));
    assert!(agree(a.i_h + mh * lgh * lgh, k[2][2]));
    assert!(k[2][3] == 0.0 && k[2][4] == 0.0 && k[2][5] == 0.0);
    assert!(agree(a.i_t + mt * (lt - lgt).powi(2) + (ms + mf) * lt * lt, k[3][3]));
    assert!(agree((ms * (ls - lgs) + mf * ls) * lt, k[3][4]));
    assert!(agree(a.i_s + ms * (ls - lgs).powi(2) + mf * ls * ls, k[4][4]));
    assert!(agree(a.i_f + mf * lgf * lgf, k[5][5]));
    assert!(agree(ms * lgs + (2.0 * mt + mh + ms + mf) * ls, p[0]));
    assert!(agree(mt * lgt + (mh + mt + ms + mf) * lt, p[1]));
    assert!(agree(mh * lgh, p[2]));
    assert!(agree(-(ms * (ls - lgs) + mf * ls), p[4]));
    assert!(agree(-mf * lgf, p[5]));
}
