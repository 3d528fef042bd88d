//! Closed-form position of Assur dyads (docs/theory/linkage.md Eqs. 1–9; seed 003
//! `003_64053849cb45ee17.txt` Eqs. 2–13).
//!
//! RRR: the middle joint M of two links of lengths l1 (from the known joint P1) and l2 (from P2)
//! satisfies the loop closure `P1 + l1 e(φ1) = P2 + l2 e(φ2)`; eliminating φ2 gives the
//! trigonometric equation `A sin φ1 + B cos φ1 + C = 0` (seed 003 Eq. 7 form) with
//! `a = P2 − P1`, `A = 2 a_y l1`, `B = 2 a_x l1`, `C = l2² − |a|² − l1²`, solved by the tangent
//! half-angle substitution `φ1 = 2 atan((A ± √(A² + B² − C²)) / (B − C))` (seed 003 Eq. 6).
//! The "+" root puts M on the left of the directed line P1 → P2.
//!
//! RRP: the middle joint lies on a line `L0 + t u` (the slider's joint, carried along the guide)
//! at distance l1 from P1: `t² + 2 (w·u) t + |w|² − l1² = 0`, `w = L0 − P1`.

use crate::mechanism::Branch;
use crate::vec2::Vec2;

/// Outcome of a dyad position solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DyadSolution {
    /// The middle joint [m] and |sin| of the angle between the dyad's two links (the transmission
    /// quality: 1 at a right angle, 0 at a dead centre).
    Assembled {
        /// Middle joint, world frame [m].
        mid: Vec2,
        /// |sin| of the angle between the links at the middle joint.
        sine: f64,
    },
    /// No real solution: the links cannot reach.
    Open {
        /// Distance between the outer joints (RRR) or from P1 to the line (RRP) [m].
        distance: f64,
        /// Smallest reachable distance [m].
        min_reach: f64,
        /// Largest reachable distance [m].
        max_reach: f64,
    },
}

/// Roots of `A sin φ + B cos φ + C = 0` by the tangent half-angle substitution (seed 003 Eq. 6),
/// `(φ₊, φ₋)` for the "+" and "−" signs; `None` when `A² + B² < C²` (no real root).
///
/// Where `B − C` is near zero (a root near φ = π, where tan(φ/2) is unbounded) the equivalent
/// form `φ = atan2(A, B) ± acos(−C/√(A² + B²))` is used instead.
pub fn half_angle_roots(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    let disc = a * a + b * b - c * c;
    if !(disc >= 0.0) {
        return None;
    }
    let rho = (a * a + b * b).sqrt();
    let root = disc.sqrt();
    let denom = b - c;
    if denom.abs() > 1e-9 * rho.max(c.abs()) {
        // φ = 2 atan((A ± √(A² + B² − C²)) / (B − C))
        Some((2.0 * ((a + root) / denom).atan(), 2.0 * ((a - root) / denom).atan()))
    } else {
        let base = a.atan2(b);
        let delta = (-c / rho).clamp(-1.0, 1.0).acos();
        Some((base + delta, base - delta))
    }
}

/// The RRR dyad: middle joint at distance `l1` from `p1` and `l2` from `p2`, on the `branch`
/// side of the directed line `p1 → p2`. Evaluated in the vector form of the same root as
/// Eq. 6 (no trigonometric call): with d = |p2 − p1|, the foot of M on the line is at
/// `a = (l1² − l2² + d²)/(2d)` from p1 and M is `h = √(l1² − a²)` off it, to the left for
/// `Left` (φ1 = ang(p2 − p1) + acos(a/l1), the "+" root of Eq. 6); [`rrr_half_angle`] is the
/// literal tangent half-angle evaluation.
pub fn rrr(p1: Vec2, p2: Vec2, l1: f64, l2: f64, branch: Branch) -> DyadSolution {
    let d = p2 - p1;
    let dist = d.norm();
    if !(dist > 0.0) {
        return DyadSolution::Open {
            distance: dist,
            min_reach: (l1 - l2).abs(),
            max_reach: l1 + l2,
        };
    }
    let a = (l1 * l1 - l2 * l2 + dist * dist) / (2.0 * dist);
    let h2 = l1 * l1 - a * a;
    // tolerate round-off at an exact dead centre
    if h2 < -1e-12 * l1 * l1 {
        return DyadSolution::Open {
            distance: dist,
            min_reach: (l1 - l2).abs(),
            max_reach: l1 + l2,
        };
    }
    let h = h2.max(0.0).sqrt();
    let u = d * (1.0 / dist);
    let off = match branch {
        Branch::Left => h,
        Branch::Right => -h,
    };
    let mid = p1 + u * a + u.perp() * off;
    // |sin| of the angle at M: twice the triangle's area over l1 l2
    let sine = (dist * h / (l1 * l2)).abs();
    DyadSolution::Assembled { mid, sine }
}

/// The RRR dyad by the tangent half-angle formula of seed 003 (Eqs. 6–7):
/// `A sin φ1 + B cos φ1 + C = 0`, `A = 2 a_y l1`, `B = 2 a_x l1`, `C = l2² − |a|² − l1²`,
/// `a = p2 − p1`; `Left` takes the "+" root. Same result as [`rrr`].
pub fn rrr_half_angle(p1: Vec2, p2: Vec2, l1: f64, l2: f64, branch: Branch) -> DyadSolution {
    let a = p2 - p1;
    let dist = a.norm();
    let open =
        DyadSolution::Open { distance: dist, min_reach: (l1 - l2).abs(), max_reach: l1 + l2 };
    let (ca, cb, cc) = (2.0 * a.y * l1, 2.0 * a.x * l1, l2 * l2 - a.norm_sq() - l1 * l1);
    let Some((phi_plus, phi_minus)) = half_angle_roots(ca, cb, cc) else { return open };
    let phi1 = match branch {
        Branch::Left => phi_plus,
        Branch::Right => phi_minus,
    };
    let mid = p1 + Vec2::from_angle(phi1) * l1;
    let sine = ((p1 - mid).cross(p2 - mid) / (l1 * l2)).abs();
    DyadSolution::Assembled { mid, sine }
}

/// Which side of the directed line `p1 → p2` point `m` is on.
pub fn side(p1: Vec2, p2: Vec2, m: Vec2) -> Branch {
    if (p2 - p1).cross(m - p1) >= 0.0 { Branch::Left } else { Branch::Right }
}

/// The RRP dyad: middle joint on the line `line0 + t·u` (`u` unit) at distance `l1` from `p1`.
/// `Branch::Left` takes the larger `t` (ahead along `u`), `Right` the smaller.
pub fn rrp(p1: Vec2, line0: Vec2, u: Vec2, l1: f64, branch: Branch) -> DyadSolution {
    let w = line0 - p1;
    let wu = w.dot(u);
    let h = w.cross(u).abs(); // distance from p1 to the line
    let disc = wu * wu - w.norm_sq() + l1 * l1;
    if disc < -1e-12 * l1 * l1 {
        return DyadSolution::Open { distance: h, min_reach: 0.0, max_reach: l1 };
    }
    let root = disc.max(0.0).sqrt();
    let t = match branch {
        Branch::Left => -wu + root,
        Branch::Right => -wu - root,
    };
    let mid = line0 + u * t;
    // angle between the rod (p1 → mid) and the guide: sine = |cos(rod, normal)| = root / l1
    let sine = if l1 > 0.0 { root / l1 } else { 0.0 };
    DyadSolution::Assembled { mid, sine }
}

/// Branch of an RRP solution `m` on the line `line0 + t u` relative to the foot of the
/// perpendicular from `p1`.
pub fn rrp_side(p1: Vec2, line0: Vec2, u: Vec2, m: Vec2) -> Branch {
    let foot_t = -(line0 - p1).dot(u);
    if (m - line0).dot(u) >= foot_t { Branch::Left } else { Branch::Right }
}
