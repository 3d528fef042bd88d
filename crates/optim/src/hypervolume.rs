//! Hypervolume indicator of a set of points (all objectives minimised) with respect to a
//! reference point: exact for every dimension by slicing along the last objective (the HSO
//! scheme, While et al. 2006), with an O(n log n) sweep in 2-D; 3-D costs O(n² log n).
//! docs/theory/rsm-nsga2.md, Eq. (15).

use crate::OptimError;
use crate::sorting::dominates;

/// Lebesgue measure of the region dominated by `points` and bounded by `reference`.
/// Points that do not strictly dominate the reference in every objective add nothing.
pub fn hypervolume<F: AsRef<[f64]>>(points: &[F], reference: &[f64]) -> Result<f64, OptimError> {
    let d = reference.len();
    if d == 0 {
        return Err(OptimError::Dimension { what: "empty reference point".into() });
    }
    if let Some(p) = points.iter().find(|p| p.as_ref().len() != d) {
        return Err(OptimError::Dimension {
            what: format!("a point has {} objectives, the reference point {d}", p.as_ref().len()),
        });
    }
    let inside: Vec<Vec<f64>> = points
        .iter()
        .map(|p| p.as_ref().to_vec())
        .filter(|p| p.iter().zip(reference).all(|(a, r)| a < r))
        .collect();
    Ok(hv(inside, reference))
}

fn hv(mut pts: Vec<Vec<f64>>, r: &[f64]) -> f64 {
    let d = r.len();
    if pts.is_empty() {
        return 0.0;
    }
    match d {
        1 => r[0] - pts.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
        2 => {
            // sweep in f0; a point adds the strip below the lowest f1 seen so far
            pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
            let mut prev_y = r[1];
            let mut area = 0.0;
            for p in &pts {
                if p[1] < prev_y {
                    area += (r[0] - p[0]) * (prev_y - p[1]);
                    prev_y = p[1];
                }
            }
            area
        }
        _ => {
            // slice along the last objective: between consecutive levels z_i, z_{i+1} the
            // cross-section is the (d−1)-D hypervolume of the points with f_{d−1} ≤ z_i
            pts.sort_by(|a, b| a[d - 1].total_cmp(&b[d - 1]));
            let mut vol = 0.0;
            let mut slab: Vec<Vec<f64>> = Vec::with_capacity(pts.len());
            for i in 0..pts.len() {
                let p = &pts[i];
                let q: Vec<f64> = p[..d - 1].to_vec();
                if !slab.iter().any(|s| dominates(s, &q) || s == &q) {
                    slab.retain(|s| !dominates(&q, s));
                    slab.push(q);
                }
                let z_next = pts.get(i + 1).map_or(r[d - 1], |n| n[d - 1]);
                let depth = z_next - p[d - 1];
                if depth > 0.0 {
                    vol += hv(slab.clone(), &r[..d - 1]) * depth;
                }
            }
            vol
        }
    }
}
