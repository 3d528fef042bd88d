//! Where a design sampled: the checks an optimiser's candidate needs before it is trusted —
//! inside the convex hull of the design points? beyond the factorial core of a central
//! composite design? which evaluated design point is nearest?
//!
//! Coordinates are coded by the design's own range per input (−1 … +1 between the smallest
//! and largest sampled value), so distances weigh the inputs alike.

use super::hull::in_convex_hull;

/// The sampled region of a set of design points (natural units).
#[derive(Debug, Clone, PartialEq)]
pub struct DesignRegion {
    center: Vec<f64>,
    half: Vec<f64>,
    coded: Vec<Vec<f64>>,
    core_level: Option<Vec<f64>>,
}

impl DesignRegion {
    /// Builds the region of `points` (rows of equal length). Recognises a CCD-like design —
    /// at least 2k points with exactly one non-centre coordinate (axial or centre points) and
    /// some points with every coordinate off-centre (the factorial core) — and then records
    /// the core's largest |coded| level per input.
    pub fn new(points: &[Vec<f64>]) -> Self {
        let k = points.first().map_or(0, |p| p.len());
        let mut center = Vec::with_capacity(k);
        let mut half = Vec::with_capacity(k);
        for j in 0..k {
            let (lo, hi) = points
                .iter()
                .filter_map(|p| p.get(j))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
            center.push(0.5 * (lo + hi));
            half.push(if hi > lo { 0.5 * (hi - lo) } else { 1.0 });
        }
        let coded: Vec<Vec<f64>> = points
            .iter()
            .map(|p| {
                p.iter().zip(center.iter().zip(&half)).map(|(v, (c, h))| (v - c) / h).collect()
            })
            .collect();
        let off = |z: &f64| z.abs() > 1e-9;
        let axial = coded.iter().filter(|z| z.iter().filter(|v| off(v)).count() == 1).count();
        let core: Vec<&Vec<f64>> =
            coded.iter().filter(|z| z.len() == k && z.iter().all(off)).collect();
        let core_level = (k >= 2 && axial >= 2 * k && !core.is_empty())
            .then(|| (0..k).map(|j| core.iter().map(|z| z[j].abs()).fold(0.0, f64::max)).collect());
        DesignRegion { center, half, coded, core_level }
    }

    /// Coded coordinates of a natural-units point.
    pub fn coded(&self, x: &[f64]) -> Vec<f64> {
        x.iter().zip(self.center.iter().zip(&self.half)).map(|(v, (c, h))| (v - c) / h).collect()
    }

    /// True when `x` lies in the convex hull of the design points (tolerance 1e-7 coded).
    pub fn inside_hull(&self, x: &[f64]) -> bool {
        in_convex_hull(&self.coded, &self.coded(x), 1e-7)
    }

    /// For a CCD-like design, the inputs (indices) at which `x` lies beyond the factorial core
    /// (|coded| above the core level); `None` when the design is not CCD-like.
    pub fn beyond_core(&self, x: &[f64]) -> Option<Vec<usize>> {
        let levels = self.core_level.as_ref()?;
        let z = self.coded(x);
        Some(
            (0..z.len())
                .filter(|&j| z[j].abs() > levels.get(j).copied().unwrap_or(1.0) + 1e-9)
                .collect(),
        )
    }

    /// The core level per input of a CCD-like design.
    pub fn core_level(&self) -> Option<&[f64]> {
        self.core_level.as_deref()
    }

    /// Index of the design point nearest to `x` and the Euclidean distance in coded units.
    pub fn nearest(&self, x: &[f64]) -> Option<(usize, f64)> {
        let z = self.coded(x);
        self.coded
            .iter()
            .enumerate()
            .map(|(i, p)| (i, p.iter().zip(&z).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}
