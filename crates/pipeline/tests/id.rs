//! `osim_id` as a library call against OpenSim's own inverse dynamics of its Gait2354 example
//! (`OutputReference/ResultsInverseDynamics/inverse_dynamics.sto`, shipped with the example).

use exodyn_pipeline::UsageError;
use exodyn_pipeline::id::{OsimIdOptions, osim_id};

#[test]
fn osim_id_reproduces_opensim_gait2354() {
    let Some(d) = exodyn_testdata::require("opensim-gait2354") else { return };
    let opts = OsimIdOptions {
        model: d.join("OutputReference/subject01_simbody.osim"),
        coordinates: d.join("OutputReference/subject01_walk1_ik.mot"),
        external_loads: Some(d.join("subject01_walk1_grf.xml")),
        lowpass_hz: Some(6.0),
        start: Some(0.4),
        end: Some(1.6),
        opensim_compat: true,
        ..OsimIdOptions::default()
    };
    let r = osim_id(&opts).unwrap();
    let theirs = exodyn_mocap::read_sto(
        &d.join("OutputReference/ResultsInverseDynamics/inverse_dynamics.sto"),
    )
    .unwrap();
    assert_eq!(r.table.columns, theirs.columns);
    assert_eq!(r.table.n_rows(), 73);
    assert_eq!(r.n_forces, 2);
    let worst =
        r.table.data.iter().zip(&theirs.data).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(worst < 0.01, "max |diff| {worst} N m");
    // The text is the table.
    let back = exodyn_mocap::sto::parse_sto(&r.sto, std::path::Path::new("id.sto")).unwrap();
    assert_eq!(back.data, r.table.data);
    // A refused option is a usage error, before anything is read.
    let e = osim_id(&OsimIdOptions { lowpass_hz: Some(0.0), ..opts }).unwrap_err();
    assert!(e.downcast_ref::<UsageError>().is_some() && e.to_string().contains("> 0 Hz"), "{e}");
}
