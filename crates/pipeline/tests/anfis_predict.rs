//! `anfis_predict` against a closed form: a first-order Sugeno ANFIS fitted by least squares to
//! a linear function y = 2a − b + 0.5 reproduces it (every rule's consequent can be the plane), so
//! its predictions for new rows of a CSV equal the plane; the CSV reader names bad cells.

use std::path::Path;

use exodyn_pipeline::anfis_fit::{AnfisFitOptions, Structure, anfis_fit, anfis_predict};
use exodyn_surrogate::anfis::file::ModelFile;
use exodyn_surrogate::anfis::{Dataset, LseMethod, MfKind};

#[test]
fn a_plane_is_predicted_back() {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("pipeline-anfis");
    std::fs::create_dir_all(&d).unwrap();
    let plane = |a: f64, b: f64| 2.0 * a - b + 0.5;
    let (mut ca, mut cb, mut y) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..15 {
        for j in 0..15 {
            let (a, b) = (i as f64 / 14.0, -1.0 + j as f64 / 7.0);
            ca.push(a);
            cb.push(b);
            y.push(plane(a, b));
        }
    }
    let names = vec!["a".to_string(), "b".to_string()];
    let data = Dataset::from_columns(names, &[ca, cb], "y".into(), y).unwrap();
    let opts = AnfisFitOptions {
        structure: Structure::Grid(vec![2, 2]),
        kind: MfKind::Bell,
        epochs: 5,
        step_size: 0.01,
        lse: LseMethod::Qr,
        prune: false,
        prune_tolerance: 0.1,
        seed: 0,
    };
    let fit = anfis_fit(&data, None, &opts, "plane").unwrap();
    let model = d.join("m.json");
    std::fs::write(&model, ModelFile::new(fit.model, Some(fit.info)).to_json()).unwrap();
    let rows = d.join("rows.csv");
    std::fs::write(&rows, "time,b,a\n0,0.3,0.25\n0.1,-0.7,0.9\n0.2,0.95,0.05\n").unwrap();
    let p = anfis_predict(&model, &rows).unwrap();
    assert_eq!((p.rows, p.output.as_str()), (3, "y"));
    let mut lines = p.csv.lines();
    assert_eq!(lines.next(), Some("time,a,b,y"));
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
        assert!((v[3] - plane(v[1], v[2])).abs() < 1e-6, "{l}");
    }
    assert!(p.range.0 <= p.range.1);
    std::fs::write(&rows, "a,b\n0.1,x\n").unwrap();
    let e = anfis_predict(&model, &rows).unwrap_err().to_string();
    assert!(e.contains("line 2, column 'b'") && e.contains("not a number"), "{e}");
}
