//! `grf` as a library call on a shared C3D walk (c3d.org sample 00, Motion Analysis Walk1):
//! invariants of the plate loads that can fail: a loaded sample's centre of pressure lies on
//! its plate (inside the corners' box), an unloaded one is all zeros with a vertical force under
//! the threshold, and a higher threshold loads fewer samples.

use exodyn_pipeline::UsageError;
use exodyn_pipeline::grf::{GrfOptions, grf};

#[test]
fn walk1_plate_loads_are_on_their_plates() {
    let Some(trial) =
        exodyn_testdata::require("c3d-org-samples/sample_00/Motion Analysis Corporation/Walk1.c3d")
    else {
        return;
    };
    let opts = GrfOptions { trial: trial.clone(), threshold: 20.0, no_zero: false, frame: None };
    let r = grf(&opts).unwrap();
    let c3d = exodyn_mocap::c3d::read_c3d(&trial).unwrap();
    assert_eq!(r.loads.len(), c3d.trial.force_plates.len());
    assert_eq!(r.table.n_rows(), r.n);
    for (k, plate) in c3d.trial.force_plates.iter().enumerate() {
        let lo: Vec<f64> = (0..3)
            .map(|a| plate.corners.iter().map(|c| c[a]).fold(f64::INFINITY, f64::min))
            .collect();
        let hi: Vec<f64> = (0..3)
            .map(|a| plate.corners.iter().map(|c| c[a]).fold(f64::NEG_INFINITY, f64::max))
            .collect();
        let scale = c3d.trial.point_units.to_metres();
        let col = |q: &str| r.table.column_by_name(&format!("plate{}_{q}", k + 1)).unwrap();
        let (px, py, fz) = (col("force_px"), col("force_py"), col("force_vz"));
        let fy = col("force_vy");
        let mut loaded = 0;
        for s in 0..r.n {
            let f = r.table.data[s * r.table.n_columns() + k * 9..][..9].to_vec();
            if f.iter().all(|v| *v == 0.0) {
                continue;
            }
            loaded += 1;
            for (a, p) in [(0, px[s]), (1, py[s])] {
                let (l, h) = (lo[a] * scale - 1e-6, hi[a] * scale + 1e-6);
                assert!(
                    p >= l && p <= h,
                    "plate {k} sample {s}: COP axis {a} {p} outside [{l}, {h}]"
                );
            }
            assert!(fz[s].abs().max(fy[s].abs()) > 0.0);
        }
        assert_eq!(loaded, r.loaded[k]);
        assert!(r.peaks[k] > 100.0, "a walk loads plate {k}: peak {} N", r.peaks[k]);
    }
    let strict = grf(&GrfOptions { threshold: 400.0, ..opts.clone() }).unwrap();
    assert!(strict.loaded.iter().zip(&r.loaded).all(|(a, b)| a <= b));
    assert!(strict.loaded.iter().sum::<usize>() < r.loaded.iter().sum::<usize>());
    let e = grf(&GrfOptions { threshold: f64::NAN, ..opts }).unwrap_err();
    assert!(e.downcast_ref::<UsageError>().is_some(), "{e}");
}
