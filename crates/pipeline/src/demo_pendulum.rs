//! `exodyn demo` part: an OpenSim pendulum swung along q = 30° sin 2πt (100 Hz), through the
//! `.osim` reader and the OpenSim-compatible ID pipeline, against the closed form
//! τ = (I + m l²) q̈ + m g l sin q (I = 0.05 kg m² about the centre of mass, m = 2 kg,
//! l = 0.6 m). Writes `pendulum.osim`, `pendulum_ik.mot` and `pendulum_id.sto` into the demo folder.

use std::path::Path;

use exodyn_kinetics::coordinate_id::{
    CoordinateIdSettings, DerivativeMode, coordinate_inverse_dynamics,
};
use exodyn_mocap::{Table, write_sto};
use exodyn_report::{Provenance, write_atomic};

/// The demo's pendulum: one OpenSim body on a PinJoint (mass 2 kg, centre of mass 0.6 m below
/// the pin, Izz 0.05 kg m² about it).
const DEMO_OSIM: &str = r#"<OpenSimDocument Version="40000"><Model name="pendulum"><Ground name="ground"/>
<gravity>0 -9.80665 0</gravity>
<BodySet><objects><Body name="rod"><mass>2</mass><mass_center>0 -0.6 0</mass_center>
<inertia>0.05 0.01 0.05 0 0 0</inertia></Body></objects></BodySet>
<JointSet><objects><PinJoint name="pin"><socket_parent_frame>/ground</socket_parent_frame>
<socket_child_frame>/bodyset/rod</socket_child_frame>
<coordinates><Coordinate name="swing"/></coordinates></PinJoint></objects></JointSet>
</Model></OpenSimDocument>
"#;

/// `exodyn demo` part: an OpenSim pendulum swung along q = 30° sin 2πt (100 Hz), through the
/// `.osim` reader and the OpenSim-compatible ID pipeline, against the closed form
/// τ = (I + m l²) q̈ + m g l sin q.
pub fn demo_part(dir: &Path) -> anyhow::Result<String> {
    let model_path = dir.join("pendulum.osim");
    std::fs::write(&model_path, DEMO_OSIM)?;
    let osim = exodyn_model::osim::read(&model_path)?;
    let model = osim.spec.compile()?;
    let w = 2.0 * std::f64::consts::PI;
    let mut coords = Table::new("pendulum_ik", vec!["swing".into()], true);
    for i in 0..=200 {
        let t = i as f64 / 100.0;
        coords.push_row(t, &[30.0 * (w * t).sin()])?;
    }
    let ik_path = dir.join("pendulum_ik.mot");
    write_atomic(&ik_path, write_sto(&coords, &[])?.as_bytes(), true)?;
    let settings = CoordinateIdSettings {
        start: Some(0.5),
        end: Some(1.5),
        mode: DerivativeMode::OpenSimCompat,
        ..Default::default()
    };
    let r = coordinate_inverse_dynamics(&osim, &model, &coords, None, &settings)?;
    let a = 30f64.to_radians();
    let worst = r
        .time
        .iter()
        .zip(&r.values)
        .map(|(t, v)| {
            let (q, qdd) = (a * (w * t).sin(), -a * w * w * (w * t).sin());
            (v - ((0.05 + 2.0 * 0.36) * qdd + 2.0 * 9.80665 * 0.6 * q.sin())).abs()
        })
        .fold(0.0, f64::max);
    let mut table = Table::new("Inverse Dynamics Generalized Forces", r.labels.clone(), false);
    for (t, v) in r.time.iter().zip(&r.values) {
        table.push_row(*t, std::slice::from_ref(v))?;
    }
    let out = dir.join("pendulum_id.sto");
    let prov = Provenance::for_this_run().unit("moment", "N m").setting("mode", "opensim-compat");
    write_atomic(&out, write_sto(&table, &prov.sto_lines())?.as_bytes(), true)?;
    Ok(format!(
        "OpenSim pendulum ({}): {} frames through the .osim reader and the OpenSim-compatible ID; max |τ − closed form| = {worst:.1e} N m; wrote {}",
        model_path.display(),
        r.time.len(),
        out.display()
    ))
}
