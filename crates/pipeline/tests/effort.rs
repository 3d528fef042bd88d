//! `effort::tme` and `effort::study` as library calls: the pendulum's static torque is
//! m g lc sin q, so TME = (m g lc sin q)²; a 2^k full factorial is orthogonal, so the coded
//! regression's intercept is the mean of the runs' TME and each coded coefficient is
//! mean(TME · x_i) over the design (seed 001 Eqs. 2–9).

use exodyn_model::samples::{G, PENDULUM_LC, PENDULUM_MASS};
use exodyn_pipeline::effort::{AngleUnit, Coupled, StudyOptions, study, tme};

#[test]
fn tme_of_a_pendulum_is_the_squared_static_torque() {
    let d = std::env::temp_dir().join(format!("exodyn-pipeline-effort-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("q.csv");
    let qs: [f64; 5] = [-1.0, -0.2, 0.0, 0.4, 1.3];
    let mut s = String::from("time,hinge\n");
    for (k, q) in qs.iter().enumerate() {
        s.push_str(&format!("{},{}\n", k as f64 * 0.1, q.to_degrees()));
    }
    std::fs::write(&p, s).unwrap();
    let c = Coupled::new(exodyn_model::samples::pendulum(), &[], "sample:pendulum").unwrap();
    let r = tme(&c, &p, true).unwrap();
    assert_eq!(r.independent, vec!["hinge".to_string()]);
    let mgl = PENDULUM_MASS * G * PENDULUM_LC;
    let mut peak = 0.0f64;
    for (line, q) in r.csv.lines().skip(1).zip(qs) {
        let x: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let want = (mgl * q.sin()).powi(2);
        assert!((x[1] - want).abs() < 1e-9 * (1.0 + want), "{} vs {want}", x[1]);
        assert!((x[2].abs() - mgl * q.sin().abs()).abs() < 1e-9);
        peak = peak.max(want);
    }
    assert!((r.peak.0 - peak).abs() < 1e-9 * peak);
    assert_eq!(r.rows, qs.len());
}

#[test]
fn a_factorial_study_is_orthogonal() {
    let m = exodyn_model::samples::spec_by_name("argo").unwrap().compile().unwrap();
    let couplings = exodyn_model::samples::couplings_by_name("argo");
    let c = Coupled::new(m, &couplings, "sample:argo").unwrap();
    let r = study(
        &c,
        &StudyOptions {
            factors: vec!["theta2=-5:5".into(), "theta3=0:10".into(), "theta4=-5:5".into()],
            instants: vec![50.0],
            trial: None,
            swing: None,
            gait: None,
            side: "l".into(),
            cycle: 1,
            fixed: vec!["theta6=20".into()],
            hold: vec![],
            angle_unit: AngleUnit::Deg,
            degrees: false,
        },
    )
    .unwrap();
    assert_eq!((r.k, r.runs), (3, 8));
    assert_eq!(r.held, vec!["theta6".to_string()]);
    // design: instant_pct,time_s,run,coded:theta2..4,theta2..4,adjusted_for:theta6,tme
    let design: Vec<Vec<f64>> = r
        .design_csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap_or(f64::NAN)).collect())
        .collect();
    assert_eq!(design.len(), 8);
    let y: Vec<f64> = design.iter().map(|row| row[row.len() - 1]).collect();
    let mean = y.iter().sum::<f64>() / 8.0;
    // coefficients: instant_pct,time_s,term,natural,natural_unit,coded,...
    let coded: Vec<(String, f64)> = r
        .coefficients_csv
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[2].to_string(), f[5].parse().unwrap())
        })
        .collect();
    assert_eq!(coded[0].0, "intercept");
    assert!((coded[0].1 - mean).abs() < 1e-9 * mean.abs().max(1.0), "{} vs {mean}", coded[0].1);
    for i in 0..3 {
        let b = design.iter().zip(&y).map(|(row, y)| row[3 + i] * y).sum::<f64>() / 8.0;
        assert!(
            (coded[1 + i].1 - b).abs() < 1e-9 * mean.abs().max(1.0),
            "{}: {} vs {b}",
            coded[1 + i].0,
            coded[1 + i].1
        );
    }
    assert!(r.summary.contains("(TME)_50% = "));
}
