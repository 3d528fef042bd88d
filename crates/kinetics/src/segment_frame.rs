//! Segment frames from markers: the classic three-marker construction, and the least-squares
//! rigid fit for three or more markers (Söderkvist & Wedin 1993, *J Biomech* 26:1473–1477;
//! Challis 1995, *J Biomech* 28:733–737) that tolerates missing markers.
//!
//! Theory: docs/theory/gait-kinematics-kinetics.md, Eqs. K5–K7.

use nalgebra::{Matrix3, Vector3};

use crate::KineticsError;

/// A segment frame in the lab: `p_lab = rotation · p_local + origin`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentFrame {
    /// Segment-to-lab rotation (columns: the segment axes in lab coordinates).
    pub rotation: Matrix3<f64>,
    /// Origin in the lab [m].
    pub origin: Vector3<f64>,
}

impl SegmentFrame {
    /// A lab point expressed in this frame.
    pub fn to_local(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.transpose() * (p - self.origin)
    }
    /// A local point expressed in the lab.
    pub fn to_lab(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.origin
    }
}

fn unit(v: Vector3<f64>, what: &str) -> Result<Vector3<f64>, KineticsError> {
    let n = v.norm();
    if n.is_finite() && n > 1e-9 {
        Ok(v / n)
    } else {
        Err(KineticsError::DegenerateFrame { what: what.to_string() })
    }
}

/// Frame from three points (Eq. K5): the `primary` axis (0 = x, 1 = y, 2 = z) points from
/// `origin` to `axis_point`; the `secondary` axis lies in the plane of the three points, on the
/// side of `plane_point`, orthogonal to the primary; the third completes a right-handed frame.
/// Errors when points coincide, are collinear or missing (NaN).
pub fn frame_from_three(
    origin: Vector3<f64>,
    axis_point: Vector3<f64>,
    plane_point: Vector3<f64>,
    primary: usize,
    secondary: usize,
) -> Result<SegmentFrame, KineticsError> {
    if primary > 2 || secondary > 2 || primary == secondary {
        return Err(KineticsError::DegenerateFrame {
            what: format!("axes {primary} and {secondary} must be two different axes of 0, 1, 2"),
        });
    }
    let e1 = unit(axis_point - origin, "origin and axis point coincide or are missing")?;
    let v = plane_point - origin;
    let e2 = unit(v - e1 * e1.dot(&v), "the three points are collinear or missing")?;
    let third = 3 - primary - secondary;
    // Right-handed: e_third = e_primary × e_secondary when (primary, secondary) is cyclic.
    let cyclic = (secondary + 3 - primary) % 3 == 1;
    let e3 = if cyclic { e1.cross(&e2) } else { e2.cross(&e1) };
    let mut r = Matrix3::zeros();
    r.set_column(primary, &e1);
    r.set_column(secondary, &e2);
    r.set_column(third, &e3);
    Ok(SegmentFrame { rotation: r, origin })
}

/// Result of a least-squares rigid fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidFit {
    /// The fitted frame: `measured ≈ rotation · reference + origin`.
    pub frame: SegmentFrame,
    /// Root-mean-square marker residual [m] over the markers used.
    pub rms: f64,
    /// Number of markers used (finite in both sets).
    pub used: usize,
}

/// Least-squares rigid transformation from `reference` (marker positions in the segment frame)
/// to `measured` (the same markers in the lab) by SVD (Eqs. K6–K7): with centroids removed,
/// `H = Σ rᵢ mᵢᵀ = U Σ Vᵀ`, `R = V diag(1, 1, det(V Uᵀ)) Uᵀ`, `t = m̄ − R r̄`. Markers with a
/// NaN coordinate are skipped; at least three non-collinear markers must remain.
pub fn fit_rigid(
    reference: &[Vector3<f64>],
    measured: &[Vector3<f64>],
) -> Result<RigidFit, KineticsError> {
    if reference.len() != measured.len() {
        return Err(KineticsError::Mismatch {
            what: format!("{} reference markers but {} measured", reference.len(), measured.len()),
        });
    }
    let ok = |a: &Vector3<f64>, b: &Vector3<f64>| a.iter().chain(b.iter()).all(|v| v.is_finite());
    let (mut rc, mut mc, mut n) = (Vector3::zeros(), Vector3::zeros(), 0usize);
    for (r, m) in reference.iter().zip(measured) {
        if ok(r, m) {
            rc += r;
            mc += m;
            n += 1;
        }
    }
    if n < 3 {
        return Err(KineticsError::TooFewMarkers { found: n, needed: 3 });
    }
    rc /= n as f64;
    mc /= n as f64;
    let mut h = Matrix3::zeros();
    for (r, m) in reference.iter().zip(measured) {
        if ok(r, m) {
            h += (r - rc) * (m - mc).transpose();
        }
    }
    let svd = h.svd(true, true);
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return Err(KineticsError::DegenerateFrame {
            what: "SVD of the marker cross-covariance failed".into(),
        });
    };
    // Rank check: collinear markers leave two singular values ~0 and the rotation undefined.
    let sv = svd.singular_values;
    let largest = sv.max();
    let mut sorted = [sv[0], sv[1], sv[2]];
    sorted.sort_by(|a, b| b.total_cmp(a));
    if largest.is_nan() || largest <= 0.0 || sorted[1] < 1e-10 * largest {
        return Err(KineticsError::DegenerateFrame { what: "the markers are collinear".into() });
    }
    let v = v_t.transpose();
    let d = (v * u.transpose()).determinant().signum();
    let rot = v * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * u.transpose();
    let origin = mc - rot * rc;
    let mut ss = 0.0;
    for (r, m) in reference.iter().zip(measured) {
        if ok(r, m) {
            ss += (rot * r + origin - m).norm_squared();
        }
    }
    Ok(RigidFit {
        frame: SegmentFrame { rotation: rot, origin },
        rms: (ss / n as f64).sqrt(),
        used: n,
    })
}
