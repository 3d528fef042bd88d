//! Terrain as a polyline: the boundary of the solid ground, vertices in order of non-decreasing
//! x (vertical risers allowed), solid below it (docs/theory/walking.md §2). Built-in profiles:
//! level ground, a ramp of a slope, stairs of a rise and tread.
//!
//! A contact point's penetration is its distance to the nearest segment when it lies inside the
//! solid (below the polyline), with the unit normal pointing out of the solid (from the point
//! to its nearest point on the boundary).

use crate::error::LinkageError;
use crate::vec2::Vec2;

/// A terrain polyline.
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    /// Vertices [m], x non-decreasing.
    pub vertices: Vec<Vec2>,
}

/// How deep a point is inside the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Penetration {
    /// Depth δ > 0 [m].
    pub depth: f64,
    /// Outward unit normal of the ground at the nearest boundary point.
    pub normal: Vec2,
}

/// Largest half-width of terrain beyond the first/last vertex the built-in profiles add [m].
pub const TERRAIN_REACH: f64 = 1000.0;

impl Terrain {
    /// A polyline from vertices; an error when fewer than two, not finite, or x decreases.
    pub fn new(vertices: Vec<Vec2>) -> Result<Self, LinkageError> {
        let bad = |m: String| LinkageError::Invalid {
            file: "terrain".into(),
            field: "vertices".into(),
            message: m,
        };
        if vertices.len() < 2 {
            return Err(bad("a terrain needs at least two vertices".into()));
        }
        for (i, w) in vertices.windows(2).enumerate() {
            if !(w[0].is_finite() && w[1].is_finite()) {
                return Err(bad(format!("vertex {} is not finite", i + 1)));
            }
            if w[1].x < w[0].x {
                return Err(bad(format!(
                    "vertex {} has x = {} m below the previous {} m; x must not decrease",
                    i + 2,
                    w[1].x,
                    w[0].x
                )));
            }
        }
        Ok(Terrain { vertices })
    }

    /// Level ground at height `y` [m].
    pub fn level(y: f64) -> Self {
        Terrain { vertices: vec![Vec2::new(-TERRAIN_REACH, y), Vec2::new(TERRAIN_REACH, y)] }
    }

    /// Level ground at height `y` up to `x0`, then a plane rising at `slope` [rad] in the
    /// direction `dir` (+1: towards +x, −1: towards −x) from `x0` on.
    pub fn ramp(y: f64, x0: f64, slope: f64, dir: f64) -> Self {
        let rise = TERRAIN_REACH * slope.tan();
        let (a, b) = if dir >= 0.0 {
            (Vec2::new(-TERRAIN_REACH, y), Vec2::new(x0 + TERRAIN_REACH, y + rise))
        } else {
            (Vec2::new(x0 - TERRAIN_REACH, y + rise), Vec2::new(TERRAIN_REACH, y))
        };
        Terrain { vertices: vec![a, Vec2::new(x0, y), b] }
    }

    /// A whole plane through (0, y) at `slope` [rad] (an inclined plane with no level part).
    pub fn incline(y: f64, slope: f64) -> Self {
        let r = TERRAIN_REACH * slope.tan();
        Terrain {
            vertices: vec![Vec2::new(-TERRAIN_REACH, y - r), Vec2::new(TERRAIN_REACH, y + r)],
        }
    }

    /// Level ground at `y` to `x0`, then `steps` steps of `rise` and `tread` [m] climbing in the
    /// direction `dir` (±1), level again after the last.
    pub fn stairs(y: f64, x0: f64, rise: f64, tread: f64, steps: usize, dir: f64) -> Self {
        let s = if dir >= 0.0 { 1.0 } else { -1.0 };
        let mut v = vec![Vec2::new(x0 - s * TERRAIN_REACH, y), Vec2::new(x0, y)];
        let mut h = y;
        for k in 0..steps {
            let x = x0 + s * tread * k as f64;
            h += rise;
            v.push(Vec2::new(x, h));
            v.push(Vec2::new(x + s * tread, h));
        }
        let last = v.last().copied().unwrap_or_default();
        v.push(Vec2::new(last.x + s * TERRAIN_REACH, h));
        if s < 0.0 {
            v.reverse();
        }
        Terrain { vertices: v }
    }

    /// Height of the highest boundary point above `x` [m] (risers: the upper end).
    pub fn height_at(&self, x: f64) -> f64 {
        let v = &self.vertices;
        let mut best = f64::NEG_INFINITY;
        let i = v.partition_point(|p| p.x < x).saturating_sub(1);
        for k in i.saturating_sub(1)..(i + 3).min(v.len()) {
            if k + 1 >= v.len() {
                break;
            }
            let (a, b) = (v[k], v[k + 1]);
            if x >= a.x && x <= b.x {
                let y = if b.x > a.x {
                    a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)
                } else {
                    a.y.max(b.y)
                };
                best = best.max(y);
            }
        }
        if best.is_finite() {
            best
        } else if x < v[0].x {
            v[0].y
        } else {
            v[v.len() - 1].y
        }
    }

    /// The penetration of point `p` (`None` when it is above the ground). Only the segments
    /// within `reach` [m] of `p` in x are examined (a point cannot be deeper than that).
    pub fn penetration(&self, p: Vec2, reach: f64) -> Option<Penetration> {
        let v = &self.vertices;
        if p.y > self.height_at(p.x) {
            return None;
        }
        let lo = v.partition_point(|q| q.x < p.x - reach).saturating_sub(1);
        let hi = v.partition_point(|q| q.x <= p.x + reach).min(v.len() - 1);
        let mut best: Option<(f64, Vec2, Vec2)> = None;
        for k in lo..hi.max(lo + 1) {
            if k + 1 >= v.len() {
                break;
            }
            let (a, b) = (v[k], v[k + 1]);
            let ab = b - a;
            let len2 = ab.norm_sq();
            let t = if len2 > 0.0 { ((p - a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
            let c = a + ab * t;
            let d2 = (c - p).norm_sq();
            if best.is_none_or(|(bd, _, _)| d2 < bd) {
                // outward normal of the segment: left of a → b (solid below)
                let n =
                    if len2 > 0.0 { ab.perp() * (1.0 / len2.sqrt()) } else { Vec2::new(0.0, 1.0) };
                best = Some((d2, c, n));
            }
        }
        let (d2, c, n_seg) = best?;
        let depth = d2.sqrt();
        // inside the solid: the normal from the point to the boundary; at a corner the
        // direction p → c, on a face the face's normal
        let normal = if depth > 1e-12 {
            let u = (c - p) * (1.0 / depth);
            if u.dot(n_seg) > 0.0 { u } else { n_seg }
        } else {
            n_seg
        };
        Some(Penetration { depth, normal })
    }
}

#[cfg(test)]
#[path = "tests/terrain_unit.rs"]
mod tests;
