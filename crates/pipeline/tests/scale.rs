//! `scale` as a library call on OpenSim's Gait2354 example, against OpenSim 4.6's own scaled
//! model (`crates/kinetics/tests/data/opensim_scale_reference.json`, the fixture the kinetics
//! crate's tests use): masses, inertias, joint frames and markers of the scaled-only model.

use std::path::PathBuf;

use exodyn_pipeline::UsageError;
use exodyn_pipeline::scale::{ScaleRunOptions, scale};

const KINETICS_DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../kinetics/tests/data");

fn options() -> Option<ScaleRunOptions> {
    let setup = exodyn_testdata::require("opensim-gait2354/subject01_Setup_Scale.xml")?;
    let model = exodyn_testdata::require("opensim-gait2354/Models/gait2354_simbody.osim")?;
    Some(ScaleRunOptions {
        setup,
        model: Some(model),
        markers: Some(PathBuf::from(format!("{KINETICS_DATA}/gait2354_scale_markers.xml"))),
        no_placement: true,
        ..ScaleRunOptions::default()
    })
}

#[test]
fn scales_gait2354_as_opensim_does() {
    let Some(opts) = options() else { return };
    let r = scale(&opts).unwrap();
    let fx: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{KINETICS_DATA}/opensim_scale_reference.json")).unwrap(),
    )
    .unwrap();
    let want = &fx["scaled_only"];
    let mut worst = 0.0f64;
    for seg in &r.scaled.segments {
        let b = &want["bodies"][&seg.name];
        worst = worst.max((seg.mass - b["mass"].as_f64().unwrap()).abs());
        let i = &seg.inertia;
        for (k, g) in [i[(0, 0)], i[(1, 1)], i[(2, 2)]].iter().enumerate() {
            worst = worst.max((g - b["inertia"][k].as_f64().unwrap()).abs());
        }
        let f = &want["frames"][format!("{}/parent", seg.joint.name)];
        for k in 0..3 {
            worst = worst.max((seg.joint.parent_to_joint.trans[k] - f[k].as_f64().unwrap()).abs());
        }
    }
    for f in &r.scaled.frames {
        for k in 0..3 {
            let m = want["markers"][&f.name][k].as_f64().unwrap();
            worst = worst.max((f.pose.trans[k] - m).abs());
        }
    }
    assert_eq!(r.scaled.frames.len(), 39);
    assert!(worst < 1e-14, "scaled model differs from OpenSim's by {worst:e}");
    // the subject's mass (the setup's 72.6 kg) is the scaled model's total
    let total: f64 = r.scaled.segments.iter().map(|s| s.mass).sum();
    assert!((total - 72.6).abs() < 1e-9 && r.mass == Some(72.6), "{total}");
    assert!(r.placement.is_none() && r.static_pose_sto.is_none());
    // the texts: the factor table has a row per body, the TOML reads back to the same model
    assert_eq!(r.factors_csv.lines().count(), 1 + r.factors.scales.len());
    let back =
        exodyn_model::format::toml::parse(&r.model_toml, std::path::Path::new("scaled.toml"))
            .unwrap();
    assert_eq!(back.spec.segments.len(), r.scaled.segments.len());
}

#[test]
fn a_bad_mass_is_a_usage_error() {
    let Some(opts) = options() else { return };
    let Err(e) = scale(&ScaleRunOptions { mass: Some(-1.0), ..opts }) else {
        panic!("a mass of -1 kg was taken")
    };
    assert!(e.downcast_ref::<UsageError>().is_some() && e.to_string().contains("--mass"), "{e}");
}
