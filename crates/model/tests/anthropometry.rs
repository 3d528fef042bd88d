//! Tests of `exodyn_model::anthropometry` (moved from the unit-test module of `src/anthropometry.rs`).

use exodyn_model::anthropometry::*;

#[test]
fn scaling_follows_the_table() {
    let s = Subject::new(70.0, 1.741).unwrap();
    let t = s.scale(BspTable::DeLeva(Sex::Male), "thigh").unwrap();
    assert!((t.mass - 0.1416 * 70.0).abs() < 1e-12);
    assert!((t.length - 0.4222).abs() < 1e-9);
    assert!((t.com_from_proximal - 0.4095 * 0.4222).abs() < 1e-9);
    let i = t.inertia_com[0].unwrap();
    assert!((i - 0.1416 * 70.0 * (0.329 * 0.4222f64).powi(2)).abs() < 1e-12);
}

#[test]
fn measured_length_overrides_stature() {
    let s = Subject::new(56.7, 1.70).unwrap().with_length("Foot", 0.12).unwrap();
    let f = s.scale(BspTable::DempsterWinter, "Foot").unwrap();
    assert_eq!(f.length, 0.12);
    assert!(f.inertia_com[2].is_none());
    let bare = Subject::new(56.7, 1.70).unwrap();
    assert!(matches!(
        bare.scale(BspTable::DempsterWinter, "Foot"),
        Err(AnthropometryError::MissingLength { .. })
    ));
    assert!(matches!(
        bare.scale(BspTable::DempsterWinter, "Tail"),
        Err(AnthropometryError::UnknownSegment { .. })
    ));
    assert!(Subject::new(-1.0, 1.7).is_err());
    assert!(Subject::new(70.0, f64::NAN).is_err());
}

#[test]
fn whole_body_masses_sum_to_one() {
    // de Leva: head + trunk + 2 × (upper arm, forearm, hand, thigh, shank, foot) = 100 %.
    for sex in [Sex::Male, Sex::Female] {
        let t = BspTable::DeLeva(sex);
        let m = |n: &str| t.segment(n).unwrap().mass_fraction;
        let total = m("Head")
            + m("Trunk")
            + 2.0
                * (m("Upper arm") + m("Forearm") + m("Hand") + m("Thigh") + m("Shank") + m("Foot"));
        assert!((total - 1.0).abs() < 2e-3, "{sex:?}: {total}");
        // The three trunk parts make the trunk.
        let parts = m("Upper trunk") + m("Middle trunk") + m("Lower trunk");
        assert!((parts - m("Trunk")).abs() < 1e-3);
    }
    // Dempster/Winter: HAT + 2 × total leg = 100 %.
    let t = BspTable::DempsterWinter;
    let m = |n: &str| t.segment(n).unwrap().mass_fraction;
    assert!((m("HAT") + 2.0 * m("Total leg") - 1.0).abs() < 1e-9);
    assert!((m("Thigh") + m("Leg") + m("Foot") - m("Total leg")).abs() < 1e-3);
}

#[test]
fn dempster_gyrations_obey_parallel_axis() {
    // ρ_prox² = ρ_cm² + c², ρ_dist² = ρ_cm² + (1 − c)² for rows with all three radii.
    for s in DEMPSTER_WINTER {
        if let (Some(g), Some(p), Some(d)) = (s.gyration, s.gyration_proximal, s.gyration_distal) {
            let c = s.com_fraction;
            // Within 0.01 of length: the table is printed to three decimals.
            assert!((p - (g.sagittal.powi(2) + c * c).sqrt()).abs() < 0.01, "{}", s.name);
            assert!(
                (d - (g.sagittal.powi(2) + (1.0 - c).powi(2)).sqrt()).abs() < 0.01,
                "{}",
                s.name
            );
        }
    }
}

#[test]
fn device_combination_is_parallel_axis() {
    let human = SegmentInertia {
        mass: 7.0,
        length: 0.4,
        com_from_proximal: 0.17,
        inertia_com: [Some(0.1), Some(0.1), Some(0.02)],
    };
    let dev = DeviceSegment {
        name: "exo".into(),
        attached_to: "Thigh".into(),
        inertia: DeviceInertia::Explicit {
            mass: 1.0,
            com_from_proximal: 0.33,
            inertia_com: [0.01, 0.01, 0.001],
        },
    };
    let d = dev.resolve(&human).unwrap();
    let c = combine(&human, &d);
    assert!((c.mass - 8.0).abs() < 1e-12);
    assert!((c.com_from_proximal - 0.19).abs() < 1e-12);
    // 0.1 + 7·0.02² + 0.01 + 1·0.14²
    assert!((c.inertia_com[0].unwrap() - (0.1 + 7.0 * 0.0004 + 0.01 + 0.0196)).abs() < 1e-12);
    assert!((c.inertia_com[2].unwrap() - 0.021).abs() < 1e-12);
    let frac = DeviceSegment {
        name: "shell".into(),
        attached_to: "Thigh".into(),
        inertia: DeviceInertia::FractionOfHuman { mass_fraction: 0.1, inertia_fraction: 0.2 },
    };
    let f = frac.resolve(&human).unwrap();
    assert!((f.mass - 0.7).abs() < 1e-12 && (f.inertia_com[0].unwrap() - 0.02).abs() < 1e-12);
    let bad = DeviceSegment {
        inertia: DeviceInertia::FractionOfHuman { mass_fraction: -0.1, inertia_fraction: 0.2 },
        ..frac
    };
    assert!(bad.resolve(&human).is_err());
}

#[test]
fn static_length_skips_gaps() {
    let p = [[0.0, 0.0, 0.0], [f64::NAN, 0.0, 0.0], [0.0, 0.0, 0.0]];
    let d = [[0.0, 0.4, 0.0], [0.0, 0.4, 0.0], [0.0, 0.0, 0.42]];
    assert!((static_segment_length("Thigh", &p, &d).unwrap() - 0.41).abs() < 1e-12);
    let none = [[f64::NAN; 3]; 3];
    assert!(static_segment_length("Thigh", &none, &d).is_err());
}
