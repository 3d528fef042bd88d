//! Force-plate processing: closed forms on synthetic plates (types 1–4, ZERO, threshold) and
//! physical checks on every loaded plate of the shared C3D files.

use exodyn_mocap::c3d::read_c3d;
use exodyn_mocap::forceplate::{PlateError, PlateOptions, all_plate_loads, plate_loads};
use exodyn_mocap::{Analogs, ForcePlate, LengthUnit, Markers, Trial};

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// A 400 × 600 mm plate centred at (1000, 500, 0) mm, plate axes = lab axes (x = c₁ − c₂,
/// y = c₁ − c₄), with one analog frame per sample row in `rows`.
fn trial(
    plate_type: u16,
    origin: [f64; 3],
    rows: Vec<Vec<f64>>,
    units: Vec<&str>,
    cal: Vec<f64>,
) -> Trial {
    let nch = rows[0].len();
    let n = rows.len();
    Trial {
        rate_hz: 100.0,
        first_frame: 1,
        point_units: LengthUnit::Millimetre,
        markers: Markers { labels: vec![], xyz: vec![], residuals: vec![], n_frames: n },
        analogs: Some(Analogs {
            labels: (0..nch).map(|i| format!("c{i}")).collect(),
            units: units.into_iter().map(String::from).collect(),
            rate_hz: 100.0,
            values: rows.into_iter().flatten().collect(),
            n_samples: n,
        }),
        force_plates: vec![ForcePlate {
            plate_type,
            corners: [
                [1200.0, 800.0, 0.0],
                [800.0, 800.0, 0.0],
                [800.0, 200.0, 0.0],
                [1200.0, 200.0, 0.0],
            ],
            origin,
            channels: (0..nch).collect(),
            cal_matrix: cal,
            zero: None,
        }],
        events: vec![],
        subject: vec![],
    }
}

const CENTRE: [f64; 3] = [1.0, 0.5, 0.0];

fn assert_close(a: [f64; 3], b: [f64; 3], tol: f64, what: &str) {
    for i in 0..3 {
        assert!((a[i] - b[i]).abs() <= tol, "{what}: {a:?} vs {b:?}");
    }
}

/// Type 2 channels for a force F (N) at COP r (m, from the centre) with free torque T (N·m),
/// transducer `o` (m, sensor → surface centre): M_o = r × F + T ẑ − F × o (inverse of Eq. FP-2),
/// in N·mm.
fn type2_channels(f: [f64; 3], r: [f64; 3], t: f64, o: [f64; 3]) -> Vec<f64> {
    let rf = cross(r, f);
    let fo = cross(f, o);
    let m = [rf[0] - fo[0], rf[1] - fo[1], rf[2] + t - fo[2]];
    vec![f[0], f[1], f[2], m[0] * 1e3, m[1] * 1e3, m[2] * 1e3]
}

#[test]
fn type2_point_load_gives_its_cop_and_free_moment() {
    let (f, r, tz) = ([30.0, -45.0, 700.0], [0.05, -0.12, 0.0], 2.5);
    // ORIGIN stored with positive z (c3d.org style): taken as (0.004, -0.002, -0.040) m.
    let o = [0.004, -0.002, -0.040];
    let rows = vec![type2_channels(f, r, tz, o), vec![0.0, 0.0, 10.0, 0.0, 0.0, 0.0]];
    let t = trial(2, [-4.0, 2.0, 40.0], rows, vec!["N", "N", "N", "Nmm", "Nmm", "Nmm"], vec![]);
    let (l, w) = all_plate_loads(&t, &PlateOptions::default()).unwrap();
    assert!(w.is_empty(), "{w:?}");
    let l = &l[0];
    assert_close(l.force_n[0], f, 1e-9, "force");
    assert_close(l.cop_m[0], [CENTRE[0] + r[0], CENTRE[1] + r[1], 0.0], 1e-9, "cop");
    assert_close(l.free_moment_nm[0], [0.0, 0.0, tz], 1e-9, "free moment");
    let rf = cross(r, f);
    assert_close(l.moment_nm[0], [rf[0], rf[1], rf[2] + tz], 1e-9, "moment about the centre");
    // 10 N is below the 20 N threshold: COP and free moment undefined.
    assert!(l.cop_m[1][0].is_nan() && l.free_moment_nm[1][2].is_nan());
    assert_eq!(l.force_n[1], [0.0, 0.0, 10.0]);
}

#[test]
fn type4_applies_the_calibration_matrix() {
    let (f, r, tz) = ([-20.0, 15.0, 500.0], [-0.1, 0.2, 0.0], -1.0);
    let o = [0.0, 0.0, -0.035];
    let w = type2_channels(f, r, tz, o);
    // Calibration: diag(2, 2, 2, 4, 4, 4) plus a cross-talk term Fx += 0.5·ch₂.
    let mut cal = vec![0.0; 36];
    for i in 0..6 {
        cal[i * 6 + i] = if i < 3 { 2.0 } else { 4.0 };
    }
    cal[1] = 0.5; // row 0, column 1
    let mut ch: Vec<f64> = (0..6).map(|i| w[i] / cal[i * 6 + i]).collect();
    ch[0] -= 0.5 * ch[1] / 2.0;
    let t = trial(4, [0.0, 0.0, -35.0], vec![ch], vec!["V"; 6], cal);
    let (l, _) = all_plate_loads(&t, &PlateOptions::default()).unwrap();
    assert_close(l[0].force_n[0], f, 1e-9, "force");
    assert_close(l[0].cop_m[0], [CENTRE[0] + r[0], CENTRE[1] + r[1], 0.0], 1e-9, "cop");
    assert_close(l[0].free_moment_nm[0], [0.0, 0.0, tz], 1e-9, "free moment");
}

/// Kistler (type 3): a vertical load on one sensor puts the COP on that sensor, at (±a, ±b).
#[test]
fn type3_load_on_one_sensor_puts_the_cop_on_it() {
    let (a, b) = (0.12, 0.20);
    let expect = [[a, b], [-a, b], [-a, -b], [a, -b]];
    for (k, e) in expect.iter().enumerate() {
        let mut row = vec![0.0; 8];
        row[4 + k] = 400.0;
        // az0 stored positive: only its sign is changed, a and b are kept.
        let t = trial(3, [120.0, 200.0, 48.0], vec![row], vec!["N"; 8], vec![]);
        let (l, _) = all_plate_loads(&t, &PlateOptions::default()).unwrap();
        assert_close(l[0].cop_m[0], [CENTRE[0] + e[0], CENTRE[1] + e[1], 0.0], 1e-12, "cop");
        assert_close(l[0].force_n[0], [0.0, 0.0, 400.0], 1e-12, "force");
    }
    // Horizontal force with az0: the surface is 48 mm above the sensor plane, so Fx shifts
    // the COP by −Fx·az0/Fz along x (Eq. FP-3 then FP-4).
    let row = vec![50.0, 50.0, 0.0, 0.0, 100.0, 100.0, 100.0, 100.0];
    let t = trial(3, [120.0, 200.0, 48.0], vec![row], vec!["N"; 8], vec![]);
    let (l, _) = all_plate_loads(&t, &PlateOptions::default()).unwrap();
    // M = F × (0, 0, az0) = (Fy az0, −Fx az0, 0), COPx = −My/Fz = Fx·az0/Fz = 100·(−0.048)/400.
    assert_close(l[0].cop_m[0], [CENTRE[0] - 0.012, CENTRE[1], 0.0], 1e-12, "cop with Fx");
}

#[test]
fn type1_gives_cop_and_tz_directly() {
    let row = vec![10.0, 20.0, 600.0, 50.0, -80.0, 3000.0];
    let t = trial(1, [0.0, 0.0, 0.0], vec![row], vec!["N", "N", "N", "mm", "mm", "Nmm"], vec![]);
    let (l, w) = all_plate_loads(&t, &PlateOptions::default()).unwrap();
    assert!(w.is_empty(), "{w:?}");
    assert_close(l[0].cop_m[0], [1.05, 0.42, 0.0], 1e-12, "cop");
    assert_close(l[0].free_moment_nm[0], [0.0, 0.0, 3.0], 1e-12, "tz");
    let rf = cross([0.05, -0.08, 0.0], [10.0, 20.0, 600.0]);
    assert_close(l[0].moment_nm[0], [rf[0], rf[1], rf[2] + 3.0], 1e-12, "moment");
}

#[test]
fn zero_baseline_is_subtracted_unless_the_plate_is_loaded() {
    let (f, r) = ([0.0, 0.0, 600.0], [0.1, 0.1, 0.0]);
    let load = type2_channels(f, r, 0.0, [0.0, 0.0, -0.04]);
    let offset = [3.0, -2.0, 15.0, 100.0, -50.0, 20.0];
    let shifted = |v: &[f64]| v.iter().zip(offset).map(|(a, o)| a + o).collect::<Vec<f64>>();
    let rows = vec![shifted(&[0.0; 6]), shifted(&[0.0; 6]), shifted(&load)];
    let mut t = trial(2, [0.0, 0.0, -40.0], rows, vec!["N", "N", "N", "Nmm", "Nmm", "Nmm"], vec![]);
    t.force_plates[0].zero = Some([1, 2]);
    let mut w = Vec::new();
    let l = plate_loads(&t, 0, &PlateOptions::default(), &mut w).unwrap();
    assert!(l.zero_applied);
    assert_close(l.force_n[2], f, 1e-9, "zeroed force");
    assert_close(l.cop_m[2], [1.1, 0.6, 0.0], 1e-9, "zeroed cop");
    // Loaded baseline window (frames 3–3): skipped with a warning.
    t.force_plates[0].zero = Some([3, 3]);
    let l = plate_loads(&t, 0, &PlateOptions::default(), &mut w).unwrap();
    assert!(!l.zero_applied && w.iter().any(|m| m.contains("is loaded")));
    // Disabled.
    let opts = PlateOptions { subtract_zero: false, ..Default::default() };
    t.force_plates[0].zero = Some([1, 2]);
    let l = plate_loads(&t, 0, &opts, &mut w).unwrap();
    assert_eq!(l.force_n[0][2], 15.0);
}

#[test]
fn bad_plates_are_errors() {
    let mut t = trial(2, [0.0; 3], vec![vec![0.0; 6]], vec!["N"; 6], vec![]);
    t.force_plates[0].corners[1] = t.force_plates[0].corners[0];
    let e = all_plate_loads(&t, &PlateOptions::default()).unwrap_err();
    assert!(matches!(e, PlateError::Corners { plate: 1, .. }), "{e}");
    let mut t = trial(2, [0.0; 3], vec![vec![0.0; 6]], vec!["N"; 6], vec![]);
    t.force_plates[0].channels[5] = 9;
    assert!(matches!(
        all_plate_loads(&t, &PlateOptions::default()),
        Err(PlateError::Channel { channel: 10, .. })
    ));
    let t = trial(5, [0.0; 3], vec![vec![0.0; 6]], vec!["N"; 6], vec![]);
    assert!(
        all_plate_loads(&t, &PlateOptions::default()).unwrap_err().to_string().contains("type 5")
    );
}

/// Every loaded plate (peak above 200 N) of the shared C3D files: at its peak force the ground reaction points
/// up (the lab axis closest to the plate normal, positive direction) and the COP lies on the
/// plate (within 2 cm of its outline).
#[test]
fn shared_plates_push_up_and_their_cop_lies_on_the_plate() {
    let index: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/c3d_reference/index.json"
        ))
        .unwrap(),
    )
    .unwrap();
    let mut checked = 0;
    for e in index.as_array().unwrap() {
        let file = e["file"].as_str().unwrap();
        let Some(path) = exodyn_testdata::require(file) else { return };
        let f = read_c3d(&path).unwrap();
        let (loads, _) = all_plate_loads(&f.trial, &PlateOptions::default()).unwrap();
        for (k, l) in loads.iter().enumerate() {
            let (peak, fmax) = l.force_n.iter().enumerate().fold((0, 0.0), |b, (i, v)| {
                let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                if n > b.1 { (i, n) } else { b }
            });
            if fmax < 200.0 {
                continue;
            }
            let nrm = l.axes[2];
            let up = (0..3).max_by(|&a, &b| nrm[a].abs().total_cmp(&nrm[b].abs())).unwrap();
            assert!(
                l.force_n[peak][up] > 0.0,
                "{file} plate {}: reaction {:?}",
                k + 1,
                l.force_n[peak]
            );
            // COP on the plate: its plate-frame x, y within the half sizes + 2 cm.
            let c = f.trial.force_plates[k].corners;
            let lf = f.trial.to_metres();
            let half_x = ((c[0][0] - c[1][0]).powi(2)
                + (c[0][1] - c[1][1]).powi(2)
                + (c[0][2] - c[1][2]).powi(2))
            .sqrt()
                * lf
                / 2.0;
            let half_y = ((c[0][0] - c[3][0]).powi(2)
                + (c[0][1] - c[3][1]).powi(2)
                + (c[0][2] - c[3][2]).powi(2))
            .sqrt()
                * lf
                / 2.0;
            let d: Vec<f64> = (0..3).map(|i| l.cop_m[peak][i] - l.centre_m[i]).collect();
            let px = (0..3).map(|i| d[i] * l.axes[0][i]).sum::<f64>();
            let py = (0..3).map(|i| d[i] * l.axes[1][i]).sum::<f64>();
            assert!(
                px.abs() <= half_x + 0.02 && py.abs() <= half_y + 0.02,
                "{file} plate {}: COP ({px}, {py}) m off a {half_x}×{half_y} half-plate",
                k + 1
            );
            checked += 1;
        }
    }
    assert!(checked >= 40, "only {checked} loaded plates");
}
