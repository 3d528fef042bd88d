//! Leg synthesis: the closed-form leg path agrees with the general solver, a known geometry is
//! recovered from its own path, and a gait foot path (Winter 2009 Table A.2) is approached.

use exodyn_linkage::presets::{LegGeometry, LegMasses, seed003_leg};
use exodyn_linkage::synthesis::{
    LegPath, SynthesisSettings, SynthesisTarget, leg_path, match_path, synthesize,
};
use exodyn_linkage::{Vec2, sweep::sweep};

#[test]
fn closed_form_leg_path_matches_the_mechanism_solver() {
    let g = LegGeometry::seed003();
    let mut p = LegPath::default();
    leg_path(&g, 360, &mut p).unwrap();
    let mech = seed003_leg(&g, LegMasses::default()).unwrap().build().unwrap();
    let s = sweep(&mech, 360, false).unwrap();
    let (m, f) = (mech.point_id("M").unwrap(), mech.point_id("F").unwrap());
    for k in 0..360 {
        assert!((p.m[k] - (s.points[k][m] - s.points[k][f])).norm() < 1e-12);
        assert!((p.hip[k] - s.angles[k][0]).abs() < 1e-12);
        assert!((p.knee[k] - s.angles[k][1]).abs() < 1e-12);
    }
    // a path matches itself shifted, reversed and mirrored with zero error
    let moved: Vec<Vec2> = (0..360)
        .map(|k| {
            let q = p.m[(360 - k + 17) % 360];
            Vec2::new(-q.x + 0.3, q.y - 0.1)
        })
        .collect();
    let mm = match_path(&p.m, &moved).unwrap();
    assert!(mm.rmse < 1e-12 && mm.mirrored && mm.reversed, "{mm:?}");
}

fn target_from(g: &LegGeometry, n: usize) -> SynthesisTarget {
    let mut p = LegPath::default();
    leg_path(g, n, &mut p).unwrap();
    let r = |v: &[f64]| {
        v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(*x), b.max(*x)))
    };
    SynthesisTarget { path: p.m.clone(), hip_range: r(&p.hip), knee_range: r(&p.knee) }
}

#[test]
fn synthesis_recovers_a_reachable_target() {
    // target: the path and ranges of a leg with lengths changed by up to ±8 %
    let base = LegGeometry::seed003();
    let mut l = base.lengths();
    let f = [1.05, 0.97, 1.02, 1.04, 0.95, 1.03, 0.98, 1.06, 0.96, 1.08];
    for (v, k) in l.iter_mut().zip(f) {
        *v *= k;
    }
    let truth = base.with_lengths(&l);
    let target = target_from(&truth, 72);
    let s = SynthesisSettings {
        population: 60,
        generations: 60,
        bound_fraction: 0.12,
        ..Default::default()
    };
    let r = synthesize(base, &target, &s).unwrap();
    let nominal = r.nominal.unwrap();
    eprintln!(
        "nominal path error {:.2} mm, fitted {:.2} mm, range error {:.2} deg, {} evaluations",
        nominal.path_rmse * 1e3,
        r.fitted.path_rmse * 1e3,
        r.fitted.range_error.to_degrees(),
        r.evaluations
    );
    assert!(r.fitted.path_rmse < 0.5 * nominal.path_rmse, "no improvement");
    assert!(r.fitted.path_rmse < 0.006, "fitted path error {} m", r.fitted.path_rmse);
    assert!(r.fitted.range_error < 3f64.to_radians());
    assert!(r.fitted.min_sine >= s.min_sine);
    // deterministic for a seed
    let r2 = synthesize(base, &target, &s).unwrap();
    assert_eq!(r.geometry, r2.geometry);
}

/// Right ankle (lateral malleolus) relative to the greater trochanter over one right stride
/// (heel contact frames 28–97) from Winter (2009) Table A.2.
fn winter_foot_path() -> Option<Vec<Vec2>> {
    let path = exodyn_testdata::require("winter/csv/A2.Filtered_Marker_Kinematics.csv")?;
    let text = std::fs::read_to_string(path).ok()?;
    let mut out = Vec::new();
    for line in text.lines().skip(4) {
        let f: Vec<&str> = line.split(',').collect();
        let frame: usize = f.get(1)?.trim().parse().ok()?;
        if (28..97).contains(&frame) {
            let v = |i: usize| f.get(i).and_then(|s| s.trim().parse::<f64>().ok());
            out.push(Vec2::new(v(31)? - v(10)?, v(34)? - v(13)?));
        }
    }
    Some(out)
}

#[test]
fn synthesis_towards_a_gait_foot_path() {
    let Some(foot) = winter_foot_path() else { return };
    assert_eq!(foot.len(), 69);
    // scale the walking stride to the leg's fixed-frame stroke (≈ 0.35 of a walking stride)
    let scale = 0.35;
    let target = SynthesisTarget {
        path: foot.iter().map(|p| *p * scale).collect(),
        hip_range: ((-7f64).to_radians(), 27f64.to_radians()),
        knee_range: ((-2f64).to_radians(), 48f64.to_radians()),
    };
    let s = SynthesisSettings { population: 60, generations: 50, ..Default::default() };
    let r = synthesize(LegGeometry::seed003(), &target, &s).unwrap();
    let nominal = r.nominal.unwrap();
    eprintln!(
        "Winter foot path x{scale}: nominal error {:.1} mm, fitted {:.1} mm; range error {:.2} -> {:.2} deg",
        nominal.path_rmse * 1e3,
        r.fitted.path_rmse * 1e3,
        nominal.range_error.to_degrees(),
        r.fitted.range_error.to_degrees()
    );
    assert!(r.fitted.path_rmse < nominal.path_rmse);
    assert!(r.fitted.range_error < 3f64.to_radians());
}
