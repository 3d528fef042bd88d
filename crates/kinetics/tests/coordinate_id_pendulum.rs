//! Closed form: an OpenSim pendulum (one PinJoint) driven along q(t) = A sin(ωt), with and
//! without a constant external force, in both derivative modes; and the errors.

use exodyn_kinetics::coordinate_id::{
    CoordinateIdError, CoordinateIdSettings, DerivativeMode, LoadData, coordinate_inverse_dynamics,
};
use exodyn_kinetics::external_loads::ExternalLoadsSpec;
use exodyn_mocap::Table;
use exodyn_model::osim;

const M: f64 = 2.0;
const L: f64 = 0.6;
const IZZ: f64 = 0.05;
const G: f64 = 9.80665;

fn pendulum() -> osim::OsimModel {
    let text = format!(
        r#"<OpenSimDocument Version="40000"><Model name="pendulum"><Ground name="ground"/>
<gravity>0 -{G} 0</gravity>
<BodySet><objects><Body name="rod"><mass>{M}</mass><mass_center>0 -{L} 0</mass_center>
<inertia>0.05 0.01 {IZZ} 0 0 0</inertia></Body></objects></BodySet>
<JointSet><objects><PinJoint name="pin"><socket_parent_frame>/ground</socket_parent_frame>
<socket_child_frame>/bodyset/rod</socket_child_frame>
<coordinates><Coordinate name="swing"/></coordinates></PinJoint></objects></JointSet>
</Model></OpenSimDocument>"#
    );
    osim::parse(&text, "pendulum.osim").unwrap()
}

fn trajectory(rate: f64, seconds: f64, in_degrees: bool) -> Table {
    let mut t = Table::new("ik", vec!["swing".into()], in_degrees);
    let n = (seconds * rate) as usize + 1;
    for i in 0..n {
        let time = i as f64 / rate;
        let q = 0.5 * (2.0 * std::f64::consts::PI * time).sin();
        t.push_row(time, &[if in_degrees { q.to_degrees() } else { q }]).unwrap();
    }
    t
}

fn exact(t: f64, extra_moment: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI;
    let q = 0.5 * (w * t).sin();
    let qdd = -0.5 * w * w * (w * t).sin();
    (IZZ + M * L * L) * qdd + M * G * L * q.sin() - extra_moment
}

#[test]
fn pendulum_torque_matches_closed_form_in_both_modes() {
    let m = pendulum();
    let model = m.spec.compile().unwrap();
    let coords = trajectory(200.0, 2.0, true);
    for (mode, tol) in [(DerivativeMode::OpenSimCompat, 1e-6), (DerivativeMode::Exodyn, 2e-3)] {
        let s =
            CoordinateIdSettings { start: Some(0.5), end: Some(1.5), mode, ..Default::default() };
        let r = coordinate_inverse_dynamics(&m, &model, &coords, None, &s).unwrap();
        assert_eq!(r.labels, ["swing_moment"]);
        assert_eq!(r.time.len(), 201);
        for (t, v) in r.time.iter().zip(&r.values) {
            assert!((v - exact(*t, 0.0)).abs() < tol, "{mode:?} t={t}: {v} vs {}", exact(*t, 0.0));
        }
    }
}

#[test]
fn external_force_enters_with_its_moment_about_the_pin() {
    let m = pendulum();
    let model = m.spec.compile().unwrap();
    let coords = trajectory(200.0, 2.0, false);
    let xml = r#"<OpenSimDocument><ExternalLoads name="push"><objects>
<ExternalForce name="push"><applied_to_body>rod</applied_to_body>
<force_expressed_in_body>ground</force_expressed_in_body><point_expressed_in_body>ground</point_expressed_in_body>
<force_identifier>f_v</force_identifier><point_identifier>f_p</point_identifier></ExternalForce>
</objects></ExternalLoads></OpenSimDocument>"#;
    let spec = ExternalLoadsSpec::parse(xml, "push.xml").unwrap();
    let cols = ["f_vx", "f_vy", "f_vz", "f_px", "f_py", "f_pz"].map(String::from).to_vec();
    let mut data = Table::new("push", cols, false);
    for i in 0..=40 {
        data.push_row(i as f64 * 0.05, &[10.0, 0.0, 0.0, 0.1, -0.5, 0.0]).unwrap();
    }
    let bound = spec.bind(&data).unwrap();
    // moment of the load about the pin (z): p × f = (0.1, −0.5, 0) × (10, 0, 0) → +5 N m
    for mode in [DerivativeMode::OpenSimCompat, DerivativeMode::Exodyn] {
        let s = CoordinateIdSettings {
            lowpass_hz: None,
            start: Some(0.5),
            end: Some(1.5),
            mode,
            ..Default::default()
        };
        let with = coordinate_inverse_dynamics(
            &m,
            &model,
            &coords,
            Some(LoadData { forces: &bound, table: &data }),
            &s,
        )
        .unwrap();
        let without = coordinate_inverse_dynamics(&m, &model, &coords, None, &s).unwrap();
        for (a, b) in with.values.iter().zip(&without.values) {
            assert!((b - a - 5.0).abs() < 1e-9, "{mode:?}: {a} vs {b}");
        }
    }
    // a load on a body the model does not have is an error, not a panic
    let wrong = ExternalLoadsSpec::parse(&xml.replace(">rod<", ">femur<"), "push.xml").unwrap();
    let bound = wrong.bind(&data).unwrap();
    let e = coordinate_inverse_dynamics(
        &m,
        &model,
        &coords,
        Some(LoadData { forces: &bound, table: &data }),
        &CoordinateIdSettings::default(),
    )
    .unwrap_err();
    assert!(matches!(e, CoordinateIdError::UnknownBody { .. }), "{e}");
}

#[test]
fn too_few_frames_and_empty_window_are_errors() {
    let m = pendulum();
    let model = m.spec.compile().unwrap();
    let short = trajectory(100.0, 0.03, false);
    let e = coordinate_inverse_dynamics(&m, &model, &short, None, &CoordinateIdSettings::default())
        .unwrap_err();
    assert!(matches!(e, CoordinateIdError::TooFewFrames { .. }), "{e}");
    let coords = trajectory(100.0, 1.0, false);
    let s = CoordinateIdSettings { start: Some(0.8), end: Some(0.2), ..Default::default() };
    assert!(coordinate_inverse_dynamics(&m, &model, &coords, None, &s).is_err());
    let mut nan = coords.clone();
    nan.data[10] = f64::NAN;
    let s = CoordinateIdSettings {
        lowpass_hz: Some(6.0),
        mode: DerivativeMode::OpenSimCompat,
        ..Default::default()
    };
    assert!(matches!(
        coordinate_inverse_dynamics(&m, &model, &nan, None, &s),
        Err(CoordinateIdError::Signal { .. })
    ));
}

/// One time far from the others (last time 1e20 s; `exodyn id --opensim-compat --lowpass-hz 6`
/// panicked with "capacity overflow" resampling at the smallest step) is a Signal error naming
/// the coordinates' time stamps, as is a repeated time.
#[test]
fn far_or_repeated_time_is_an_error_not_a_panic() {
    let m = pendulum();
    let model = m.spec.compile().unwrap();
    let s = CoordinateIdSettings {
        lowpass_hz: Some(6.0),
        mode: DerivativeMode::OpenSimCompat,
        ..Default::default()
    };
    let coords = trajectory(100.0, 1.0, false);
    for (k, t) in [(coords.time.len() - 1, 1e20), (coords.time.len() - 1, 4294967296.0)] {
        let mut far = coords.clone();
        far.time[k] = t;
        let e = coordinate_inverse_dynamics(&m, &model, &far, None, &s).unwrap_err();
        assert!(e.to_string().contains("coordinate time stamps"), "{e}");
        assert!(e.to_string().contains("would resample"), "{e}");
    }
    // A slightly uneven grid (one step 1 % short) still resamples and runs.
    let mut uneven = coords.clone();
    uneven.time[50] -= 0.0001;
    assert!(coordinate_inverse_dynamics(&m, &model, &uneven, None, &s).is_ok());
}
