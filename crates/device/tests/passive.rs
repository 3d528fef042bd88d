//! Passive moments against the transcribed coefficient tables (shared data), closed forms,
//! finite differences and the expected signs.

use exodyn_device::passive::{
    DoubleExponential, SagittalAngles, SagittalJoint, anderson_pandy, riener_edrich_1999,
    seed000_table1,
};

const D: f64 = std::f64::consts::PI / 180.0;

fn deg(hip: f64, knee: f64, ankle: f64) -> SagittalAngles {
    SagittalAngles { hip: hip * D, knee: knee * D, ankle: ankle * D }
}

fn read_rows(rel: &str) -> Option<Vec<Vec<String>>> {
    let path = exodyn_testdata::require(rel)?;
    let text = std::fs::read_to_string(path).ok()?;
    Some(
        text.lines()
            .skip(1)
            .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
            .collect(),
    )
}

fn num(s: &str) -> f64 {
    if s.is_empty() { 0.0 } else { s.parse().unwrap() }
}

fn joint_of(name: &str) -> SagittalJoint {
    match name {
        "hip" => SagittalJoint::Hip,
        "knee" => SagittalJoint::Knee,
        "ankle" => SagittalJoint::Ankle,
        _ => panic!("unknown joint {name}"),
    }
}

/// Evaluates the CSV's model directly (paper units: degrees, ankle plantarflexion +).
fn riener_from_csv(rows: &[Vec<String>], joint: &str, a_deg: f64, k_deg: f64, h_deg: f64) -> f64 {
    rows.iter()
        .filter(|r| r[0] == joint)
        .map(|r| {
            let sign = num(&r[2]);
            if r[1] == "offset" {
                sign * num(&r[3])
            } else {
                sign * (num(&r[3]) + num(&r[4]) * a_deg + num(&r[5]) * k_deg + num(&r[6]) * h_deg)
                    .exp()
            }
        })
        .sum()
}

#[test]
fn riener_edrich_constants_match_the_transcribed_table() {
    let Some(rows) = read_rows("bsp-tables/riener_edrich_1999_passive_moments.csv") else {
        return;
    };
    assert_eq!(rows.len(), 10);
    for r in &rows {
        let m = riener_edrich_1999(joint_of(&r[0]));
        let term = match r[1].as_str() {
            "exp1" => Some(m.exp1),
            "exp2" => Some(m.exp2),
            "exp3" => m.hyperextension,
            "offset" => {
                assert_eq!(m.offset, num(&r[3]), "{r:?}");
                assert_eq!(num(&r[2]), 1.0);
                continue;
            }
            t => panic!("unknown term {t}"),
        };
        let t = term.unwrap_or_else(|| panic!("{r:?}: term missing in the implementation"));
        let expected_sign = if r[1] == "exp2" { -1.0 } else { 1.0 };
        assert_eq!(num(&r[2]), expected_sign, "{r:?}");
        assert_eq!([t.c0, t.c_ankle, t.c_knee, t.c_hip], [3, 4, 5, 6].map(|i| num(&r[i])), "{r:?}");
    }
    // only the knee has the hyper-extension term (seed 000: "only when computing the knee")
    assert!(riener_edrich_1999(SagittalJoint::Hip).hyperextension.is_none());
    assert!(riener_edrich_1999(SagittalJoint::Ankle).hyperextension.is_none());
}

#[test]
fn riener_edrich_values_at_tabulated_angles_match_the_table_formula() {
    let Some(rows) = read_rows("bsp-tables/riener_edrich_1999_passive_moments.csv") else {
        return;
    };
    // the ranges of motion of Riener & Edrich's measurements, on a grid
    for h in [-15.0, 0.0, 30.0, 60.0, 90.0] {
        for k in [-5.0, 0.0, 20.0, 60.0, 100.0] {
            for a in [-30.0, -10.0, 0.0, 15.0, 25.0] {
                let ang = deg(h, k, a);
                for j in SagittalJoint::ALL {
                    // paper: ankle angle is plantarflexion +, and so is the ankle moment
                    let paper = riener_from_csv(&rows, j.name(), -a, k, h);
                    let expected = if j == SagittalJoint::Ankle { -paper } else { paper };
                    let got = riener_edrich_1999(j).moment(&ang);
                    assert!(
                        (got - expected).abs() < 1e-9 * (1.0 + expected.abs()),
                        "{j:?} {h} {k} {a}: {got} vs {expected}"
                    );
                }
            }
        }
    }
}

#[test]
fn riener_edrich_knee_at_zero_is_the_hand_sum() {
    // all angles 0: e^1.8 − e^−3.971 − 4.820 + e^2.220 (hyper-extension term included)
    let hand = 1.8f64.exp() - (-3.971f64).exp() - 4.820 + 2.220f64.exp();
    let got = riener_edrich_1999(SagittalJoint::Knee).moment(&SagittalAngles::default());
    assert!((got - hand).abs() < 1e-12);
    assert!((got - 10.4183).abs() < 1e-3, "{got}");
}

#[test]
fn anderson_pandy_constants_and_values_match_the_transcribed_table() {
    let Some(rows) = read_rows("bsp-tables/anderson_pandy_passive_moments_3dpredictsim.csv") else {
        return;
    };
    for (coord, joint) in [
        ("hip_flexion", SagittalJoint::Hip),
        ("knee_angle", SagittalJoint::Knee),
        ("ankle_angle", SagittalJoint::Ankle),
    ] {
        let r = rows.iter().find(|r| r[0] == coord).unwrap();
        let c: Vec<f64> = r[1..7].iter().map(|s| num(s)).collect();
        let m = anderson_pandy(joint);
        assert_eq!([m.k1, m.k2, m.k3, m.k4, m.theta_lower, m.theta_upper], c[..], "{coord}");
        // values over the coordinate's range (OpenSim sign), from the table formula
        let n = 40;
        for i in 0..=n {
            let q = c[4] + (c[5] - c[4]) * i as f64 / n as f64;
            let tau = c[0] * (c[1] * (q - c[5])).exp() + c[2] * (c[3] * (q - c[4])).exp();
            // knee_angle is negative in flexion in gait2392; CONVENTIONS has flexion positive
            let s = if coord == "knee_angle" { -1.0 } else { 1.0 };
            let got = m.moment(s * q);
            assert!((got - s * tau).abs() < 1e-12 * (1.0 + tau.abs()), "{coord} q={q}");
        }
    }
}

fn fd_check(f: impl Fn(f64) -> f64, g: f64, x: f64, what: &str) {
    let h = 1e-6;
    let fd = (f(x + h) - f(x - h)) / (2.0 * h);
    assert!((fd - g).abs() < 1e-6 * (1.0 + g.abs()), "{what} at {x}: analytic {g}, fd {fd}");
}

#[test]
fn derivatives_equal_finite_differences() {
    for j in SagittalJoint::ALL {
        let m = riener_edrich_1999(j);
        for (h, k, a) in [(10.0, 30.0, 5.0), (-10.0, -3.0, -20.0), (70.0, 90.0, 15.0)] {
            let base = deg(h, k, a);
            let g = m.gradient(&base);
            let at = |i: usize, x: f64| {
                let mut s = base;
                match i {
                    0 => s.hip = x,
                    1 => s.knee = x,
                    _ => s.ankle = x,
                }
                m.moment(&s)
            };
            fd_check(|x| at(0, x), g[0], base.hip, "hip");
            fd_check(|x| at(1, x), g[1], base.knee, "knee");
            fd_check(|x| at(2, x), g[2], base.ankle, "ankle");
        }
        let ap = anderson_pandy(j);
        for x in [-0.6, -0.2, 0.0, 0.1, 0.4, 1.2] {
            fd_check(|t| ap.moment(t), ap.derivative(x), x, "anderson-pandy");
        }
    }
}

#[test]
fn moments_are_continuous_over_the_range_of_motion() {
    // consecutive samples 0.01° apart differ by no more than the derivative allows: a jump
    // (a piecewise definition, a wrong branch) would exceed it
    let step = 0.01 * D;
    let check = |f: &dyn Fn(f64) -> f64, g: &dyn Fn(f64) -> f64, lo: f64, hi: f64, what: &str| {
        let n = ((hi - lo) / step) as usize;
        for i in 0..n {
            let (x0, x1) = (lo + i as f64 * step, lo + (i + 1) as f64 * step);
            let (f0, f1) = (f(x0), f(x1));
            assert!(f0.is_finite() && f1.is_finite(), "{what} at {x0}");
            let bound = 1.01 * step * g(x0).abs().max(g(x1).abs()) + 1e-12;
            assert!((f1 - f0).abs() <= bound, "{what}: jump at {x0}");
        }
    };
    let knee = riener_edrich_1999(SagittalJoint::Knee);
    let k = |x: f64| deg(20.0, 0.0, 0.0).knee + x;
    check(
        &|x| knee.moment(&SagittalAngles { knee: k(x), ..deg(20.0, 0.0, 0.0) }),
        &|x| knee.gradient(&SagittalAngles { knee: k(x), ..deg(20.0, 0.0, 0.0) })[1],
        -10.0 * D,
        120.0 * D,
        "riener knee",
    );
    for j in SagittalJoint::ALL {
        let ap = anderson_pandy(j);
        check(&|x| ap.moment(x), &|x| ap.derivative(x), -1.0, 1.5, "anderson-pandy");
    }
}

#[test]
fn signs_restore_towards_the_middle_of_the_range() {
    let re = |j, a: SagittalAngles| riener_edrich_1999(j).moment(&a);
    // hip: deep flexion is resisted by an extending (negative) moment, extension by a flexing one
    assert!(re(SagittalJoint::Hip, deg(100.0, 0.0, 0.0)) < 0.0);
    assert!(re(SagittalJoint::Hip, deg(-20.0, 0.0, 0.0)) > 0.0);
    // knee: hyper-extension gives a steep flexing moment (the exp(c10 + c11 θ) term)
    let hyper = re(SagittalJoint::Knee, deg(0.0, -5.0, 0.0));
    assert!(hyper > 15.0, "{hyper}");
    assert!(re(SagittalJoint::Knee, deg(0.0, 120.0, 0.0)) < 0.0);
    // ankle: dorsiflexion is resisted by a plantarflexing (negative) moment, and vice versa
    assert!(re(SagittalJoint::Ankle, deg(0.0, 0.0, 20.0)) < 0.0);
    assert!(re(SagittalJoint::Ankle, deg(0.0, 0.0, -30.0)) > 0.0);
    // passive elastic moments are (locally) restoring: dM/dθ < 0 about their own angle
    for (j, i, a) in [
        (SagittalJoint::Hip, 0, deg(30.0, 20.0, 0.0)),
        (SagittalJoint::Knee, 1, deg(20.0, 30.0, 0.0)),
        (SagittalJoint::Ankle, 2, deg(0.0, 20.0, 0.0)),
    ] {
        assert!(riener_edrich_1999(j).gradient(&a)[i] < 0.0, "{j:?}");
    }
    // Anderson–Pandy: beyond each limit the moment pushes back into the range
    for j in SagittalJoint::ALL {
        let ap = anderson_pandy(j);
        let (lo, hi) = if ap.coordinate_sign > 0.0 {
            (ap.theta_lower, ap.theta_upper)
        } else {
            (-ap.theta_upper, -ap.theta_lower)
        };
        assert!(ap.moment(hi + 0.05) < 0.0, "{j:?} upper");
        assert!(ap.moment(lo - 0.05) > 0.0, "{j:?} lower");
    }
    // the knee limit at hyper-extension is in the flexing direction
    assert!(anderson_pandy(SagittalJoint::Knee).moment(-0.2) > 20.0);
}

#[test]
fn table1_stiffness_and_damping_in_si() {
    let knee = seed000_table1(SagittalJoint::Knee);
    // 3.39 N m/° → 194.2 N m/rad; 10° of flexion needs 33.9 N m
    assert!((knee.stiffness - 3.39 * 180.0 / std::f64::consts::PI).abs() < 1e-12);
    assert!((knee.torque(10.0 * D, 0.0) - 33.9).abs() < 1e-9);
    // damping 0.013 N m s/° at 1 rad/s
    assert!((knee.torque(0.0, 1.0) - 0.013 * 180.0 / std::f64::consts::PI).abs() < 1e-12);
    assert!(knee.torque(-5.0 * D, -1.0) < 0.0);
    let ankle = seed000_table1(SagittalJoint::Ankle);
    let hip = seed000_table1(SagittalJoint::Hip);
    assert!((ankle.torque(1.0 * D, 0.0) - 4.87).abs() < 1e-12);
    assert!((hip.torque(1.0 * D, 0.0) - 3.60).abs() < 1e-12);
    // superposition: stiffness and damping add
    let s = hip.torque(0.3, 0.7);
    assert!((s - hip.torque(0.3, 0.0) - hip.torque(0.0, 0.7)).abs() < 1e-12);
    let _: DoubleExponential = riener_edrich_1999(SagittalJoint::Hip);
}
