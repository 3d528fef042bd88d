//! Passive joint moments of hip, knee and ankle from their angles (`exodyn device passive`;
//! seed 000 Eq. 4, docs/theory/device.md).

use std::fmt::Write as _;
use std::path::PathBuf;

use exodyn_device::passive::{
    SagittalAngles, SagittalJoint, anderson_pandy, riener_edrich_1999, seed000_table1,
};
use exodyn_report::Provenance;

use super::table::provenance;
use super::window::{Analysis, Want, Window, angle_input, input_paths, select};

/// The passive-moment model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PassiveForm {
    /// Seed 000 Eq. 4 with Riener & Edrich (1999) coefficients.
    RienerEdrich,
    /// Anderson–Pandy exponential joint limits (3dpredictsim coefficients).
    AndersonPandy,
    /// Seed 000 Table 1 spring-damper, T = k θ + c θ̇ (θ̇ by finite differences).
    Table1,
}

impl PassiveForm {
    /// The name the command line gives it: `riener-edrich`, `anderson-pandy`, `table1`.
    pub fn name(self) -> &'static str {
        match self {
            PassiveForm::RienerEdrich => "riener-edrich",
            PassiveForm::AndersonPandy => "anderson-pandy",
            PassiveForm::Table1 => "table1",
        }
    }
}

/// Options of `exodyn device passive`.
#[derive(Debug, Clone)]
pub struct PassiveOptions {
    /// Input table (CSV with `time` first, STO or MOT) holding the three joint angles; or
    /// `window.analysis`.
    pub input: Option<PathBuf>,
    /// Analysis folder and window.
    pub window: Window,
    /// The model.
    pub form: PassiveForm,
    /// Column of the hip flexion angle (flexion positive).
    pub hip: String,
    /// Column of the knee flexion angle (flexion positive).
    pub knee: String,
    /// Column of the ankle dorsiflexion angle (dorsiflexion positive).
    pub ankle: String,
    /// Multiplies the knee column (−1 for OpenSim's knee_angle).
    pub knee_sign: f64,
    /// CSV angles are in degrees (an STO/MOT header's inDegrees decides for it).
    pub degrees: bool,
}

/// Passive moments over the window.
pub struct Passive {
    /// CSV: time [s], hip_passive_moment, knee_passive_moment, ankle_passive_moment [N m].
    pub csv: String,
    /// Provenance of the CSV.
    pub provenance: Provenance,
    /// The table the angles were read from.
    pub input: PathBuf,
    /// The window, said.
    pub window: String,
    /// Rows of the window.
    pub rows: usize,
    /// Per joint in [`SagittalJoint::ALL`] order: (peak moment [N m], its time [s]).
    pub peaks: [(f64, f64); 3],
}

/// Passive moments of `o.form` over the window (errors: missing columns, unknown values).
pub fn passive(o: &PassiveOptions) -> anyhow::Result<Passive> {
    let analysis = Analysis::open(&o.window)?;
    let (input, suffix) = angle_input(&o.input, analysis.as_ref())?;
    let scale = input.angle_scale(o.degrees)?;
    let name = |n: &str| suffix.map_or_else(|| n.to_string(), |s| format!("{n}_{s}"));
    let want = |n: &str, sign: f64| Want {
        input: &input,
        name: name(n),
        scale: scale * sign,
        kinetics: false,
    };
    let sel = select(
        &[want(&o.hip, 1.0), want(&o.knee, o.knee_sign), want(&o.ankle, 1.0)],
        &o.window,
        analysis.as_ref(),
    )?;
    let time = sel.time;
    let [hip, knee, ankle]: [Vec<f64>; 3] =
        sel.values.try_into().map_err(|_| anyhow::anyhow!("three angle columns expected"))?;
    let n = time.len();
    let mut out =
        String::from("time,hip_passive_moment,knee_passive_moment,ankle_passive_moment\n");
    let mut peak = [(0.0f64, 0.0f64); 3];
    let rates = match o.form {
        PassiveForm::Table1 => Some([
            exodyn_device::actuator::derivative(&time, &hip)?,
            exodyn_device::actuator::derivative(&time, &knee)?,
            exodyn_device::actuator::derivative(&time, &ankle)?,
        ]),
        _ => None,
    };
    for i in 0..n {
        let a = SagittalAngles { hip: hip[i], knee: knee[i], ankle: ankle[i] };
        let th = [a.hip, a.knee, a.ankle];
        let mut m = [0.0; 3];
        for (k, j) in SagittalJoint::ALL.into_iter().enumerate() {
            m[k] = match (o.form, &rates) {
                (PassiveForm::RienerEdrich, _) => riener_edrich_1999(j).moment(&a),
                (PassiveForm::AndersonPandy, _) => anderson_pandy(j).moment(th[k]),
                (PassiveForm::Table1, Some(r)) => seed000_table1(j).torque(th[k], r[k][i]),
                (PassiveForm::Table1, None) => 0.0, // ok: rates are computed for Table1 above
            };
            if m[k].abs() > peak[k].0.abs() {
                peak[k] = (m[k], time[i]);
            }
        }
        let _ = writeln!(out, "{},{},{},{}", time[i], m[0], m[1], m[2]);
    }
    let form = o.form.name();
    let ins = input_paths(&o.input, &None, analysis.as_ref());
    let prov = provenance(&ins.iter().map(PathBuf::as_path).collect::<Vec<_>>())?
        .setting("form", form)
        .setting("window", &sel.describe)
        .setting("columns", format!("hip={} knee={} (x{}) ankle={}", o.hip, o.knee, o.knee_sign, o.ankle))
        .setting("input_angles_in", if scale != 1.0 { "deg" } else { "rad" })
        .unit("moment", "N m")
        .unit("time", "s")
        .convention("angles: hip flexion +, knee flexion +, ankle dorsiflexion + (CONVENTIONS.md)")
        .convention(match o.form {
            PassiveForm::Table1 => "table1: torque an actuator must add to move against the joint spring-damper, T = k theta + c theta_dot (the spring acts with -T)",
            _ => "passive elastic moment exerted on the joint, positive in the direction of the joint's positive angle",
        });
    Ok(Passive {
        csv: out,
        provenance: prov,
        input: input.path.clone(),
        window: sel.describe,
        rows: n,
        peaks: peak,
    })
}
