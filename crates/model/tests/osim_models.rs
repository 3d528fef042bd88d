//! The OpenSim models in the shared validation data load, with their published structure.

use exodyn_model::osim::{self, MotionType};

fn load(rel: &str) -> Option<osim::OsimModel> {
    let path = exodyn_testdata::require(rel)?;
    Some(osim::read(&path).unwrap_or_else(|e| panic!("{rel}: {e}")))
}

fn names(m: &osim::OsimModel) -> Vec<&str> {
    m.coordinates.iter().map(|c| c.name.as_str()).collect()
}

#[test]
fn gait2354_subject01_and_generic() {
    for (rel, mass, markers) in [
        ("opensim-gait2354/OutputReference/subject01_simbody.osim", 72.6, 39),
        ("opensim-gait2354/Models/gait2354_simbody.osim", 75.2, 0),
    ] {
        let Some(m) = load(rel) else { return };
        let model = m.spec.compile().unwrap();
        assert_eq!(model.n_segments(), 12, "{rel}");
        assert_eq!(model.nv(), 23, "{rel}");
        assert!((model.total_mass() - mass).abs() < 0.05, "{rel}: {}", model.total_mass());
        let n = names(&m);
        assert_eq!(
            &n[..7],
            [
                "pelvis_tilt",
                "pelvis_list",
                "pelvis_rotation",
                "pelvis_tx",
                "pelvis_ty",
                "pelvis_tz",
                "hip_flexion_r"
            ]
        );
        assert_eq!(n[22], "lumbar_rotation");
        // DOF order of the compiled model is OpenSim's coordinate order for this tree
        assert_eq!(
            model.dof_names(),
            n.iter().map(|s| s.to_string()).collect::<Vec<_>>().as_slice()
        );
        let knee = m.coordinate("knee_angle_r").unwrap();
        assert_eq!(knee.motion, MotionType::Rotational);
        assert_eq!(knee.range, [-2.094_395_1, 0.174_532_93]);
        assert_eq!(m.coordinate("pelvis_ty").unwrap().motion, MotionType::Translational);
        assert!(m.coordinate("pelvis_ty").unwrap().default_value > 0.9);
        assert_eq!(m.spec.frames.len(), markers, "{rel}: markers");
        assert_eq!(m.skipped.first(), Some(&("Thelen2003Muscle".to_string(), 54)));
    }
}

#[test]
fn gait10dof18musc_planar() {
    for rel in [
        "opensim-gait10dof18musc/OutputReference/subject01.osim",
        "opensim-gait10dof18musc/OutputReference/gait10dof18musc.osim",
    ] {
        let Some(m) = load(rel) else { return };
        let model = m.spec.compile().unwrap();
        assert_eq!(model.nv(), 10);
        assert_eq!(
            names(&m),
            [
                "pelvis_tilt",
                "pelvis_tx",
                "pelvis_ty",
                "hip_flexion_r",
                "knee_angle_r",
                "ankle_angle_r",
                "hip_flexion_l",
                "knee_angle_l",
                "ankle_angle_l",
                "lumbar_extension"
            ]
        );
        // 12 bodies, 4 welded (subtalar, mtp) into their parents
        assert_eq!(model.n_segments() + model.merged_segments().len(), 12);
        assert!(model.segment_frame("calcn_r").is_some());
    }
    let Some(m) = load("opensim-gait10dof18musc/OutputReference/subject01.osim") else { return };
    assert!((m.spec.compile().unwrap().total_mass() - 72.6).abs() < 0.05);
}

#[test]
fn rajagopal_opensim3_layout() {
    let Some(m) = load("bmclab-opensim-running/Mod&Sim2018/Scale/Rajagopal2015_scaled.osim") else {
        return;
    };
    assert_eq!(m.version, 30000);
    let model = m.spec.compile().unwrap();
    assert_eq!(model.n_segments() + model.merged_segments().len(), 22); // 23 bodies incl. ground
    assert_eq!(model.nv(), 39);
    assert!((model.total_mass() - 70.0).abs() < 0.5, "{}", model.total_mass());
    // the file states `rotational` (OpenSim 3); the OpenSim 4 rule alone would say coupled
    assert_eq!(m.coordinate("knee_angle_r_beta").unwrap().motion, MotionType::Rotational);
    assert_eq!(m.coordinate("knee_angle_r").unwrap().motion, MotionType::Rotational);
    assert_eq!(m.spec.frames.len(), 64);
    // the toes' published inertia breaks the triangle inequality; the reader says what it did
    assert!(
        m.notes.iter().any(|n| n.contains("toes_r") && n.contains("triangle")),
        "{:?}",
        m.notes
    );
    let skipped = m.skipped_note().unwrap();
    assert!(skipped.contains("80 Millard2012EquilibriumMuscle"), "{skipped}");
    // the knees' patella couplers are read as couplings, not skipped
    assert!(!skipped.contains("CoordinateCouplerConstraint"), "{skipped}");
    let deps: Vec<&str> = m.couplings.iter().map(|c| c.dependent.as_str()).collect();
    assert_eq!(deps, ["knee_angle_r_beta", "knee_angle_l_beta"]);
}
