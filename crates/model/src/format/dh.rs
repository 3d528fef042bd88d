//! Denavit–Hartenberg tables: a third way to write a serial chain (seed 001 builds its
//! ARGO model this way).
//!
//! Each row `i` gives link `i`'s parameters and its joint. With `θᵢ = q + theta` (revolute) or
//! `dᵢ = q + d` (prismatic):
//!
//! - **standard** (Denavit & Hartenberg 1955; Spong et al. 2006, §3.2):
//!   `ⁱ⁻¹Tᵢ = Rz(θᵢ) · Tz(dᵢ) · Tx(aᵢ) · Rx(αᵢ)`; joint `i` moves about (along) `zᵢ₋₁`;
//! - **modified** (Craig 2005, §3.4): `ⁱ⁻¹Tᵢ = Rx(αᵢ₋₁) · Tx(aᵢ₋₁) · Rz(θᵢ) · Tz(dᵢ)`, where
//!   row `i` holds `αᵢ₋₁, aᵢ₋₁` of the previous link; joint `i` moves about (along) `zᵢ`.
//!
//! Link `i`'s segment frame is DH frame `i`; its centre of mass and inertia are given in it.
//! In exodyn's joint terms (`parent_X_segment = parent_to_joint · X_J(q) · child_to_joint⁻¹`):
//! standard: `parent_to_joint = I`, `child_to_joint⁻¹ = Rz(theta) Tz(d) Tx(a) Rx(α)`;
//! modified: `parent_to_joint = Rx(α) Tx(a)`, `child_to_joint⁻¹ = Rz(theta) Tz(d)`;
//! `X_J(q) = Rz(q)` or `Tz(q)` (both commute with the constant `Rz(theta) Tz(d)` that follows).

use super::LoadError;
use super::toml::{Ctx, OriginToml, inertia_matrix};
use crate::{JointKind, JointSpec, ModelSpec, Pose, Rot3, SegmentSpec, Vec3};
use serde::Deserialize;
use toml::Spanned;

/// Which DH convention a table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Convention {
    /// `Rz(θ) Tz(d) Tx(a) Rx(α)`.
    #[default]
    Standard,
    /// Craig's `Rx(α) Tx(a) Rz(θ) Tz(d)`.
    Modified,
}

/// The `[dh]` table of a model file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DhToml {
    #[serde(default)]
    convention: Convention,
    /// Segment the chain hangs from (empty: the world).
    parent: Option<String>,
    /// Placement of DH frame 0 in the parent (or world).
    #[serde(default)]
    base: OriginToml,
    #[serde(default)]
    link: Vec<DhLinkToml>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DhLinkToml {
    name: Spanned<String>,
    /// Joint name (default: the link's name with `_joint`).
    joint: Option<String>,
    #[serde(rename = "type", default = "revolute")]
    kind: String,
    #[serde(default)]
    a: f64,
    #[serde(default)]
    alpha: f64,
    #[serde(default)]
    d: f64,
    #[serde(default)]
    theta: f64,
    #[serde(default)]
    mass: f64,
    #[serde(default)]
    com: [f64; 3],
    #[serde(default)]
    inertia: Vec<f64>,
}

fn revolute() -> String {
    "revolute".into()
}

/// One DH row in exodyn's joint terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    /// Link length a [m].
    pub a: f64,
    /// Link twist α [rad].
    pub alpha: f64,
    /// Link offset d [m] (constant part, for a prismatic joint).
    pub d: f64,
    /// Joint angle θ [rad] (constant part, for a revolute joint).
    pub theta: f64,
    /// True for a prismatic joint (q adds to d), false for revolute (q adds to θ).
    pub prismatic: bool,
}

impl DhRow {
    /// `(parent_to_joint, child_to_joint)` of this row's joint.
    pub fn joint_frames(&self, convention: Convention) -> (Pose, Pose) {
        let rz = Pose::from_rotation(Rot3::rot_z(self.theta));
        let tz = Pose::from_translation(Vec3::new(0.0, 0.0, self.d));
        let tx = Pose::from_translation(Vec3::new(self.a, 0.0, 0.0));
        let rx = Pose::from_rotation(Rot3::rot_x(self.alpha));
        match convention {
            Convention::Standard => {
                (Pose::identity(), rz.compose(&tz).compose(&tx).compose(&rx).inverse())
            }
            Convention::Modified => (rx.compose(&tx), rz.compose(&tz).inverse()),
        }
    }

    /// The 4×4 homogeneous transform `ⁱ⁻¹Tᵢ` at joint value `q`, written out from the textbook
    /// matrices (used to check [`DhRow::joint_frames`]).
    pub fn matrix(&self, convention: Convention, q: f64) -> nalgebra::Matrix4<f64> {
        let (theta, d) =
            if self.prismatic { (self.theta, self.d + q) } else { (self.theta + q, self.d) };
        let (st, ct) = theta.sin_cos();
        let (sa, ca) = self.alpha.sin_cos();
        let a = self.a;
        match convention {
            // Spong (3.10).
            Convention::Standard => nalgebra::Matrix4::new(
                ct,
                -st * ca,
                st * sa,
                a * ct, //
                st,
                ct * ca,
                -ct * sa,
                a * st, //
                0.0,
                sa,
                ca,
                d, //
                0.0,
                0.0,
                0.0,
                1.0,
            ),
            // Craig (3.6).
            Convention::Modified => nalgebra::Matrix4::new(
                ct,
                -st,
                0.0,
                a, //
                st * ca,
                ct * ca,
                -sa,
                -sa * d, //
                st * sa,
                ct * sa,
                ca,
                ca * d, //
                0.0,
                0.0,
                0.0,
                1.0,
            ),
        }
    }
}

/// Appends the chain of a `[dh]` table to `spec`, link `i` the child of link `i − 1`.
pub(crate) fn append_chain(spec: &mut ModelSpec, t: &DhToml, ctx: &Ctx) -> Result<(), LoadError> {
    let mut parent = t.parent.clone().filter(|p| !p.is_empty());
    for (i, l) in t.link.iter().enumerate() {
        let name = l.name.get_ref();
        let prismatic = match l.kind.as_str() {
            "revolute" => false,
            "prismatic" => true,
            k => {
                return Err(ctx.err(
                    l.name.span(),
                    format!(
                        "DH link `{name}`: unknown joint type `{k}` (hint: revolute or prismatic)"
                    ),
                ));
            }
        };
        let row = DhRow { a: l.a, alpha: l.alpha, d: l.d, theta: l.theta, prismatic };
        let (mut parent_to_joint, child_to_joint) = row.joint_frames(t.convention);
        if i == 0 {
            parent_to_joint = t.base.pose().compose(&parent_to_joint);
        }
        let inertia = inertia_matrix(&l.inertia).ok_or_else(|| {
            ctx.err(l.name.span(), format!("DH link `{name}`: inertia needs 3 or 6 values [kg m²]"))
        })?;
        let kind = if prismatic {
            JointKind::Prismatic { axis: Vec3::z() }
        } else {
            JointKind::Revolute { axis: Vec3::z() }
        };
        let joint_name = l.joint.clone().unwrap_or_else(|| format!("{name}_joint"));
        let mut joint = JointSpec::new(joint_name, kind);
        joint.parent_to_joint = parent_to_joint;
        joint.child_to_joint = child_to_joint;
        spec.segments.push(SegmentSpec {
            name: name.clone(),
            parent: parent.clone(),
            joint,
            mass: l.mass,
            com: Vec3::from(l.com),
            inertia,
        });
        parent = Some(name.clone());
    }
    Ok(())
}
