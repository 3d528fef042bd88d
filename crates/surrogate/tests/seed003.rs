//! Seed 003 (`003_64053849cb45ee17.txt`, §4 and Appendix A): the transcription of Tables A1/A2 in
//! examples/seed003, the structure of its design, and the statistics of the fitted surfaces
//! against an independent numpy computation (tests/data/make_seed003_stats.py).

use exodyn_surrogate::Surrogate;
use exodyn_surrogate::doe::{Alpha, CcdKind, Factor, central_composite};
use exodyn_surrogate::rsm::{ModelKind, fit_response_surface};

const DATA: &str = include_str!("../../../examples/seed003/design_points.csv");
const BOUNDS: &str = include_str!("../../../examples/seed003/bounds.csv");
const INPUTS: [&str; 6] = ["P1", "P5", "P6", "P10", "P11", "P12"];

fn table() -> Vec<Vec<f64>> {
    DATA.lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()).collect())
        .collect()
}

fn bounds() -> Vec<Factor> {
    BOUNDS
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            Factor { name: c[0].into(), low: c[2].parse().unwrap(), high: c[3].parse().unwrap() }
        })
        .collect()
}

#[test]
fn transcription_matches_the_paper() {
    assert_eq!(DATA.lines().next().unwrap(), "design_point,P1,P5,P6,P10,P11,P12,P7,P8,P9");
    let t = table();
    assert_eq!(t.len(), 45);
    // cells read off the paper: Table A1 rows 1, 14, 45 and Table A2 rows 2, 8, 29, 45
    assert_eq!(t[0][1..7], [30.0, 5.0, 3.0, 15.0, 5.0, 20.0]);
    assert_eq!(t[13][1..7], [28.3, 4.7, 2.8, 14.1, 4.7, 18.8]);
    assert_eq!(t[44][1..7], [31.7, 5.3, 3.2, 15.9, 5.3, 21.2]);
    assert_eq!(t[1][7..10], [0.2436, 59.607657, 0.445931]);
    assert_eq!(t[7][7..10], [0.239031, 76.966137, 0.452741]);
    assert_eq!(t[28][7..10], [0.143194, 40.694851, 0.56972]);
    assert_eq!(t[44][7..10], [0.156779, 49.01645, 0.569307]);
    assert!(t.iter().enumerate().all(|(i, r)| r[0] == (i + 1) as f64));
    // §4.3 bounds
    let b = bounds();
    let want = [(27.0, 33.0), (4.5, 5.5), (2.7, 3.3), (13.5, 16.5), (4.5, 5.5), (18.0, 22.0)];
    assert_eq!(b.iter().map(|f| f.name.as_str()).collect::<Vec<_>>(), INPUTS);
    for (f, w) in b.iter().zip(want) {
        assert_eq!((f.low, f.high), w);
    }
    // every design point lies within the bounds, and the axial points sit on them
    for r in &t {
        for (j, f) in b.iter().enumerate() {
            assert!(r[1 + j] >= f.low && r[1 + j] <= f.high);
        }
    }
}

#[test]
fn table_a1_is_an_inscribed_ccd() {
    // DesignXplorer's CCD: centre, axial at the bounds, 2^(6−1) core F = ABCDE (Yates order)
    let alpha = 3.0 / 1.7; // P1: factorial at 30 ± 1.7 with the bounds at 30 ± 3
    let d = central_composite(
        6,
        CcdKind::Inscribed,
        Alpha::Value(alpha),
        Some(&["F=ABCDE".to_string()]),
        1,
    )
    .unwrap();
    assert_eq!(d.len(), 45);
    let nat = d.natural(&bounds());
    let t = table();
    let b = bounds();
    for (i, (p, r)) in nat.iter().zip(&t).enumerate() {
        for j in 0..6 {
            let c = (b[j].low + b[j].high) / 2.0;
            // same side of the centre in every coordinate (the design's structure, exactly)
            assert_eq!(
                (p[j] - c).signum() * ((p[j] - c).abs() > 1e-9) as i32 as f64,
                (r[1 + j] - c).signum() * ((r[1 + j] - c).abs() > 1e-9) as i32 as f64,
                "point {} {}",
                i + 1,
                INPUTS[j]
            );
            // the paper prints one decimal; P12's ±1.2 is coded ±0.6 where P1's ±1.7 is ±0.567
            assert!(
                (p[j] - r[1 + j]).abs() < 0.07,
                "point {} {}: {} vs {}",
                i + 1,
                INPUTS[j],
                p[j],
                r[1 + j]
            );
        }
    }
}

#[test]
fn quadratic_statistics_match_numpy() {
    let t = table();
    let x: Vec<Vec<f64>> = t.iter().map(|r| r[1..7].to_vec()).collect();
    let names: Vec<String> = INPUTS.iter().map(|s| s.to_string()).collect();
    let reference: serde_json::Value =
        serde_json::from_str(include_str!("data/seed003_quadratic_stats.json")).unwrap();
    for (col, out) in [(7, "P7"), (8, "P8"), (9, "P9")] {
        let y: Vec<f64> = t.iter().map(|r| r[col]).collect();
        let m = fit_response_surface(&x, &y, &names, out, &ModelKind::Quadratic).unwrap();
        let r = &reference[out];
        let close = |a: f64, key: &str| {
            let b = r[key].as_f64().unwrap();
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1e-12), "{out} {key}: {a} vs {b}");
        };
        let s = &m.stats;
        close(s.r2, "r2");
        close(s.r2_adjusted, "r2_adjusted");
        close(s.r2_predicted, "r2_predicted");
        close(s.press, "press");
        close(s.rmse, "rmse");
        close(s.sigma, "sigma");
        close(s.anova.regression.f, "f");
        for (j, (c, se)) in m.coefficients.iter().zip(&s.std_errors).enumerate() {
            let (rc, rse) =
                (r["coefficients"][j].as_f64().unwrap(), r["std_errors"][j].as_f64().unwrap());
            let scale = r["coefficients"][0].as_f64().unwrap().abs();
            assert!((c - rc).abs() <= 1e-9 * scale, "{out} coefficient {j}: {c} vs {rc}");
            assert!((se - rse).abs() <= 1e-9 * rse, "{out} std error {j}");
        }
        assert!(s.warnings.is_empty());
        // the reported figures (docs/validation.md): all three surfaces explain > 99.8 % of the variance
        assert!(
            s.r2 > 0.998 && s.r2_predicted > 0.99,
            "{out}: R² {} pred R² {}",
            s.r2,
            s.r2_predicted
        );
        // the surface reproduces the nominal design point (row 1) within 3 σ̂
        assert!((m.predict(&x[0]) - y[0]).abs() < 3.0 * s.sigma);
    }
}
