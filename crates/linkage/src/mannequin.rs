//! Mannequin coupling: human segments (thigh, shank) carried rigidly by the links they are
//! strapped to (seed 003 §5.3: the exoskeleton's hip and knee joints aligned with the
//! mannequin's, the thigh carried by the femur link and the shank by the tibia link), adding
//! their mass and inertia to those links by the parallel-axis theorem (docs/theory/linkage.md
//! Eq. 28). The segment parameters come from the caller (e.g. `exodyn-model`'s anthropometry),
//! so this crate stays free of the body model.

use crate::error::LinkageError;
use crate::format::MechanismSpec;
use crate::vec2::Vec2;

/// A human segment to be carried by a link, lying along the line from a proximal to a distal
/// point of that link (e.g. thigh: hip F → knee H).
#[derive(Debug, Clone, PartialEq)]
pub struct CarriedSegment {
    /// Name for reports, e.g. "thigh".
    pub name: String,
    /// Mass [kg].
    pub mass: f64,
    /// Distance of its centre of mass from the proximal point, along the line [m].
    pub com_from_proximal: f64,
    /// Moment of inertia about its centre of mass, flexion axis [kg m²].
    pub inertia_com: f64,
}

/// Adds `seg` to link `link` of `spec`, its centre of mass on the line `proximal → distal`
/// (point names of the reference pose). Errors name the missing link or point.
pub fn carry_segment(
    spec: &mut MechanismSpec,
    link: &str,
    proximal: &str,
    distal: &str,
    seg: &CarriedSegment,
) -> Result<(), LinkageError> {
    let bad = |field: String, message: String| LinkageError::Invalid {
        file: spec.name.clone(),
        field,
        message,
    };
    if !(seg.mass >= 0.0 && seg.inertia_com >= 0.0 && seg.com_from_proximal.is_finite()) {
        return Err(bad(
            format!("segment \"{}\"", seg.name),
            "mass and inertia must be ≥ 0".into(),
        ));
    }
    let at = |name: &str| {
        spec.points.iter().find(|p| p.name == name).map(|p| Vec2::new(p.at[0], p.at[1]))
    };
    let p0 = at(proximal).ok_or_else(|| {
        bad(format!("segment \"{}\"", seg.name), format!("no point \"{proximal}\""))
    })?;
    let p1 = at(distal).ok_or_else(|| {
        bad(format!("segment \"{}\"", seg.name), format!("no point \"{distal}\""))
    })?;
    let axis = p1 - p0;
    let len = axis.norm();
    if !(len > 0.0) {
        return Err(bad(
            format!("segment \"{}\"", seg.name),
            "proximal and distal coincide".into(),
        ));
    }
    let name = spec.name.clone();
    let l =
        spec.links.iter_mut().find(|l| l.name == link).ok_or_else(|| LinkageError::Invalid {
            file: name,
            field: format!("segment \"{}\"", seg.name),
            message: format!("no link \"{link}\""),
        })?;
    let c_seg = p0 + axis * (seg.com_from_proximal / len);
    let c_link = match l.com {
        Some(c) => Vec2::new(c[0], c[1]),
        None => Vec2::ZERO,
    };
    let m = l.mass + seg.mass;
    if !(m > 0.0) {
        return Ok(());
    }
    let c = (c_link * l.mass + c_seg * seg.mass) * (1.0 / m);
    // J = J_link + m_link |c_link − c|² + J_seg + m_seg |c_seg − c|²
    let j = l.inertia
        + l.mass * (c_link - c).norm_sq()
        + seg.inertia_com
        + seg.mass * (c_seg - c).norm_sq();
    l.mass = m;
    l.com = Some([c.x, c.y]);
    l.inertia = j;
    Ok(())
}
