//! The `--upper-body-*` options of `exodyn id` and `exodyn device balance`: a load on one body
//! at a moving point (seed 002's `f_body` on the top of the hip bone), built into an
//! [`exodyn_kinetics::body_load::BodyLoad`] for the trial's frames
//! (`exodyn_pipeline::body_load`; this file holds the options).

use std::path::PathBuf;

use exodyn_kinetics::body_load::BodyLoad;
use exodyn_model::{Model, Vec3};
use exodyn_pipeline::body_load::UpperBodyOptions;

use super::r#dyn::parse_vec3;

/// Options of an upper-body (or any carried or applied) load.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct UpperBodyArgs {
    /// Carried mass [kg] (e.g. the upper body on the hip): it pushes on the body with
    /// F = m (g − a), a the acceleration of the point (--upper-body-at from the model's
    /// kinematics, or --upper-body-trajectory measured).
    #[arg(long)]
    pub upper_body_mass: Option<f64>,
    /// A constant force fx,fy,fz [N] in the lab frame (instead of --upper-body-mass).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub upper_body_force: Option<Vec3>,
    /// With --upper-body-force: a constant free moment mx,my,mz [N m], lab frame.
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub upper_body_moment: Option<Vec3>,
    /// The load over time from a file (.mot/.sto/.csv): columns fx, fy, fz [N], optional mx, my,
    /// mz [N m] and px, py, pz [m] (the point, lab frame), interpolated linearly at the trial's
    /// times.
    #[arg(long)]
    pub upper_body_load: Option<PathBuf>,
    /// Where the load acts: a frame or marker of the model (it moves with its segment).
    #[arg(long)]
    pub upper_body_at: Option<String>,
    /// Where the load acts: a marker trajectory file (.trc or .c3d) with --upper-body-marker;
    /// filtered like the coordinates, accelerations by central differences.
    #[arg(long)]
    pub upper_body_trajectory: Option<PathBuf>,
    /// The marker of --upper-body-trajectory.
    #[arg(long)]
    pub upper_body_marker: Option<String>,
    /// The segment the load acts on (default: the segment of --upper-body-at).
    #[arg(long)]
    pub upper_body_segment: Option<String>,
}

impl UpperBodyArgs {
    /// The pipeline's options from the command line's.
    pub fn options(&self) -> UpperBodyOptions {
        UpperBodyOptions {
            upper_body_mass: self.upper_body_mass,
            upper_body_force: self.upper_body_force,
            upper_body_moment: self.upper_body_moment,
            upper_body_load: self.upper_body_load.clone(),
            upper_body_at: self.upper_body_at.clone(),
            upper_body_trajectory: self.upper_body_trajectory.clone(),
            upper_body_marker: self.upper_body_marker.clone(),
            upper_body_segment: self.upper_body_segment.clone(),
        }
    }

    /// True when any load option is given ([`UpperBodyOptions::is_given`]).
    pub fn is_given(&self) -> bool {
        self.options().is_given()
    }

    /// A short description for the provenance ([`UpperBodyOptions::describe`]).
    pub fn describe(&self) -> String {
        self.options().describe()
    }

    /// The load at the trial `times` [s], or `None` when no load option is given
    /// ([`UpperBodyOptions::build`]).
    pub fn build(
        &self,
        model: &Model,
        times: &[f64],
        lowpass_hz: Option<f64>,
        digests: &mut Vec<(String, String)>,
    ) -> anyhow::Result<Option<BodyLoad>> {
        self.options().build(model, times, lowpass_hz, digests)
    }
}
