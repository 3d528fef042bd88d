//! The device analyses as library calls, against closed forms: actuator work, speed and RMS
//! torque of a sine motion under a constant moment; Eq. 8 bands of a pendulum from its
//! closed-form torque, u = p [(tau_m)^2 + (tau_I)^2]^1/2 with tau_m the mass share and tau_I
//! the inertia share (seed 000 Eq. 8); stage
//! peaks of a ramp; passive moments unchanged when the same angles come in degrees.

use std::path::PathBuf;

use exodyn_device::attachment_search::PointBox;
use exodyn_pipeline::device::actuator::{ActuatorOptions, actuator};
use exodyn_pipeline::device::passive::{PassiveForm, PassiveOptions, passive};
use exodyn_pipeline::device::prosthesis::{ProsthesisOptions, SearchObjective, prosthesis};
use exodyn_pipeline::device::stage_peaks::{StagePeaksOptions, stage_peaks_of_table};
use exodyn_pipeline::device::uncertainty::{UncertaintyOptions, uncertainty};
use exodyn_pipeline::device::window::Window;

fn tmp(name: &str) -> PathBuf {
    let d =
        std::env::temp_dir().join(format!("exodyn-pipeline-device-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// CSV rows of `f(t)` columns at `n` samples over `0..t_end` s.
fn table(header: &str, n: usize, t_end: f64, f: impl Fn(f64) -> Vec<f64>) -> String {
    let mut s = format!("time,{header}\n");
    for i in 0..n {
        let t = t_end * i as f64 / (n - 1) as f64;
        let row: Vec<String> = f(t).iter().map(|x| x.to_string()).collect();
        s.push_str(&format!("{t},{}\n", row.join(",")));
    }
    s
}

#[test]
fn actuator_requirements_of_a_sine_under_a_constant_moment() {
    let d = tmp("act");
    let p = d.join("in.csv");
    let (m, factor) = (12.0, 1.5);
    std::fs::write(&p, table("theta,tau", 2001, 2.0, |t| vec![t.sin(), m])).unwrap();
    let r = actuator(&ActuatorOptions {
        input: Some(p),
        angles: None,
        window: Window::default(),
        joints: vec!["knee=theta,tau".into()],
        degrees: false,
        factor,
    })
    .unwrap();
    let (name, q) = &r.joints[0];
    assert_eq!(name, "knee");
    // torque factor x M throughout: RMS and peak are it, work = M' (theta(2) - theta(0))
    assert!((q.rms_torque - factor * m).abs() < 1e-12);
    assert!((q.peak_torque.0 - factor * m).abs() < 1e-12);
    let work = factor * m * 2.0f64.sin();
    assert!((q.net_work - work).abs() < 1e-9, "{} vs {work}", q.net_work);
    // |d theta/dt| = |cos t| peaks at t = 0 (1 rad/s); second-order differences
    assert!((q.peak_speed.0.abs() - 1.0).abs() < 1e-5, "{:?}", q.peak_speed);
    assert_eq!(r.rows, 2001);
    assert!(r.csv.starts_with("joint,factor,"));
    assert!(r.csv.lines().nth(1).unwrap().starts_with("knee,1.5,"));
}

#[test]
fn uncertainty_bands_of_a_pendulum_are_the_closed_form() {
    let d = tmp("unc");
    let p = d.join("states.csv");
    // tau = m (lc^2 a + g lc sin q) + I a: the mass share and the inertia share
    std::fs::write(
        &p,
        table("q:hinge,v:hinge,a:hinge", 11, 1.0, |t| vec![0.2 + t, 1.0 - t, 0.5 - t]),
    )
    .unwrap();
    let model = exodyn_model::samples::pendulum();
    let fractions = [0.3, 0.9];
    let r = uncertainty(&UncertaintyOptions {
        model,
        model_label: "sample:pendulum".into(),
        input: p,
        degrees: false,
        fractions: fractions.to_vec(),
        segments: vec![],
    })
    .unwrap();
    assert_eq!(r.dofs, vec!["hinge".to_string()]);
    use exodyn_model::samples::{G, PENDULUM_IZZ, PENDULUM_LC, PENDULUM_MASS};
    let (m, lc, i) = (PENDULUM_MASS, PENDULUM_LC, PENDULUM_IZZ);
    let (mut peak, mut peak_up) = (0.0f64, [0.0f64; 2]);
    for line in r.csv.lines().skip(1) {
        let x: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let (q, a) = (0.2 + x[0], 0.5 - x[0]);
        let (tm, ti) = (m * (lc * lc * a + G * lc * q.sin()), i * a);
        let tau = tm + ti;
        let u = (tm * tm + ti * ti).sqrt();
        let tol = 1e-9 * tau.abs().max(1.0);
        assert!((x[1] - tau).abs() < tol, "{} vs {tau}", x[1]);
        // columns: time, tau, lower30, upper30, lower90, upper90
        for (k, p) in fractions.iter().enumerate() {
            assert!((x[2 + 2 * k] - (tau - p * u)).abs() < tol, "lower {p}");
            assert!((x[3 + 2 * k] - (tau + p * u)).abs() < tol, "upper {p}");
            peak_up[k] = peak_up[k].max(tau.abs() + p * u);
        }
        peak = peak.max(tau.abs());
    }
    for (up, got) in peak_up.iter().zip(&r.correction_factors) {
        let cf = up / peak;
        assert!((got[0] - cf).abs() < 1e-9, "{got:?} vs {cf}");
    }
    assert!((r.peaks[0] - peak).abs() < 1e-9);
}

#[test]
fn stage_peaks_of_a_ramp_are_at_the_stage_ends() {
    let d = tmp("stage");
    let p = d.join("loads.csv");
    std::fs::write(&p, table("f,m", 101, 1.0, |t| vec![100.0 * t, -3.0 * t])).unwrap();
    let r = stage_peaks_of_table(&StagePeaksOptions {
        input: p,
        stages: vec![0.0, 0.3, 1.0],
        columns: vec![],
        degrees: false,
    })
    .unwrap();
    assert_eq!(r.columns, vec!["f".to_string(), "m".to_string()]);
    for pk in &r.peaks {
        let end = if pk.stage == 1 { 0.3 } else { 1.0 };
        let k = if pk.column == "f" { 100.0 } else { -3.0 };
        assert!((pk.peak.0 - k * end).abs() < 1e-9, "{pk:?}");
        assert!((pk.peak.1 - end).abs() < 1e-9, "{pk:?}");
    }
    assert_eq!(r.csv.lines().count(), 1 + 4);
}

#[test]
fn passive_moments_are_the_same_from_degrees() {
    let d = tmp("pas");
    let angles = |t: f64| vec![0.3 * t.sin(), 0.6 + 0.2 * t, -0.1 + 0.05 * t];
    let rad = d.join("rad.csv");
    let deg = d.join("deg.csv");
    std::fs::write(&rad, table("hip_flexion,knee_flexion,ankle_dorsiflexion", 51, 1.0, angles))
        .unwrap();
    std::fs::write(
        &deg,
        table("hip_flexion,knee_flexion,ankle_dorsiflexion", 51, 1.0, |t| {
            angles(t).into_iter().map(f64::to_degrees).collect()
        }),
    )
    .unwrap();
    let opts = |input: PathBuf, degrees: bool, form: PassiveForm| PassiveOptions {
        input: Some(input),
        window: Window::default(),
        form,
        hip: "hip_flexion".into(),
        knee: "knee_flexion".into(),
        ankle: "ankle_dorsiflexion".into(),
        knee_sign: 1.0,
        degrees,
    };
    for form in [PassiveForm::RienerEdrich, PassiveForm::AndersonPandy, PassiveForm::Table1] {
        let a = passive(&opts(rad.clone(), false, form)).unwrap();
        let b = passive(&opts(deg.clone(), true, form)).unwrap();
        let parse = |s: &str| -> Vec<f64> {
            s.lines()
                .skip(1)
                .flat_map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()))
                .collect()
        };
        let (x, y) = (parse(&a.csv), parse(&b.csv));
        assert_eq!(x.len(), 51 * 4);
        let worst = x.iter().zip(&y).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-9, "{form:?}: {worst}");
        assert!(a.peaks.iter().any(|p| p.0 != 0.0), "{form:?}: all zero");
    }
    // the degrees flag on an STO that says inDegrees=no is a usage error
    let sto = d.join("rad.sto");
    std::fs::write(
        &sto,
        "x\nversion=1\nnRows=3\nnColumns=4\ninDegrees=no\nendheader\ntime\thip_flexion\tknee_flexion\tankle_dorsiflexion\n0\t0\t0\t0\n0.1\t0\t0\t0\n0.2\t0\t0\t0\n",
    )
    .unwrap();
    let e = passive(&opts(sto, true, PassiveForm::RienerEdrich)).err().unwrap();
    assert!(e.downcast_ref::<exodyn_pipeline::UsageError>().is_some(), "{e}");
}

fn prosthesis_options(input: PathBuf) -> ProsthesisOptions {
    ProsthesisOptions {
        input: Some(input),
        angles: None,
        window: Window::default(),
        angle: Some("knee".into()),
        moment: Some("moment".into()),
        joint: "knee_flexion".into(),
        degrees: false,
        thigh_point: Some([-0.04, 0.05]),
        shank_point: Some([-0.03, -0.06]),
        search: None,
        objective: SearchObjective::PeakForce,
        grid: 6,
        seed: 1,
        stroke: 0.2,
        min_moment_arm: 1e-3,
    }
}

#[test]
fn prosthesis_plan_is_the_geometry_of_the_two_points() {
    let d = tmp("pros");
    let p = d.join("knee.csv");
    std::fs::write(
        &p,
        table("knee,moment", 201, 1.0, |t| vec![0.1 + 0.8 * t * t, 30.0 - 50.0 * t]),
    )
    .unwrap();
    let r = prosthesis(&prosthesis_options(p.clone())).unwrap();
    let (dp, e) = ([-0.04, 0.05], [-0.03, -0.06]);
    // L(theta) = |R(-theta) e - d|, r = dL/dtheta (central difference), F = M / r
    let len = |th: f64| {
        let (c, s) = (th.cos(), th.sin());
        let x = c * e[0] + s * e[1] - dp[0];
        let y = -s * e[0] + c * e[1] - dp[1];
        x.hypot(y)
    };
    for (k, &t) in r.time.iter().enumerate() {
        let th = 0.1 + 0.8 * t * t;
        let m = 30.0 - 50.0 * t;
        assert!((r.plan.length[k] - len(th)).abs() < 1e-12, "length at {t}");
        let arm = (len(th + 1e-6) - len(th - 1e-6)) / 2e-6;
        assert!((r.plan.moment_arm[k] - arm).abs() < 1e-8, "moment arm at {t}");
        assert!((r.plan.force[k] - m / arm).abs() < 1e-6 * (m / arm).abs().max(1.0));
    }
    assert!(r.candidates.is_none());
    // the search over a box holding the given points finds a peak force at most theirs
    let mut o = prosthesis_options(p);
    o.thigh_point = None;
    o.shank_point = None;
    o.search = Some((
        PointBox { x: (-0.06, -0.02), y: (0.03, 0.08) },
        PointBox { x: (-0.05, -0.01), y: (-0.09, -0.04) },
    ));
    let s = prosthesis(&o).unwrap();
    let peak = |f: &[f64]| f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(peak(&s.plan.force) <= peak(&r.plan.force) + 1e-9);
    let c = s.candidates.unwrap();
    assert!(c.csv.starts_with("rank,thigh_x"), "{}", c.said);
}
