//! Seed 003 §4.5 / Table 3 on exodyn's fitted quadratic surfaces: the discrete two-level mode
//! (all 2⁶ = 64 permutations, as DesignXplorer's MOGA "converged after 64 evaluations") and the
//! continuous NSGA-II search. docs/validation.md, "Response surfaces and NSGA-II".

mod common;
use common::seed003::{HIGH, LOW, Objectives, Study, table};
use exodyn_optim::{
    Goal, Importance, Nsga2Settings, ObjectiveKind, enumerate_levels, nsga2, select_candidates,
};

/// Table 3: inputs (P1, P5, P6, P10, P11, P12) and outputs (P7 mm, P8 MPa, P9 kg).
const TABLE3: [([f64; 6], [f64; 3]); 3] = [
    ([27.0, 4.5, 3.3, 16.5, 5.5, 18.0], [0.18752, 39.147, 0.54211]),
    ([27.0, 5.5, 3.3, 16.5, 5.5, 18.0], [0.1862, 40.016, 0.54303]),
    ([33.0, 4.5, 2.7, 16.5, 4.5, 22.0], [0.1598, 49.678, 0.55357]),
];

fn minimize_mass() -> Goal {
    Goal { column: 2, kind: ObjectiveKind::Minimize, importance: Importance::Default }
}

#[test]
fn discrete_two_level_mode_and_table_3() {
    let study = Study::two_level(Objectives::Mass);
    let pop = enumerate_levels(&study, 1000, true).unwrap();
    assert_eq!(pop.evaluations, 64);
    let outputs: Vec<[f64; 3]> = pop.members.iter().map(|m| study.outputs(&m.x)).collect();
    let feasible: Vec<bool> = pop.members.iter().map(|m| m.feasible()).collect();
    assert_eq!(feasible.iter().filter(|f| **f).count(), 20);
    let best = select_candidates(&outputs, &feasible, &[minimize_mass()], 5);
    let xs: Vec<&[f64]> = best.iter().map(|r| pop.members[r.index].x.as_slice()).collect();
    for (i, x) in xs.iter().enumerate() {
        eprintln!("rank {}: x {:?} → {:?}", i + 1, x, outputs[best[i].index]);
    }
    // Table 3's candidates are exodyn's ranks 2, 4 and 5, in the paper's order
    let rank_of = |x: &[f64; 6]| xs.iter().position(|y| *y == x.as_slice());
    assert_eq!(rank_of(&TABLE3[0].0), Some(1));
    assert_eq!(rank_of(&TABLE3[1].0), Some(3));
    assert_eq!(rank_of(&TABLE3[2].0), Some(4));
    // ranks 1 and 3 differ from Candidates 1 and 2 only in P6 (2.7 instead of 3.3), a change of
    // P9 below 0.06 %, far inside the surface's residual standard error for P9
    let sigma_p9 = study.m[2].stats.sigma;
    for (a, b) in [(0, 1), (2, 3)] {
        let (xa, xb) = (xs[a], xs[b]);
        let differ: Vec<usize> = (0..6).filter(|&j| xa[j] != xb[j]).collect();
        assert_eq!(differ, vec![2]);
        let dm = outputs[best[b].index][2] - outputs[best[a].index][2];
        assert!(
            dm > 0.0 && dm < 0.0006 * outputs[best[a].index][2] && dm < 0.5 * sigma_p9,
            "Δm {dm}, σ̂ {sigma_p9}"
        );
    }
    // the surrogate's predictions at Table 3's candidates: P9 within 1 %, P7 within 7 %, P8 within
    // 8 %; Candidates 1 and 2 lie inside the 95 % prediction intervals in every output
    for (c, (x, paper)) in TABLE3.iter().enumerate() {
        let y = study.outputs(x);
        let rel = |k: usize| (y[k] - paper[k]).abs() / paper[k];
        eprintln!("candidate {}: exodyn {:?} paper {:?}", c + 1, y, paper);
        assert!(rel(2) < 0.01 && rel(0) < 0.07 && rel(1) < 0.08, "candidate {}", c + 1);
        let inside = (0..3).all(|k| {
            let (lo, hi) = study.m[k].prediction_interval(x, 0.95).unwrap();
            lo <= paper[k] && paper[k] <= hi
        });
        assert_eq!(inside, c < 2, "candidate {}", c + 1);
    }
}

#[test]
fn discrete_mode_with_weighted_seek_goals() {
    // the paper's goals: seek P7 = 0 and P8 = 0, minimise P9. At default importance the score
    // (Eq. 16) prefers stiff, heavy corners; with P9 higher and the seeks lower, Table 3's
    // candidates come out at ranks 1, 3 and 5 (docs/validation.md)
    let study = Study::two_level(Objectives::Mass);
    let pop = enumerate_levels(&study, 1000, false).unwrap();
    let outputs: Vec<[f64; 3]> = pop.members.iter().map(|m| study.outputs(&m.x)).collect();
    let feasible: Vec<bool> = pop.members.iter().map(|m| m.feasible()).collect();
    let goals = |p7: Importance, p9: Importance| {
        [
            Goal { column: 0, kind: ObjectiveKind::Seek(0.0), importance: p7 },
            Goal { column: 1, kind: ObjectiveKind::Seek(0.0), importance: p7 },
            Goal { column: 2, kind: ObjectiveKind::Minimize, importance: p9 },
        ]
    };
    let rank = |g: &[Goal]| -> Vec<Vec<f64>> {
        select_candidates(&outputs, &feasible, g, 5)
            .iter()
            .map(|r| pop.members[r.index].x.clone())
            .collect()
    };
    let weighted = rank(&goals(Importance::Lower, Importance::Higher));
    assert_eq!(weighted[0], TABLE3[0].0);
    assert_eq!(weighted[2], TABLE3[1].0);
    assert_eq!(weighted[4], TABLE3[2].0);
    let default = rank(&goals(Importance::Default, Importance::Default));
    assert!(default.iter().all(|x| x[0] == 33.0), "{default:?}");
}

#[test]
fn continuous_search_beats_the_corners_and_the_design_points() {
    let study = Study::continuous(Objectives::Mass);
    let s = Nsga2Settings { pop_size: 100, generations: 200, seed: 1, ..Default::default() };
    let pop = nsga2(&study, &s).unwrap();
    let outputs: Vec<[f64; 3]> = pop.members.iter().map(|m| study.outputs(&m.x)).collect();
    let feasible: Vec<bool> = pop.members.iter().map(|m| m.feasible()).collect();
    let best = select_candidates(&outputs, &feasible, &[minimize_mass()], 1);
    let b = &pop.members[best[0].index];
    let [p7, p8, p9] = study.outputs(&b.x);
    eprintln!("continuous best: x {:?} P7 {p7} P8 {p8} P9 {p9}", b.x);
    // satisfies both constraints under the surrogate, within the bounds
    assert!(p7 <= 0.2 && p8 <= 55.0);
    assert!(b.x.iter().enumerate().all(|(j, v)| *v >= LOW[j] && *v <= HIGH[j]));
    // lighter than the paper's Candidate Point 1 (0.5421 kg) ...
    assert!(p9 < 0.54211);
    // ... and than the lightest evaluated design point that satisfies both constraints (FE values)
    let t = table();
    let lightest = t
        .iter()
        .filter(|r| r[7] <= 0.2 && r[8] <= 55.0)
        .min_by(|a, b| a[9].total_cmp(&b[9]))
        .unwrap();
    assert_eq!(lightest[0], 10.0); // P11 = 4.5 mm, the rest nominal: P7 0.195124, P8 53.92128
    assert_eq!(lightest[9], 0.474575);
    assert!(p9 < lightest[9]);
    // the optimum presses against both constraints (mass falls as stiffness and strength are spent)
    assert!(0.2 - p7 < 1e-3 && 55.0 - p8 < 0.5, "P7 {p7} P8 {p8}");
    // deterministic for the seed
    let again = nsga2(&study, &Nsga2Settings { parallel: false, ..s }).unwrap();
    assert_eq!(again.members[0].x, pop.members[0].x);
}
