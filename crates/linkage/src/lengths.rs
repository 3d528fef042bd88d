//! Link lengths as parameters (docs/linkage-format.md, "Link lengths"): `l_FH = 0.43` in the
//! file's `[lengths]` table (or `--set l_FH=0.43`) fixes the distance between points F and H of
//! the link carrying both. The pose is assembled from the lengths: on that link the second
//! point moves along the line from the first (its direction in the link as drawn), then the
//! whole mechanism is re-assembled at the reference crank angle by the position solve (dyads
//! keep their branches), and the points and centres of mass are rewritten at the new pose.
//! Where the drawn points disagree with a stated length, a warning says so — moving a point
//! in the file never changes a stated length silently.

use crate::analysis::Analysis;
use crate::error::LinkageError;
use crate::format::MechanismSpec;
use crate::vec2::Vec2;

/// The two point names of a length key `l_<P><Q>` or `l_<P>_<Q>`, and the spec link (index into
/// `spec.links`) carrying both.
pub fn resolve(spec: &MechanismSpec, key: &str) -> Result<(usize, String, String), LinkageError> {
    let bad = |m: String| LinkageError::Invalid {
        file: spec.name.clone(),
        field: format!("length \"{key}\""),
        message: m,
    };
    let Some(rest) = key.strip_prefix("l_") else {
        return Err(
            bad("a length is named l_<P><Q> (e.g. l_FH) after two points of a link".into()),
        );
    };
    let names: Vec<&str> = spec.points.iter().map(|p| p.name.as_str()).collect();
    let mut pairs = Vec::new();
    if let Some((a, b)) = rest.split_once('_')
        && names.contains(&a)
        && names.contains(&b)
    {
        pairs.push((a.to_string(), b.to_string()));
    }
    for i in 1..rest.len() {
        if !rest.is_char_boundary(i) {
            continue;
        }
        let (a, b) = rest.split_at(i);
        if names.contains(&a) && names.contains(&b) && !pairs.iter().any(|p| p.0 == a && p.1 == b) {
            pairs.push((a.to_string(), b.to_string()));
        }
    }
    let found: Vec<(usize, String, String)> = pairs
        .into_iter()
        .filter_map(|(a, b)| {
            spec.links
                .iter()
                .position(|l| l.points.contains(&a) && l.points.contains(&b))
                .map(|li| (li, a, b))
        })
        .collect();
    match found.len() {
        1 => Ok(found.into_iter().next().unwrap_or_default()),
        0 => Err(bad(format!(
            "no link carries both points of \"{rest}\" (points: {}); write l_<P>_<Q> for \
             multi-letter names",
            names.join(", ")
        ))),
        _ => Err(bad(format!(
            "\"{rest}\" splits into point names in more than one way; write l_<P>_<Q>"
        ))),
    }
}

/// Assembles the pose of `spec` from its `lengths`; returns the new spec and one warning per
/// length the drawn points did not match.
pub fn assemble(spec: &MechanismSpec) -> Result<(MechanismSpec, Vec<String>), LinkageError> {
    if spec.lengths.is_empty() {
        return Ok((spec.clone(), Vec::new()));
    }
    let mut mech = spec.build()?;
    let mut warnings = Vec::new();
    for (key, &len) in &spec.lengths {
        let bad = |m: String| LinkageError::Invalid {
            file: spec.name.clone(),
            field: format!("length \"{key}\""),
            message: m,
        };
        if !(len > 0.0 && len.is_finite()) {
            return Err(bad(format!("{len} m: a length must be a positive number [m]")));
        }
        let (li, pa, pb) = resolve(spec, key)?;
        let l = li + 1;
        let (ia, ib) = match (mech.point_id(&pa), mech.point_id(&pb)) {
            (Some(a), Some(b)) => (a, b),
            _ => return Err(bad("points not found".into())),
        };
        let local =
            |id: usize| mech.links[l].points.iter().find(|(p, _)| *p == id).map(|(_, s)| *s);
        let (Some(sa), Some(sb)) = (local(ia), local(ib)) else {
            return Err(bad(format!("link \"{}\" does not carry both points", mech.links[l].name)));
        };
        let d = sb - sa;
        let drawn = d.norm();
        if !(drawn > 0.0) {
            return Err(bad(format!("points {pa} and {pb} coincide; draw them apart")));
        }
        if (drawn - len).abs() > 1e-9 * len.max(1.0) {
            warnings.push(format!(
                "{}: {key} = {len} m, but points {pa} and {pb} are drawn {drawn:.6} m apart; \
                 the pose is assembled from the length ({pb} moved along {pa}→{pb} on link \"{}\")",
                spec.name, mech.links[l].name
            ));
        }
        let nb = sa + d * (len / drawn);
        for (p, s) in mech.links[l].points.iter_mut() {
            if *p == ib {
                *s = nb;
            }
        }
        for j in mech.joints.iter_mut().filter(|j| j.point == ib) {
            if j.a == l {
                j.s_a = nb;
            }
            if j.b == l {
                j.s_b = nb;
            }
        }
        for ld in mech.loads.iter_mut().filter(|x| x.link == l && x.point == pb) {
            ld.local = nb;
        }
        if let Some(np) = mech.points.get_mut(ib).filter(|np| np.link == l) {
            np.local = nb;
        }
    }
    let mut an = Analysis::new(&mech)?;
    an.solve_position(mech.driver.phi_ref).map_err(|e| LinkageError::Invalid {
        file: spec.name.clone(),
        field: "lengths".into(),
        message: format!("the mechanism does not assemble with these lengths: {e}"),
    })?;
    let mut out = spec.clone();
    for (i, p) in out.points.iter_mut().enumerate() {
        let v: Vec2 = mech.point_position(&an.q, i);
        p.at = [v.x, v.y];
    }
    for (i, l) in out.links.iter_mut().enumerate() {
        let pose = mech.pose(&an.q, i + 1);
        if l.com.is_some() {
            l.com = Some([pose.pos.x, pose.pos.y]);
        }
    }
    // loads and angles refer to names: unchanged; the driver's reference angle follows the
    // new B: phi0 stays as written
    Ok((out, warnings))
}

#[cfg(test)]
#[path = "tests/lengths_unit.rs"]
mod tests;
