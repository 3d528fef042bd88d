//! NSGA-II attachment search: the front is feasible (checked by `prosthesis::plan`), mutually
//! non-dominated, reaches the single-objective optimum's peak force, dominates the grid's
//! velocity optimum, and depends on the seed alone.

use exodyn_device::attachment_pareto::pareto;
use exodyn_device::attachment_search::{Motion, PointBox, SearchOptions, Verdict, search};
use exodyn_device::prosthesis::{KneeActuatorGeometry, plan};
use exodyn_optim::Nsga2Settings;
use std::f64::consts::PI;

fn cycle() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0 * 1.1).collect();
    let u = |t: f64| 2.0 * PI * t / 1.1;
    let th = t.iter().map(|&t| (35.0 - 30.0 * u(t).cos()) * PI / 180.0).collect();
    let m = t.iter().map(|&t| 40.0 * u(t).sin() + 15.0 * (2.0 * u(t)).sin()).collect();
    (t, th, m)
}

#[test]
fn pareto_front_of_peak_force_and_velocity() {
    let (t, th, m) = cycle();
    let motion = Motion::new(&t, &th, &m).unwrap();
    let tb = PointBox { x: (-0.04, -0.01), y: (0.02, 0.05) };
    let sb = PointBox { x: (-0.04, -0.01), y: (-0.07, -0.04) };
    let options = SearchOptions { stroke_m: 0.035, ..SearchOptions::default() };
    let settings = Nsga2Settings { pop_size: 60, generations: 80, seed: 7, ..Default::default() };
    let r = pareto(&motion, &tb, &sb, &options, &settings).unwrap();
    assert!(r.front.len() >= 5, "{} members", r.front.len());
    for c in &r.front {
        let p = plan(&c.geometry, &t, &th, &m, 0.035, options.min_moment_arm_m).unwrap();
        assert!(p.within_stroke());
        assert!((p.peak_force.0 - c.peak_force_n).abs() <= 1e-12 * c.peak_force_n);
        assert!((p.peak_velocity.0 - c.peak_velocity_m_per_s).abs() < 1e-12);
    }
    // mutually non-dominated, sorted by force (so velocity decreases)
    for w in r.front.windows(2) {
        assert!(w[0].peak_force_n <= w[1].peak_force_n);
        assert!(w[0].peak_velocity_m_per_s >= w[1].peak_velocity_m_per_s, "{w:?}");
    }
    // the force end reaches the single-objective search's optimum within 1 %
    let best = search(&motion, &tb, &sb, &options).unwrap().best;
    eprintln!(
        "front {} members in {} evaluations: {:.1} N .. {:.1} N, {:.4} .. {:.4} m/s; single-objective best {:.1} N",
        r.front.len(),
        r.evaluations,
        r.front[0].peak_force_n,
        r.front[r.front.len() - 1].peak_force_n,
        r.front[0].peak_velocity_m_per_s,
        r.front[r.front.len() - 1].peak_velocity_m_per_s,
        best.peak_force_n
    );
    assert!(r.front[0].peak_force_n <= 1.01 * best.peak_force_n);
    // the velocity end is no worse than the slowest feasible geometry of a 10^4 grid
    let lin = |r: (f64, f64), k: usize| r.0 + (r.1 - r.0) * k as f64 / 9.0;
    let mut slowest = f64::INFINITY;
    for a in 0..10 {
        for b in 0..10 {
            for c in 0..10 {
                for d in 0..10 {
                    let g = KneeActuatorGeometry {
                        thigh_point: [lin(tb.x, a), lin(tb.y, b)],
                        shank_point: [lin(sb.x, c), lin(sb.y, d)],
                    };
                    let e = motion.evaluate(&g, &options);
                    if e.verdict == Verdict::Feasible {
                        slowest = slowest.min(e.peak_velocity_m_per_s);
                    }
                }
            }
        }
    }
    assert!(r.front[r.front.len() - 1].peak_velocity_m_per_s <= 1.01 * slowest);
    // the seed alone decides
    assert_eq!(pareto(&motion, &tb, &sb, &options, &settings).unwrap(), r);
    // a box without width is refused
    let flat = PointBox { x: (0.0, 0.0), y: (0.0, 0.1) };
    assert!(pareto(&motion, &flat, &sb, &options, &settings).is_err());
}
