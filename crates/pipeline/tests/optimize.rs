//! `optimize` and `doe` as library calls, against closed forms: surfaces fitted exactly to
//! quadratics of known minimum, a two-objective problem of known Pareto front, an enumerated
//! grid against brute force, and the geometry of the classical designs.

use exodyn_pipeline::UsageError;
use exodyn_pipeline::doe::{DesignKind, DoeOptions, design};
use exodyn_pipeline::optimize::{OptimizeOptions, optimize, pareto_front};
use exodyn_pipeline::rsm_fit::fit_all;
use exodyn_surrogate::rsm::ModelFile;

/// Quadratic surfaces fitted to a 5 × 5 grid over [-1, 1]² of the closed forms
/// `a = (x1 − 0.3)² + (x2 + 0.2)²`, `b = x1² `, `c = (x1 − 1)²`, `d = x1 + x2`: a full
/// quadratic reproduces each exactly.
fn surfaces() -> ModelFile {
    let mut csv = String::from("x1,x2,a,b,c,d\n");
    for i in 0..5 {
        for j in 0..5 {
            let (x1, x2) = (-1.0 + 0.5 * i as f64, -1.0 + 0.5 * j as f64);
            let a = (x1 - 0.3f64).powi(2) + (x2 + 0.2f64).powi(2);
            csv.push_str(&format!(
                "{x1},{x2},{a},{},{},{}\n",
                x1 * x1,
                (x1 - 1.0f64).powi(2),
                x1 + x2
            ));
        }
    }
    let s = |v: &str| v.split(',').map(String::from).collect::<Vec<_>>();
    fit_all(&csv, "grid", &s("x1,x2"), &s("a,b,c,d"), "quadratic", None).unwrap()
}

fn opts() -> OptimizeOptions {
    OptimizeOptions { pop: 40, generations: 60, seed: 3, ..OptimizeOptions::default() }
}

#[test]
fn nsga2_finds_the_minimum_of_a_quadratic() {
    let file = surfaces();
    let (study, out) =
        optimize(&file, &OptimizeOptions { minimize: vec!["a".into()], ..opts() }).unwrap();
    assert_eq!(out.mode, "nsga2");
    assert_eq!(study.nsga2.seed, 3);
    let best = &out.candidates[0];
    // the minimum of a is at (0.3, −0.2), a = 0
    assert!((best.x[0] - 0.3).abs() < 0.02 && (best.x[1] + 0.2).abs() < 0.02, "{:?}", best.x);
    assert!(best.y[0] < 1e-3 && best.score <= 1e-3, "{:?}", best.y);
    // the predictions are the closed forms at the candidate
    let (x1, x2) = (best.x[0], best.x[1]);
    assert!((best.y[3] - (x1 + x2)).abs() < 1e-9 && (best.y[1] - x1 * x1).abs() < 1e-9);
    // the same seed gives the same population, another seed another
    let (_, again) =
        optimize(&file, &OptimizeOptions { minimize: vec!["a".into()], ..opts() }).unwrap();
    assert_eq!(again.outputs, out.outputs);
    let (_, other) =
        optimize(&file, &OptimizeOptions { minimize: vec!["a".into()], seed: 4, ..opts() })
            .unwrap();
    assert_ne!(other.outputs, out.outputs);
}

#[test]
fn a_strict_constraint_moves_the_optimum_to_its_boundary() {
    // minimise a with d = x1 + x2 ≥ 0.5: the optimum is the projection of (0.3, −0.2) onto
    // x1 + x2 = 0.5, i.e. (0.5, 0), a = 0.08
    let file = surfaces();
    let o = OptimizeOptions {
        minimize: vec!["a".into()],
        constraint: vec!["d>=0.5".into()],
        pop: 60,
        generations: 100,
        ..opts()
    };
    let (study, out) = optimize(&file, &o).unwrap();
    assert_eq!(study.constraints.len(), 1);
    let best = &out.candidates[0];
    assert!(best.y[3] >= 0.5, "constraint violated: d = {}", best.y[3]);
    assert!((best.y[0] - 0.08).abs() < 2e-3, "a = {}", best.y[0]);
    assert!((best.x[0] - 0.5).abs() < 0.03 && best.x[1].abs() < 0.03, "{:?}", best.x);
}

#[test]
fn the_pareto_front_of_two_quadratics_is_the_segment_between_their_minima() {
    // minimise b = x1² and c = (x1 − 1)²: the Pareto set is 0 ≤ x1 ≤ 1 (any x2), on which
    // √b + √c = 1
    let file = surfaces();
    let o = OptimizeOptions {
        minimize: vec!["b".into(), "c".into()],
        pop: 40,
        generations: 80,
        candidates: 5,
        ..opts()
    };
    let (_, out) = optimize(&file, &o).unwrap();
    let front = pareto_front(&out);
    assert!(front.len() >= 20, "{} points", front.len());
    for w in front.windows(2) {
        // sorted by the first objective
        assert!(out.population.members[w[0]].f[0] <= out.population.members[w[1]].f[0]);
    }
    for &i in &front {
        let y = &out.outputs[i];
        let x1 = out.population.members[i].x[0];
        assert!((-1e-3..=1.0 + 1e-3).contains(&x1), "x1 = {x1}");
        assert!((y[1].max(0.0).sqrt() + y[2].max(0.0).sqrt() - 1.0).abs() < 1e-3, "{y:?}");
    }
    // both ends of the front are reached
    let b: Vec<f64> = front.iter().map(|&i| out.outputs[i][1]).collect();
    assert!(b[0] < 1e-3 && *b.last().unwrap() > 0.99, "{b:?}");
}

#[test]
fn enumeration_evaluates_every_level_and_finds_the_brute_force_best() {
    let file = surfaces();
    let levels = ["-1", "-0.6", "-0.2", "0.2", "0.6", "1"];
    let o = OptimizeOptions {
        seek: vec!["a=0.5".into()],
        levels: vec![format!("x1={}", levels.join(",")), format!("x2={}", levels.join(","))],
        candidates: 2,
        separation: 0.0,
        ..opts()
    };
    let (_, out) = optimize(&file, &o).unwrap();
    assert_eq!(out.mode, "enumeration");
    assert_eq!(out.population.evaluations, 36);
    // brute force on the closed form
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for u in levels {
        for v in levels {
            let (x1, x2): (f64, f64) = (u.parse().unwrap(), v.parse().unwrap());
            let d = ((x1 - 0.3).powi(2) + (x2 + 0.2).powi(2) - 0.5).abs();
            if d < best.0 - 1e-12 {
                best = (d, x1, x2);
            }
        }
    }
    let c = &out.candidates[0];
    assert!(((c.y[0] - 0.5).abs() - best.0).abs() < 1e-9, "{:?} vs {best:?}", c.y);
    // the candidates table: header, then one row per candidate, full precision of the inputs
    let csv = exodyn_pipeline::optimize::candidates_csv(&file, &out);
    let lines: Vec<&str> = csv.lines().collect();
    assert!(lines[0].starts_with("rank,x1,x2,a,b,c,d,a_pi_low,a_pi_high"));
    assert_eq!(lines.len(), 1 + out.candidates.len());
    let row: Vec<f64> = lines[1].split(',').skip(1).take(2).map(|v| v.parse().unwrap()).collect();
    assert_eq!(row, c.x);
}

#[test]
fn refused_studies_are_usage_errors_naming_the_option() {
    let file = surfaces();
    for (o, says) in [
        (OptimizeOptions::default(), "give at least one objective"),
        (OptimizeOptions { minimize: vec!["zz".into()], ..opts() }, "--minimize zz"),
        (
            OptimizeOptions {
                minimize: vec!["a".into()],
                constraint: vec!["a=1".into()],
                ..opts()
            },
            "--constraint",
        ),
        (OptimizeOptions { minimize: vec!["a".into()], pop: 2, ..opts() }, "--population 2"),
        (OptimizeOptions { minimize: vec!["a".into()], interval: 1.0, ..opts() }, "--interval"),
        (
            OptimizeOptions { minimize: vec!["a".into()], bounds: vec!["x1=1:0".into()], ..opts() },
            "LOW ≤ HIGH",
        ),
    ] {
        let e = optimize(&file, &o).unwrap_err();
        assert!(e.downcast_ref::<UsageError>().is_some(), "{e}");
        assert!(e.to_string().contains(says), "{e}");
    }
}

fn col(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let j = lines.next().unwrap().split(',').position(|h| h == name).unwrap();
    lines.map(|l| l.split(',').nth(j).unwrap().parse().unwrap()).collect()
}

#[test]
fn designs_have_their_textbook_geometry() {
    let bounds = vec!["A=10:20".to_string(), "B=-1:3".to_string()];
    // rotatable CCD, k = 2: 4 factorial points, 4 axial at ±α = ±√2 (coded), 1 centre
    let t = design(&DoeOptions {
        kind: DesignKind::Ccd {
            kind: "circumscribed".into(),
            alpha: "rotatable".into(),
            generators: None,
            center: 1,
        },
        bounds: bounds.clone(),
        outputs: vec!["y".into()],
        coded: false,
    })
    .unwrap();
    assert_eq!(t.design.len(), 9);
    assert!(t.outside_bounds);
    let (a, b) = (col(&t.csv, "A"), col(&t.csv, "B"));
    let r2 = 2f64.sqrt();
    let mut axial_a: Vec<f64> =
        a.iter().copied().filter(|v| (v - 15.0).abs() > 5.0 + 1e-9).collect();
    axial_a.sort_by(f64::total_cmp);
    assert_eq!(axial_a.len(), 2);
    assert!(
        (axial_a[0] - (15.0 - 5.0 * r2)).abs() < 1e-6
            && (axial_a[1] - (15.0 + 5.0 * r2)).abs() < 1e-6
    );
    assert!(b.iter().any(|v| (v - (1.0 + 2.0 * r2)).abs() < 1e-6));
    assert!(t.csv.lines().next().unwrap().ends_with(",A,B,y"));
    // Box–Behnken, k = 3: 12 edge midpoints (exactly one factor at the centre) + 3 centre points
    let t = design(&DoeOptions {
        kind: DesignKind::Bbd { center: 3 },
        bounds: vec!["A=0:1".into(), "B=0:1".into(), "C=0:1".into()],
        outputs: vec![],
        coded: true,
    })
    .unwrap();
    assert_eq!(t.design.len(), 15);
    assert!(!t.outside_bounds);
    let zeros: Vec<usize> =
        t.design.points.iter().map(|p| p.iter().filter(|z| **z == 0.0).count()).collect();
    assert_eq!(zeros.iter().filter(|&&n| n == 1).count(), 12);
    assert_eq!(zeros.iter().filter(|&&n| n == 3).count(), 3);
    // Latin hypercube: each factor takes one value in each of the n strata
    let n = 12;
    let t = design(&DoeOptions {
        kind: DesignKind::Lhs { runs: n, seed: 5, iterations: 500 },
        bounds: bounds.clone(),
        outputs: vec![],
        coded: false,
    })
    .unwrap();
    for (name, lo, hi) in [("A", 10.0, 20.0), ("B", -1.0, 3.0)] {
        let mut strata: Vec<usize> = col(&t.csv, name)
            .iter()
            .map(|v| (((v - lo) / (hi - lo)) * n as f64).floor().min(n as f64 - 1.0) as usize)
            .collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..n).collect::<Vec<_>>());
    }
    // refusals are usage errors
    for kind in [
        DesignKind::Ccd {
            kind: "weird".into(),
            alpha: "rotatable".into(),
            generators: None,
            center: 1,
        },
        DesignKind::Bbd { center: 1 },
    ] {
        let e = design(&DoeOptions { kind, bounds: bounds.clone(), outputs: vec![], coded: false });
        assert!(e.is_err());
    }
    let e = design(&DoeOptions {
        kind: DesignKind::Bbd { center: 1 },
        bounds: vec!["A=1".into()],
        outputs: vec![],
        coded: false,
    })
    .unwrap_err();
    assert!(e.to_string().contains("NAME=LOW:HIGH"), "{e}");
}
