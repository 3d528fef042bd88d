//! The seed 003 leg preset against the paper's §5.2 fixed-frame figures and the shared topology
//! note (../shared/design/seed003-leg-topology.md), which were obtained independently.

use exodyn_linkage::presets::{LegGeometry, LegMasses, seed003_leg};

#[test]
fn seed003_leg_path_and_angle_ranges() {
    let mech = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap().build().unwrap();
    let s = exodyn_linkage::sweep::sweep(&mech, 3600, false).unwrap();
    let m = mech.point_id("M").unwrap();
    let ((x0, x1), (y0, y1)) = s.point_range(m);
    let (dx, dy) = ((x1 - x0) * 1e3, (y1 - y0) * 1e3);
    let (h0, h1) = s.angle_range(mech.angle_id("hip_angle").unwrap());
    let (k0, k1) = s.angle_range(mech.angle_id("knee_angle").unwrap());
    let deg = f64::to_degrees;
    eprintln!(
        "M stroke {dx:.1} x {dy:.1} mm; hip {:.2}..{:.2} deg; knee {:.2}..{:.2} deg",
        deg(h0),
        deg(h1),
        deg(k0),
        deg(k1)
    );
    // the topology note's enumeration (an independent implementation): 257 x 134 mm,
    // hip -9.2..27.5 deg, knee -1.1..52.1 deg
    assert!((dx - 256.7).abs() < 0.5 && (dy - 134.4).abs() < 0.5, "{dx} {dy}");
    assert!((deg(h0) + 9.19).abs() < 0.05 && (deg(h1) - 27.47).abs() < 0.05);
    assert!((deg(k0) + 1.11).abs() < 0.05 && (deg(k1) - 52.12).abs() < 0.05);
    // the paper (§5.2, ADAMS): 250 x 130 mm, hip -7..27 deg, knee -2..48 deg: within 10 %
    assert!((dx - 250.0).abs() < 25.0 && (dy - 130.0).abs() < 13.0);
    assert!((deg(h1 - h0) - 34.0).abs() < 4.0 && (deg(k1 - k0) - 50.0).abs() < 5.0);
    // one clearance peak of M per crank turn (plus a secondary bump at about half the lift,
    // 85 mm above the lowest point); the cycle period at 2 rad/s is π s
    assert_eq!(s.height_peaks(m, 0.75), 1);
    assert_eq!(s.height_peaks(m, 0.4), 2);
    assert!((mech.period() - std::f64::consts::PI).abs() < 1e-12);
    // every dyad stays away from its dead centre
    assert!(s.min_transmission.iter().all(|&t| t > 0.05), "{:?}", s.min_transmission);
}

#[test]
fn leg_cannot_assemble_error_names_the_dyad_and_angle() {
    // |CF| runs 314.4…345.4 mm over the turn and is 343.9 mm at crank angle 0: with
    // l_GC + l_FG = 344.5 mm the leg assembles at 0 but not over the whole turn
    let mut g = LegGeometry::seed003();
    g.gc = 0.2545;
    let spec2 = seed003_leg(&g, LegMasses::default()).unwrap();
    let mech = spec2.build().unwrap();
    let err = exodyn_linkage::sweep::sweep(&mech, 360, false).map(|_| ()).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("C-G-F") && msg.contains("crank angle"), "{msg}");
}

#[test]
fn toml_round_trip_gives_the_same_mechanism() {
    let spec = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap();
    let text = spec.to_toml();
    let back = exodyn_linkage::MechanismSpec::from_toml(&text, "roundtrip.toml").unwrap();
    let (m1, m2) = (spec.build().unwrap(), back.build().unwrap());
    let (s1, s2) = (
        exodyn_linkage::sweep::sweep(&m1, 90, true).unwrap(),
        exodyn_linkage::sweep::sweep(&m2, 90, true).unwrap(),
    );
    for k in 0..90 {
        for p in 0..m1.points.len() {
            assert!((s1.points[k][p] - s2.points[k][p]).norm() < 1e-15);
        }
        assert!((s1.drive_torque[k] - s2.drive_torque[k]).abs() < 1e-12);
    }
}

#[test]
fn bad_files_are_errors_naming_the_field() {
    let spec = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap();
    let mut bad = spec.clone();
    bad.joints[2].links[1] = "rocket".into();
    let msg = bad.build().unwrap_err().to_string();
    assert!(msg.contains("joint \"D\"") && msg.contains("rocket"), "{msg}");
    let mut bad = spec.clone();
    bad.joints.pop();
    let msg = bad.build().unwrap_err().to_string();
    assert!(msg.contains("point \"I\"") && msg.contains("no joint"), "{msg}");
    let mut bad = spec.clone();
    bad.links[6].points.pop(); // M off the tibia: a ground point, fine; now drop the knee
    bad.joints.retain(|j| j.name.as_deref() != Some("H"));
    bad.angles.pop();
    bad.links[5].points.retain(|p| p != "H");
    bad.links[6].points.retain(|p| p != "H");
    let msg = bad.build().unwrap_err().to_string();
    assert!(msg.contains("mobility") && msg.contains("is 3"), "{msg}");
    let msg =
        exodyn_linkage::MechanismSpec::from_toml("name = 3\n", "x.toml").unwrap_err().to_string();
    assert!(msg.contains("x.toml") && msg.contains("line 1"), "{msg}");
}
