//! C3D → C3D round trips on shared samples of every processor type and storage format:
//! data to f32 precision, residuals to |POINT:SCALE|, and the parameters that matter.

use exodyn_mocap::c3d::{read_c3d, read_c3d_bytes, write_c3d_bytes};
use exodyn_mocap::forceplate::{PlateOptions, all_plate_loads};

const FILES: &[&str] = &[
    "c3d-org-samples/sample_02/pc_int.c3d",
    "c3d-org-samples/sample_02/dec_real.c3d",
    "c3d-org-samples/sample_01/Eb015si.c3d",
    "c3d-org-samples/sample_10/TYPE-4.C3D",
    "c3d-org-samples/sample_10/TYPE-3.c3d",
    "c3d-org-samples/sample_03/gait-pig.c3d",
    "c3d-org-samples/sample_00/Vicon Motion Systems/pyCGM2 lower limb CGM24 Walking01.c3d",
    "c3d-org-samples/sample_28/type1.C3D",
];

fn same(a: f64, b: f64, rel: f64) -> bool {
    (a.is_nan() && b.is_nan()) || (a - b).abs() <= rel * a.abs().max(1.0)
}

#[test]
fn c3d_round_trips_reproduce_data_and_parameters() {
    for file in FILES {
        let Some(path) = exodyn_testdata::require(file) else { return };
        let a = read_c3d(&path).unwrap();
        let bytes = write_c3d_bytes(&a.trial, Some(&a)).unwrap();
        let b = read_c3d_bytes(&bytes).unwrap_or_else(|e| panic!("{file}: {e}"));
        let (ta, tb) = (&a.trial, &b.trial);
        assert!(b.float_data);
        assert_eq!(ta.rate_hz, tb.rate_hz, "{file}");
        assert_eq!(ta.first_frame, tb.first_frame, "{file}");
        assert_eq!(ta.point_units, tb.point_units, "{file}");
        assert_eq!(ta.markers.labels, tb.markers.labels, "{file}");
        assert_eq!(ta.markers.n_frames, tb.markers.n_frames, "{file}");
        for (x, y) in ta.markers.xyz.iter().zip(&tb.markers.xyz) {
            assert!(same(*x, *y, 1e-7), "{file}: marker {x} vs {y}");
        }
        let scale = b.parameters.get("POINT", "SCALE").unwrap().float().unwrap().abs();
        for (x, y) in ta.markers.residuals.iter().zip(&tb.markers.residuals) {
            assert!(
                (x < &0.0 && y < &0.0) || (x - y).abs() <= scale * 0.5 + 1e-9,
                "{file}: residual {x} vs {y}"
            );
        }
        assert_eq!(a.camera_masks, b.camera_masks, "{file}");
        match (&ta.analogs, &tb.analogs) {
            (Some(x), Some(y)) => {
                assert_eq!(x.labels, y.labels);
                assert_eq!(x.units, y.units);
                assert_eq!(x.rate_hz, y.rate_hz);
                for (u, v) in x.values.iter().zip(&y.values) {
                    assert!(same(*u, *v, 1e-7), "{file}: analog {u} vs {v}");
                }
            }
            (None, None) => {}
            _ => panic!("{file}: analogs lost"),
        }
        assert_eq!(ta.force_plates.len(), tb.force_plates.len());
        for (p, q) in ta.force_plates.iter().zip(&tb.force_plates) {
            assert_eq!(p.plate_type, q.plate_type);
            assert_eq!(p.channels, q.channels);
            assert_eq!(p.zero, q.zero);
            for (u, v) in p.corners.iter().flatten().zip(q.corners.iter().flatten()) {
                assert!(same(*u, *v, 1e-7));
            }
            for (u, v) in p.cal_matrix.iter().zip(&q.cal_matrix) {
                assert!(same(*u, *v, 1e-7));
            }
            assert_eq!(p.cal_matrix.len(), q.cal_matrix.len());
        }
        assert_eq!(ta.events.len(), tb.events.len(), "{file}");
        for (e, g) in ta.events.iter().zip(&tb.events) {
            assert_eq!((&e.label, &e.context), (&g.label, &g.context));
            assert!((e.time_s - g.time_s).abs() < 1e-5);
        }
        assert_eq!(ta.subject, tb.subject, "{file}");
        // Groups the writer does not rewrite are carried over.
        for g in &a.parameters.groups {
            assert!(b.parameters.group(&g.name).is_some(), "{file}: group {} lost", g.name);
        }
        // Plate loads agree after the round trip.
        let opts = PlateOptions::default();
        let (la, _) = all_plate_loads(ta, &opts).unwrap();
        let (lb, _) = all_plate_loads(tb, &opts).unwrap();
        for (x, y) in la.iter().zip(&lb) {
            for (u, v) in x.force_n.iter().flatten().zip(y.force_n.iter().flatten()) {
                assert!(same(*u, *v, 1e-6), "{file}: force {u} vs {v}");
            }
        }
        // Writing the re-read file again gives the same bytes.
        assert_eq!(write_c3d_bytes(tb, Some(&b)).unwrap(), bytes, "{file}: second write differs");
    }
}
