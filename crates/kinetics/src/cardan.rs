//! Cardan (Tait–Bryan) and proper Euler angles: composition and decomposition for all twelve
//! sequences, with the sequence a parameter.
//!
//! Rotations about mobile (body-fixed) axes: `R = R_a(θ₁) · R_b(θ₂) · R_c(θ₃)`, as seed 004
//! (`004_991144a3c20917b4.txt`) Eq. 1 writes `R_xyz = R_x R_y R_z`. Its decomposition
//! (Eqs. 2–5) generalises to any sequence with the parity sign `s` of the axis permutation
//! (docs/theory/gait-kinematics-kinetics.md, Eqs. K1–K4). Note: seed 004 Eq. 1 prints
//! `sin φ_z` at element (1,3); the derivation gives `sin φ_y` there (and Eq. 5 uses it so),
//! the tests check the derivation.

use nalgebra::Matrix3;

/// A rotation sequence over mobile axes: six Cardan (three distinct axes) and six proper Euler
/// (first axis repeated) sequences.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sequence {
    /// x, then y, then z (seed 001 and 004; Grood & Suntay knee: flexion, ab/adduction, rotation).
    XYZ,
    /// x, z, y.
    XZY,
    /// y, x, z.
    YXZ,
    /// y, z, x.
    YZX,
    /// z, x, y (ISB hip and ankle with z the flexion axis: Wu et al. 2002).
    ZXY,
    /// z, y, x.
    ZYX,
    /// x, y, x.
    XYX,
    /// x, z, x.
    XZX,
    /// y, x, y.
    YXY,
    /// y, z, y.
    YZY,
    /// z, x, z.
    ZXZ,
    /// z, y, z.
    ZYZ,
}

impl Sequence {
    /// All twelve sequences.
    pub const ALL: [Sequence; 12] = [
        Sequence::XYZ,
        Sequence::XZY,
        Sequence::YXZ,
        Sequence::YZX,
        Sequence::ZXY,
        Sequence::ZYX,
        Sequence::XYX,
        Sequence::XZX,
        Sequence::YXY,
        Sequence::YZY,
        Sequence::ZXZ,
        Sequence::ZYZ,
    ];

    /// Axis indices (0 = x, 1 = y, 2 = z) in rotation order.
    pub fn axes(self) -> [usize; 3] {
        match self {
            Sequence::XYZ => [0, 1, 2],
            Sequence::XZY => [0, 2, 1],
            Sequence::YXZ => [1, 0, 2],
            Sequence::YZX => [1, 2, 0],
            Sequence::ZXY => [2, 0, 1],
            Sequence::ZYX => [2, 1, 0],
            Sequence::XYX => [0, 1, 0],
            Sequence::XZX => [0, 2, 0],
            Sequence::YXY => [1, 0, 1],
            Sequence::YZY => [1, 2, 1],
            Sequence::ZXZ => [2, 0, 2],
            Sequence::ZYZ => [2, 1, 2],
        }
    }

    /// True for proper Euler sequences (first and third axis the same).
    pub fn is_proper_euler(self) -> bool {
        let a = self.axes();
        a[0] == a[2]
    }

    /// Parses "XYZ", "zxy", ... (case-insensitive).
    pub fn parse(text: &str) -> Option<Sequence> {
        Sequence::ALL.into_iter().find(|s| format!("{s:?}").eq_ignore_ascii_case(text.trim()))
    }
}

/// Elementary rotation about axis `axis` (0, 1, 2) by `angle` [rad].
pub fn elementary(axis: usize, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    match axis {
        0 => Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
        1 => Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        _ => Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
    }
}

/// `R = R_a(θ₁) R_b(θ₂) R_c(θ₃)` for the sequence's axes `a, b, c` (seed 004 Eq. 1), angles [rad].
pub fn compose(sequence: Sequence, angles: [f64; 3]) -> Matrix3<f64> {
    let a = sequence.axes();
    elementary(a[0], angles[0]) * elementary(a[1], angles[1]) * elementary(a[2], angles[2])
}

/// Angles of a decomposed rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decomposition {
    /// θ₁, θ₂, θ₃ [rad]. θ₂ ∈ [−π/2, π/2] for Cardan, [0, π] for proper Euler sequences;
    /// θ₁, θ₃ ∈ (−π, π].
    pub angles: [f64; 3],
    /// True when the middle rotation is at its singularity (θ₂ = ±90° Cardan, 0 or 180° Euler):
    /// only θ₁ ± θ₃ is defined; θ₃ is then set to 0 and θ₁ carries the whole rotation.
    pub gimbal_lock: bool,
}

/// Below this value of cos θ₂ (Cardan) or sin θ₂ (Euler) the decomposition is at gimbal lock.
pub const GIMBAL_TOLERANCE: f64 = 1e-9;

/// Decomposes a rotation matrix into the sequence's three angles (seed 004 Eqs. 2–5,
/// generalised: theory Eqs. K2–K4). `r` must be a rotation (orthonormal, det +1).
pub fn decompose(sequence: Sequence, r: &Matrix3<f64>) -> Decomposition {
    let [i, j, c] = sequence.axes();
    // k: the axis not in {i, j}; s: +1 when (i, j, k) is a cyclic permutation of (x, y, z).
    let k = 3 - i - j;
    let s = if (j + 3 - i) % 3 == 1 { 1.0 } else { -1.0 };
    let at = |row: usize, col: usize| r[(row, col)];
    if c != i {
        // Cardan: R[i][k] = s sin θ₂, R[j][k] = −s sin θ₁ cos θ₂, R[k][k] = cos θ₁ cos θ₂,
        // R[i][j] = −s cos θ₂ sin θ₃, R[i][i] = cos θ₂ cos θ₃.
        let cos2 = at(i, i).hypot(at(i, j));
        let theta2 = (s * at(i, k)).atan2(cos2);
        if cos2 < GIMBAL_TOLERANCE {
            return locked(r, i, j, k, s, theta2);
        }
        let theta1 = (-s * at(j, k)).atan2(at(k, k));
        let theta3 = (-s * at(i, j)).atan2(at(i, i));
        Decomposition { angles: [theta1, theta2, theta3], gimbal_lock: false }
    } else {
        // Proper Euler: R[i][i] = cos θ₂, R[j][i] = sin θ₁ sin θ₂, R[k][i] = −s cos θ₁ sin θ₂,
        // R[i][j] = sin θ₂ sin θ₃, R[i][k] = s sin θ₂ cos θ₃.
        let sin2 = at(i, j).hypot(at(i, k));
        let theta2 = sin2.atan2(at(i, i));
        if sin2 < GIMBAL_TOLERANCE {
            return locked(r, i, j, k, s, theta2);
        }
        let theta1 = at(j, i).atan2(-s * at(k, i));
        let theta3 = at(i, j).atan2(s * at(i, k));
        Decomposition { angles: [theta1, theta2, theta3], gimbal_lock: false }
    }
}

/// Gimbal lock: with θ₃ = 0, `R = R_i(θ₁) R_j(θ₂)` and `R e_j = R_i(θ₁) e_j`, so
/// `R[j][j] = cos θ₁`, `R[k][j] = s sin θ₁` (theory Eq. K4).
fn locked(r: &Matrix3<f64>, _i: usize, j: usize, k: usize, s: f64, theta2: f64) -> Decomposition {
    let theta1 = (s * r[(k, j)]).atan2(r[(j, j)]);
    Decomposition { angles: [theta1, theta2, 0.0], gimbal_lock: true }
}

/// Joint angles of the distal segment relative to the proximal one:
/// `R_rel = R_proximalᵀ R_distal` (both segment-to-lab rotations), decomposed.
pub fn joint_angles(
    sequence: Sequence,
    proximal: &Matrix3<f64>,
    distal: &Matrix3<f64>,
) -> Decomposition {
    decompose(sequence, &(proximal.transpose() * distal))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Matrix3<f64>, b: &Matrix3<f64>, tol: f64) -> bool {
        (a - b).abs().max() < tol
    }

    #[test]
    fn seed_004_eq1_is_rx_ry_rz() {
        // Element (1,3) of R_x R_y R_z is sin φ_y (seed 004 prints sin φ_z: a typo), (2,3) is
        // −sin φ_x cos φ_y and (3,3) cos φ_x cos φ_y as Eqs. 2 and 5 need.
        let (x, y, z) = (0.3, -0.5, 1.1);
        let r = compose(Sequence::XYZ, [x, y, z]);
        assert!((r[(0, 2)] - f64::sin(y)).abs() < 1e-15);
        assert!((r[(1, 2)] + x.sin() * y.cos()).abs() < 1e-15);
        assert!((r[(2, 2)] - x.cos() * y.cos()).abs() < 1e-15);
        assert!((r[(0, 0)] - y.cos() * z.cos()).abs() < 1e-15);
        assert!((r[(0, 1)] + y.cos() * z.sin()).abs() < 1e-15);
        // Eqs. 2, 3, 5.
        let d = decompose(Sequence::XYZ, &r);
        assert!((d.angles[0] - (-r[(1, 2)]).atan2(r[(2, 2)])).abs() < 1e-15);
        assert!((d.angles[2] - (-r[(0, 1)]).atan2(r[(0, 0)])).abs() < 1e-15);
        let rxy = r * elementary(2, z).transpose(); // Eq. 4
        assert!((d.angles[1] - rxy[(0, 2)].atan2(rxy[(0, 0)])).abs() < 1e-12);
    }

    #[test]
    fn all_twelve_sequences_round_trip() {
        let sets: [[f64; 3]; 4] =
            [[0.3, -0.5, 1.1], [-2.9, 0.2, 2.5], [1.0, 1.4, -0.7], [0.01, -1.2, 3.0]];
        for seq in Sequence::ALL {
            for a in sets {
                let mut a = a;
                if seq.is_proper_euler() {
                    a[1] = a[1].abs() + 0.05; // θ₂ ∈ (0, π)
                }
                let r = compose(seq, a);
                let d = decompose(seq, &r);
                assert!(!d.gimbal_lock);
                for (got, want) in d.angles.iter().zip(a) {
                    assert!((got - want).abs() < 1e-12, "{seq:?} {a:?} -> {:?}", d.angles);
                }
                assert!(close(&compose(seq, d.angles), &r, 1e-12));
            }
        }
    }

    #[test]
    fn gimbal_lock_is_flagged_and_still_reproduces_the_rotation() {
        use std::f64::consts::FRAC_PI_2;
        for seq in Sequence::ALL {
            for mid in if seq.is_proper_euler() {
                [0.0, std::f64::consts::PI]
            } else {
                [FRAC_PI_2, -FRAC_PI_2]
            } {
                let r = compose(seq, [0.4, mid, -0.9]);
                let d = decompose(seq, &r);
                assert!(d.gimbal_lock, "{seq:?} {mid}");
                assert_eq!(d.angles[2], 0.0);
                assert!(close(&compose(seq, d.angles), &r, 1e-12), "{seq:?} {mid}: {:?}", d.angles);
            }
        }
        // Close to, but not at, the singularity: still exact.
        let r = compose(Sequence::ZXY, [0.4, FRAC_PI_2 - 1e-6, -0.9]);
        let d = decompose(Sequence::ZXY, &r);
        assert!(!d.gimbal_lock);
        assert!(close(&compose(Sequence::ZXY, d.angles), &r, 1e-9));
    }

    #[test]
    fn relative_angles_do_not_depend_on_the_lab_frame() {
        let lab = compose(Sequence::ZYX, [0.7, -0.2, 1.9]);
        let prox = lab * compose(Sequence::XYZ, [0.1, 0.2, 0.3]);
        let want = [0.5, -0.25, 0.15];
        let dist = prox * compose(Sequence::ZXY, want);
        let d = joint_angles(Sequence::ZXY, &prox, &dist);
        for (g, w) in d.angles.iter().zip(want) {
            assert!((g - w).abs() < 1e-12);
        }
        assert_eq!(Sequence::parse("zxy"), Some(Sequence::ZXY));
        assert_eq!(Sequence::parse("abc"), None);
    }
}
