//! Attachment search: against an exhaustive 1 mm grid, against `prosthesis::plan` (an
//! independent evaluation of each geometry), and its rejections.

use exodyn_device::attachment_search::{
    Motion, Objective, PointBox, SearchOptions, Verdict, search,
};
use exodyn_device::prosthesis::{KneeActuatorGeometry, plan};
use std::f64::consts::PI;

/// A knee cycle: flexion 5°..65°, a stance and a swing moment lobe.
fn cycle() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0 * 1.1).collect();
    let u = |t: f64| 2.0 * PI * t / 1.1;
    let th = t.iter().map(|&t| (35.0 - 30.0 * u(t).cos()) * PI / 180.0).collect();
    let m = t.iter().map(|&t| 40.0 * u(t).sin() + 15.0 * (2.0 * u(t)).sin()).collect();
    (t, th, m)
}

fn boxes() -> (PointBox, PointBox) {
    (
        PointBox { x: (-0.04, -0.01), y: (0.02, 0.05) },
        PointBox { x: (-0.04, -0.01), y: (-0.07, -0.04) },
    )
}

#[test]
fn search_is_no_worse_than_an_exhaustive_millimetre_grid() {
    let (t, th, m) = cycle();
    let motion = Motion::new(&t, &th, &m).unwrap();
    let (tb, sb) = boxes();
    let options = SearchOptions { stroke_m: 0.035, ..SearchOptions::default() };
    let r = search(&motion, &tb, &sb, &options).unwrap();
    // exhaustive 1 mm grid over the same boxes (31 values per coordinate)
    let mm = |r: (f64, f64), k: usize| r.0 + 0.001 * k as f64;
    let mut best = f64::INFINITY;
    let mut feasible = 0usize;
    for a in 0..=30 {
        for b in 0..=30 {
            for c in 0..=30 {
                for d in 0..=30 {
                    let g = KneeActuatorGeometry {
                        thigh_point: [mm(tb.x, a), mm(tb.y, b)],
                        shank_point: [mm(sb.x, c), mm(sb.y, d)],
                    };
                    let e = motion.evaluate(&g, &options);
                    if e.verdict == Verdict::Feasible {
                        feasible += 1;
                        best = best.min(e.objective);
                    }
                }
            }
        }
    }
    eprintln!(
        "search best {:.4} N ({} evaluations), 1 mm grid best {best:.4} N ({feasible} feasible of 923521)",
        r.best.objective, r.evaluated
    );
    assert!(feasible > 0 && r.best.verdict == Verdict::Feasible);
    assert!(r.best.objective <= best, "{} > {best}", r.best.objective);
    assert!(r.evaluated < 923_521 / 20, "the search should be far cheaper than the fine grid");
    // ranked best first, all feasible
    assert!(r.ranked.windows(2).take(8).all(|w| w[0].objective <= w[1].objective));
    assert!(r.ranked.iter().all(|c| c.verdict == Verdict::Feasible && c.stroke_m <= 0.035));
}

#[test]
fn candidates_agree_with_the_plan_of_their_geometry() {
    let (t, th, m) = cycle();
    let motion = Motion::new(&t, &th, &m).unwrap();
    let (tb, sb) = boxes();
    for objective in [Objective::PeakForce, Objective::PeakPower] {
        let options = SearchOptions { objective, stroke_m: 0.035, grid: 5, ..Default::default() };
        let r = search(&motion, &tb, &sb, &options).unwrap();
        for c in r.ranked.iter().take(20) {
            let p = plan(&c.geometry, &t, &th, &m, 0.035, options.min_moment_arm_m).unwrap();
            assert!((p.stroke - c.stroke_m).abs() < 1e-14);
            assert!((p.peak_force.0 - c.peak_force_n).abs() <= 1e-12 * c.peak_force_n);
            assert!((p.peak_velocity.0 - c.peak_velocity_m_per_s).abs() < 1e-12);
            let want = match objective {
                Objective::PeakForce => p.peak_force.0,
                Objective::PeakPower => p.peak_force.0 * p.peak_velocity.0,
            };
            assert!((c.objective - want).abs() <= 1e-12 * want);
        }
    }
}

#[test]
fn geometries_through_the_knee_centre_are_rejected() {
    let (t, th, m) = cycle();
    let motion = Motion::new(&t, &th, &m).unwrap();
    // D on the thigh axis above the knee, E anywhere from behind to in front of the shank
    // axis: somewhere in this box the line of action crosses the knee centre
    let tb = PointBox { x: (0.0, 0.0), y: (0.05, 0.05) };
    let sb = PointBox { x: (-0.04, 0.04), y: (-0.06, -0.06) };
    let options = SearchOptions { stroke_m: 1.0, min_moment_arm_m: 0.005, ..Default::default() };
    let r = search(&motion, &tb, &sb, &options).unwrap();
    assert!(r.rejected_singular > 0, "{r:?}");
    for c in &r.ranked {
        // plan() refuses a moment arm below the minimum at a sample; the search also refuses
        // a sign change between samples
        let p = plan(&c.geometry, &t, &th, &m, 1.0, 0.005).unwrap();
        let s = p.moment_arm[0].signum();
        assert!(p.moment_arm.iter().all(|r| r.signum() == s && r.abs() >= 0.005));
    }
    // a box where every geometry is singular or too long: an error that says so
    let bad = PointBox { x: (0.0, 0.0), y: (0.0, 0.0) };
    let e = search(&motion, &bad, &bad, &options).unwrap_err().to_string();
    assert!(e.contains("no feasible") && e.contains("moment arm"), "{e}");
    // invalid boxes and options are errors, not panics
    let inverted = PointBox { x: (0.1, 0.0), y: (0.0, 0.1) };
    assert!(search(&motion, &inverted, &sb, &options).is_err());
    assert!(search(&motion, &tb, &sb, &SearchOptions { grid: 1, ..options }).is_err());
}
