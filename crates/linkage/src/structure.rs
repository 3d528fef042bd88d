//! Structural analysis: decomposition of a mechanism into its driving link and Assur groups
//! (RRR and RRP dyads), in the order they can be solved; what does not decompose becomes one
//! group solved by Newton–Raphson loop closure (docs/theory/linkage.md §2).
//!
//! Ordered this way, the constraint Jacobian Φ_q is block lower-triangular: each group's
//! equations involve only its own links and links located before it.

use crate::constraints::{Equation, EquationKind, equations};
use crate::dyad::{rrp_side, side};
use crate::error::LinkageError;
use crate::mechanism::{Branch, GROUND, JointId, JointKind, LinkId, Mechanism, SolverChoice};
use crate::vec2::Vec2;

/// How a group's position is found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GroupKind {
    /// The driven link: its rotation is the crank law, its position follows the driven joint.
    Crank {
        /// The driven link.
        link: LinkId,
        /// The already located link at the driven joint.
        known: LinkId,
    },
    /// RRR dyad: links `l1` (joints `j1`, `jm`) and `l2` (joints `jm`, `j2`).
    Rrr {
        /// First link.
        l1: LinkId,
        /// Second link.
        l2: LinkId,
        /// Outer joint of `l1` (to a located link).
        j1: JointId,
        /// Middle joint.
        jm: JointId,
        /// Outer joint of `l2`.
        j2: JointId,
        /// Side of the directed line j1 → j2 of the middle joint.
        branch: Branch,
    },
    /// RRP dyad: link `l1` (revolute `j1` to a located link, revolute `jm` to `l2`) and slider
    /// `l2` (prismatic `j2` to a located link).
    Rrp {
        /// The rod.
        l1: LinkId,
        /// The slider.
        l2: LinkId,
        /// Outer revolute of the rod.
        j1: JointId,
        /// Middle revolute.
        jm: JointId,
        /// The prismatic joint.
        j2: JointId,
        /// Larger (`Left`) or smaller (`Right`) slide coordinate.
        branch: Branch,
    },
    /// Links solved together by Newton–Raphson loop closure.
    Newton,
}

/// A group of links located together, with its equations.
#[derive(Debug, Clone)]
pub struct Group {
    /// How it is solved.
    pub kind: GroupKind,
    /// Name for messages, e.g. `B-E-D` (the dyad's joints).
    pub name: String,
    /// Its links.
    pub links: Vec<LinkId>,
    /// Its equations (indices into [`Plan::equations`]).
    pub equations: Vec<usize>,
    /// Number of unknowns = number of rows (3 per link).
    pub dim: usize,
}

/// The solution order of a mechanism.
#[derive(Debug, Clone)]
pub struct Plan {
    /// All constraint equations (joints in order, then the driver).
    pub equations: Vec<Equation>,
    /// Groups in solution order.
    pub groups: Vec<Group>,
    /// First row of each equation in the global Φ (equation order).
    pub row_of: Vec<usize>,
}

/// Joint-point coordinates on link `l` of joint `j` (`None` when `l` is not one of its links).
pub fn local_on(mech: &Mechanism, j: JointId, l: LinkId) -> Option<Vec2> {
    let jt = mech.joints.get(j)?;
    if jt.a == l {
        Some(jt.s_a)
    } else if jt.b == l {
        Some(jt.s_b)
    } else {
        None
    }
}

/// The other link of joint `j`.
pub fn other(mech: &Mechanism, j: JointId, l: LinkId) -> Option<LinkId> {
    let jt = mech.joints.get(j)?;
    if jt.a == l {
        Some(jt.b)
    } else if jt.b == l {
        Some(jt.a)
    } else {
        None
    }
}

impl Plan {
    /// Decomposes `mech` (or puts everything in one Newton group when its solver is "newton").
    pub fn new(mech: &Mechanism) -> Result<Plan, LinkageError> {
        let eqs = equations(mech);
        let mut row_of = Vec::with_capacity(eqs.len());
        let mut r = 0;
        for e in &eqs {
            row_of.push(r);
            r += e.rows;
        }
        let nl = mech.links.len();
        let mut known = vec![false; nl];
        if let Some(k) = known.get_mut(GROUND) {
            *k = true;
        }
        let mut used = vec![false; eqs.len()];
        let mut groups = Vec::new();
        let joint_eq =
            |j: JointId| eqs.iter().position(|e| e.joint == j && e.kind != EquationKind::Driver);
        let driver_eq = eqs.iter().position(|e| e.kind == EquationKind::Driver);
        let pname = |j: JointId| {
            mech.joints
                .get(j)
                .and_then(|jt| mech.points.get(jt.point))
                .map(|p| p.name.clone())
                .unwrap_or_default()
        };
        if mech.solver == SolverChoice::Dyads {
            loop {
                let mut progress = false;
                // the crank
                if let (Some(de), Some(dj)) = (driver_eq, mech.joints.get(mech.driver.joint))
                    && !used[de]
                {
                    {
                        let (k, u) = if known[dj.a] && !known[dj.b] {
                            (dj.a, dj.b)
                        } else if known[dj.b] && !known[dj.a] {
                            (dj.b, dj.a)
                        } else {
                            (usize::MAX, usize::MAX)
                        };
                        if let Some(je) = joint_eq(mech.driver.joint).filter(|_| k != usize::MAX) {
                            used[de] = true;
                            used[je] = true;
                            known[u] = true;
                            groups.push(Group {
                                kind: GroupKind::Crank { link: u, known: k },
                                name: pname(mech.driver.joint),
                                links: vec![u],
                                equations: vec![je, de],
                                dim: 3,
                            });
                            progress = true;
                        }
                    }
                }
                if let Some(g) = find_dyad(mech, &eqs, &used, &known, &pname) {
                    for &e in &g.equations {
                        used[e] = true;
                    }
                    for &l in &g.links {
                        known[l] = true;
                    }
                    groups.push(g);
                    progress = true;
                }
                if !progress {
                    break;
                }
            }
        }
        let rest: Vec<LinkId> = (1..nl).filter(|&l| !known[l]).collect();
        let rest_eqs: Vec<usize> = (0..eqs.len()).filter(|&e| !used[e]).collect();
        for &e in &rest_eqs {
            let eq = &eqs[e]; // ok: e < eqs.len()
            if known[eq.a] && known[eq.b] {
                return Err(LinkageError::Invalid {
                    file: mech.name.clone(),
                    field: format!("joint \"{}\"", pname(eq.joint)),
                    message: "is redundant: both its links are already located by the other \
                              joints; remove it"
                        .into(),
                });
            }
        }
        if !rest.is_empty() {
            let rows: usize = rest_eqs.iter().map(|&e| eqs[e].rows).sum(); // ok: e < len
            if rows != 3 * rest.len() {
                return Err(LinkageError::Mobility {
                    mechanism: mech.name.clone(),
                    mobility: 3 * rest.len() as i64 - rows as i64,
                    hint: "the links that do not form dyads are not constrained exactly once"
                        .into(),
                });
            }
            let names: Vec<&str> = rest.iter().map(|&l| mech.links[l].name.as_str()).collect();
            groups.push(Group {
                kind: GroupKind::Newton,
                name: format!("loop of {}", names.join(", ")),
                dim: 3 * rest.len(),
                links: rest,
                equations: rest_eqs,
            });
        }
        Ok(Plan { equations: eqs, groups, row_of })
    }

    /// Largest group dimension.
    pub fn max_dim(&self) -> usize {
        self.groups.iter().map(|g| g.dim).max().unwrap_or(0)
    }
}

fn find_dyad(
    mech: &Mechanism,
    eqs: &[Equation],
    used: &[bool],
    known: &[bool],
    pname: &dyn Fn(JointId) -> String,
) -> Option<Group> {
    let free = |e: usize| !used[e] && eqs[e].kind != EquationKind::Driver;
    let rev = |e: usize| eqs[e].kind == EquationKind::Revolute;
    let pri = |e: usize| eqs[e].kind == EquationKind::Prismatic;
    let n = eqs.len();
    for em in (0..n).filter(|&e| free(e) && rev(e)) {
        let m = eqs[em];
        if known[m.a] || known[m.b] {
            continue;
        }
        for (l1, l2) in [(m.a, m.b), (m.b, m.a)] {
            // outer revolute of l1 to a located link
            let Some(e1) = (0..n).find(|&e| {
                e != em
                    && free(e)
                    && rev(e)
                    && touches(&eqs[e], l1)
                    && known_other(&eqs[e], l1, known)
            }) else {
                continue;
            };
            // outer joint of l2: revolute (RRR) or prismatic (RRP)
            for e2 in (0..n).filter(|&e| {
                e != em
                    && e != e1
                    && free(e)
                    && touches(&eqs[e], l2)
                    && known_other(&eqs[e], l2, known)
            }) {
                let (j1, jm, j2) = (eqs[e1].joint, m.joint, eqs[e2].joint);
                let name = format!("{}-{}-{}", pname(j1), pname(jm), pname(j2));
                let override_branch = mech.branches.iter().find(|(j, _)| *j == jm).map(|(_, b)| *b);
                let reference = |j: JointId| {
                    mech.joints.get(j).and_then(|jt| mech.points.get(jt.point)).map(|p| p.reference)
                };
                let (p1, pm, p2) = (reference(j1)?, reference(jm)?, reference(j2)?);
                if rev(e2) {
                    let branch = override_branch.unwrap_or_else(|| side(p1, p2, pm));
                    return Some(Group {
                        kind: GroupKind::Rrr { l1, l2, j1, jm, j2, branch },
                        name,
                        links: vec![l1, l2],
                        equations: vec![e1, em, e2],
                        dim: 6,
                    });
                }
                if pri(e2) {
                    let jt = mech.joints.get(j2)?;
                    let JointKind::Prismatic { axis } = jt.kind else { continue };
                    // the guide is link a of the prismatic joint: the slider must be its b
                    if jt.b != l2 {
                        continue;
                    }
                    let guide_point = p2; // reference pose: guide frame = world
                    let offset = local_on(mech, jm, l2)? - jt.s_b;
                    let branch = override_branch
                        .unwrap_or_else(|| rrp_side(p1, guide_point + offset, axis, pm));
                    return Some(Group {
                        kind: GroupKind::Rrp { l1, l2, j1, jm, j2, branch },
                        name,
                        links: vec![l1, l2],
                        equations: vec![e1, em, e2],
                        dim: 6,
                    });
                }
            }
        }
    }
    None
}

fn touches(e: &Equation, l: LinkId) -> bool {
    e.a == l || e.b == l
}

fn known_other(e: &Equation, l: LinkId, known: &[bool]) -> bool {
    let o = if e.a == l { e.b } else { e.a };
    known.get(o).copied().unwrap_or(false)
}
