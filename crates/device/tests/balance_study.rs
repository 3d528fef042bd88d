//! Seed 002's balance-recovery study on a synthetic 179 Hz motion of `sample:balance_leg5` with
//! closed-form joint angles and a known upper-body load (a 45 kg carried mass at the top of the
//! hip bone, F = m (g − a_top)).
//!
//! The exact reactions are computed here independently of the engine: the paper's Eq. 11
//! backward recursion written out in the sagittal plane, with the link kinematics from the
//! closed-form angle derivatives (positions, velocities, accelerations of the joint points by
//! hand). The study must give the same per-stage peaks within 1e-9 (relative) from the exact
//! q, q̇, q̈ without filtering, and within 0.5 % from the sampled angles alone after the
//! default 6 Hz filtering and central differences.

use exodyn_device::balance_stages::StageMethod;
use exodyn_device::balance_study::{
    BalanceSettings, BalanceStudy, Stages, TrialMotion, balance_study,
};
use exodyn_kinetics::body_load::{BodyLoad, LoadForce, LoadPoint};
use exodyn_kinetics::joint_reactions::ReactionFrame;
use exodyn_model::samples::SEED002;
use std::f64::consts::PI;

const RATE: f64 = 179.0;
const DURATION: f64 = 1.4;
const UPPER_BODY_KG: f64 = 45.0;
const G: f64 = 9.80665;
/// How much slower than [`MOTION`] the motion of the filtered test is (its swing then lasts
/// about 0.75 s instead of 0.3 s, slow enough for a 6 Hz low-pass to keep its peaks).
const SLOW: f64 = 2.5;

/// A closed-form coordinate: value, first and second time derivative.
type Signal = fn(f64) -> [f64; 3];

fn gauss(t: f64, amp: f64, c: f64, s: f64) -> [f64; 3] {
    let u = (t - c) / s;
    let e = amp * (-u * u).exp();
    [e, e * (-2.0 * u / s), e * (4.0 * u * u - 2.0) / (s * s)]
}

fn logistic(t: f64, amp: f64, c: f64, s: f64) -> [f64; 3] {
    let l = 1.0 / (1.0 + (-(t - c) / s).exp());
    let d = l * (1.0 - l);
    [amp * l, amp * d / s, amp * d * (1.0 - 2.0 * l) / (s * s)]
}

/// The motion in the model's q order: phalanx_tx, phalanx_ty, phalanx_rz, metatarsal, ankle,
/// knee, hip. Stage I (to 0.5 s) a slow forward lean at the metatarsal joint; stage II
/// (0.5–0.8 s) the foot lifts (6 cm) and moves 0.45 m forward while knee, ankle and hip swing;
/// stage III settles.
const MOTION: [Signal; 7] = [
    |t| logistic(t, 0.45, 0.65, 0.05),
    |t| gauss(t, 0.06, 0.65, 0.07),
    |_| [0.0; 3],
    |t| logistic(t, -0.15, 0.35, 0.12),
    |t| gauss(t, 0.25, 0.65, 0.08),
    |t| gauss(t, -0.6, 0.65, 0.08),
    |t| gauss(t, 0.4, 0.62, 0.09),
];

/// Coordinate `i` of the motion slowed down `k` times: `q(t / k)` and its derivatives.
fn coord(i: usize, t: f64, k: f64) -> [f64; 3] {
    let [x, dx, ddx] = MOTION[i](t / k);
    [x, dx / k, ddx / (k * k)]
}

fn times(k: f64) -> Vec<f64> {
    let n = (k * DURATION * RATE).round() as usize + 1;
    (0..n).map(|i| i as f64 / RATE).collect()
}

/// (q, v, a) row-major at the times.
fn states(t: &[f64], k: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mut q, mut v, mut a) = (Vec::new(), Vec::new(), Vec::new());
    for &ti in t {
        for i in 0..MOTION.len() {
            let [x, dx, ddx] = coord(i, ti, k);
            q.push(x);
            v.push(dx);
            a.push(ddx);
        }
    }
    (q, v, a)
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Exact sagittal reactions (world x, y force and z moment about the joint) of the joints
/// phalanx, metatarsal, ankle, knee, hip at time t, by seed 002's Eq. 11 recursion.
fn exact_reactions(t: f64, k: f64) -> [[f64; 3]; 5] {
    let p = SEED002;
    let s: Vec<[f64; 3]> = (0..MOTION.len()).map(|i| coord(i, t, k)).collect();
    // Dempster/Winter radii of gyration about the centre of mass (Winter 2009 Table 4.1)
    let rho = [0.475, 0.475, 0.302, 0.323, 1.0 / 12f64.sqrt()];
    let len = [p.l_p, p.l_i, p.l_ti, p.l_fe, p.l_h];
    let mass = [p.m_p, p.m_fo, p.m_ti, p.m_fe, p.m_h];
    // absolute link angles and their rates
    let offs = [0.0, PI - p.psi, p.alpha - PI, p.beta, p.gamma];
    let joint = [s[2], s[3], s[4], s[5], s[6]];
    let (mut phi, mut w, mut al) = ([0.0; 5], [0.0; 5], [0.0; 5]);
    let (mut acc_phi, mut acc_w, mut acc_al) = (0.0, 0.0, 0.0);
    for i in 0..5 {
        acc_phi += offs[i] + joint[i][0];
        acc_w += joint[i][1];
        acc_al += joint[i][2];
        phi[i] = acc_phi;
        w[i] = acc_w;
        al[i] = acc_al;
    }
    // joint points (proximal ends), their accelerations; COMs and theirs
    let mut jp = [[0.0; 2]; 6];
    let mut ja = [[0.0; 2]; 6];
    jp[0] = [s[0][0], s[1][0]];
    ja[0] = [s[0][2], s[1][2]];
    jp[1] = jp[0]; // the talus hinges at the phalanges' origin (the metatarsal joint)
    ja[1] = ja[0];
    let step = |p0: [f64; 2], a0: [f64; 2], l: f64, i: usize| {
        let (c, sn) = (phi[i].cos(), phi[i].sin());
        (
            [p0[0] + l * c, p0[1] + l * sn],
            [
                a0[0] - l * sn * al[i] - l * c * w[i] * w[i],
                a0[1] + l * c * al[i] - l * sn * w[i] * w[i],
            ],
        )
    };
    for i in 1..5 {
        let (pp, aa) = step(jp[i], ja[i], len[i], i);
        jp[i + 1] = pp;
        ja[i + 1] = aa;
    }
    // COMs: phalanges at l_p/2 forward of the metatarsal joint, the others at mid-link
    let mut gp = [[0.0; 2]; 5];
    let mut ga = [[0.0; 2]; 5];
    for i in 0..5 {
        let (pp, aa) = step(jp[i], ja[i], 0.5 * len[i], i);
        gp[i] = pp;
        ga[i] = aa;
    }
    // upper body: carried mass at the hip bone's top
    let top = jp[5];
    let f_body = [UPPER_BODY_KG * (0.0 - ja[5][0]), UPPER_BODY_KG * (-G - ja[5][1])];
    // Eq. 11 from the hip bone down; next = what link i applies to link i+1 (at jp[i+1])
    let mut out = [[0.0; 3]; 5];
    let mut next_f = [-f_body[0], -f_body[1]];
    let mut next_n = 0.0;
    let mut next_at = top;
    for i in (0..5).rev() {
        let m = mass[i];
        let inertia = m * (rho[i] * len[i]).powi(2);
        let mi = [m * ga[i][0], m * (ga[i][1] + G)]; // m (a_G − g)
        let f = [mi[0] + next_f[0], mi[1] + next_f[1]];
        let r_next = [next_at[0] - jp[i][0], next_at[1] - jp[i][1]];
        let r_g = [gp[i][0] - jp[i][0], gp[i][1] - jp[i][1]];
        let n = next_n + cross(r_next, next_f) + cross(r_g, mi) + inertia * al[i];
        out[i] = [f[0], f[1], n];
        next_f = f;
        next_n = n;
        next_at = jp[i];
    }
    out
}

const JOINTS: [&str; 5] = ["phalanx", "metatarsal", "ankle", "knee", "hip"];

fn upper_body_load(model: &exodyn_model::Model) -> BodyLoad {
    let frame = model.frame_id("upper_body").unwrap();
    BodyLoad {
        segment: model.segment_id("hip").unwrap(),
        point: LoadPoint::Frame(frame),
        force: LoadForce::CarriedMass(UPPER_BODY_KG),
    }
}

/// Largest relative difference of the study's peaks to the exact ones (frames `frames` of the
/// trial), components on the scale of their joint's magnitude peak in the stage.
fn compare(
    study: &BalanceStudy,
    t: &[f64],
    k: f64,
    frames: std::ops::Range<usize>,
    check_times: bool,
) -> f64 {
    let exact: Vec<[[f64; 3]; 5]> = frames.clone().map(|i| exact_reactions(t[i], k)).collect();
    let tt: Vec<f64> = frames.map(|k| t[k]).collect();
    let mut worst = 0.0f64;
    for p in &study.peaks {
        let (joint, comp) = p.column.split_once("_reaction_").unwrap();
        let j = JOINTS.iter().position(|n| *n == joint).unwrap();
        let in_stage: Vec<usize> =
            (0..tt.len()).filter(|&i| tt[i] >= p.span.0 && tt[i] <= p.span.1).collect();
        let series: Vec<f64> = in_stage
            .iter()
            .map(|&i| {
                let [fx, fy, mz] = exact[i][j];
                match comp {
                    "fx" => fx,
                    "fy" => fy,
                    "fz" | "mx" | "my" => 0.0,
                    "mz" => mz,
                    "fmag" => fx.hypot(fy),
                    "mmag" => mz.abs(),
                    c => panic!("column {c}"),
                }
            })
            .collect();
        let (ipk, pk) = series
            .iter()
            .copied()
            .enumerate()
            .fold((0, 0.0f64), |b, (i, x)| if x.abs() > b.1.abs() { (i, x) } else { b });
        let scale = in_stage
            .iter()
            .map(|&i| {
                let [fx, fy, mz] = exact[i][j];
                if comp.starts_with('f') { fx.hypot(fy) } else { mz.abs() }
            })
            .fold(0.0f64, f64::max)
            .max(1e-9);
        let err = (p.peak.0 - pk).abs() / scale;
        if std::env::var("BALANCE_DEBUG").is_ok() && err > 5e-3 {
            eprintln!("  {} stage {}: {:.3} % (scale {scale:.1})", p.column, p.stage, 100.0 * err);
        }
        worst = worst.max(err);
        if check_times && pk.abs() > 1e-6 * scale {
            assert!(
                (p.peak.1 - tt[in_stage[ipk]]).abs() < 1e-12,
                "{} stage {}: peak at {} s, exact at {} s",
                p.column,
                p.stage,
                p.peak.1,
                tt[in_stage[ipk]]
            );
        }
    }
    worst
}

#[test]
fn exact_states_give_the_exact_peaks_to_1e_9() {
    let model = exodyn_model::samples::balance_leg5();
    let t = times(1.0);
    let (q, v, a) = states(&t, 1.0);
    let settings = BalanceSettings { lowpass_hz: None, frame: ReactionFrame::World };
    let stages = Stages::Given(vec![0.0, 0.5, 0.8, t[t.len() - 1]]);
    let study = balance_study(
        &model,
        TrialMotion::States { time: &t, q: &q, v: &v, a: &a },
        &[upper_body_load(&model)],
        &stages,
        &settings,
    )
    .unwrap();
    assert_eq!(study.peaks.len(), 3 * 5 * 8);
    let worst = compare(&study, &t, 1.0, 0..t.len(), true);
    eprintln!("exact states, no filter: worst peak difference {worst:.2e} of the stage's peak");
    assert!(worst < 1e-9, "{worst:e}");
    // every frame, not only the peaks: the engine's world-frame reactions are Eq. 11's
    let w = study.reactions.labels.len();
    for (k, row) in study.reactions.values.chunks(w).enumerate() {
        let e = exact_reactions(t[k], 1.0);
        for (j, ej) in e.iter().enumerate() {
            let r = &row[8 * j..8 * j + 8];
            let scale = 1.0 + ej[0].hypot(ej[1]);
            assert!((r[0] - ej[0]).abs() < 1e-9 * scale && (r[1] - ej[1]).abs() < 1e-9 * scale);
            assert!((r[5] - ej[2]).abs() < 1e-9 * (1.0 + ej[2].abs()), "{} mz", JOINTS[j]);
            assert!(r[2].abs() < 1e-9 * scale && r[3].abs() < 1e-9 * scale);
        }
    }
}

#[test]
fn sampled_angles_after_default_filtering_give_the_peaks_within_half_a_percent() {
    let model = exodyn_model::samples::balance_leg5();
    let t = times(SLOW);
    let (q, _, _) = states(&t, SLOW);
    let settings = BalanceSettings::default();
    assert_eq!(settings.lowpass_hz, Some(6.0));
    let stages = Stages::Given(vec![0.0, 0.5 * SLOW, 0.8 * SLOW, t[t.len() - 1]]);
    let study = balance_study(
        &model,
        TrialMotion::Positions { time: &t, q: &q },
        &[upper_body_load(&model)],
        &stages,
        &settings,
    )
    .unwrap();
    assert!(study.filter.contains("6 Hz"), "{}", study.filter);
    let worst = compare(&study, &t, SLOW, 1..t.len() - 1, false);
    eprintln!(
        "sampled angles ({SLOW}x slower), 6 Hz + central differences: worst peak difference {:.3} %",
        100.0 * worst
    );
    assert!(worst < 5e-3, "{:.3} %", 100.0 * worst);
}

/// At the paper's pace (a 0.3 s swing) a 6 Hz low-pass cuts the swing's inertial peaks by
/// several per cent: the study must say so (documented in docs/theory/joint-reactions.md);
/// a cut-off that passes the motion (20 Hz) keeps them within 0.5 %.
#[test]
fn at_the_papers_pace_six_hertz_attenuates_the_swing_peaks() {
    let model = exodyn_model::samples::balance_leg5();
    let t = times(1.0);
    let (q, _, _) = states(&t, 1.0);
    let stages = Stages::Given(vec![0.0, 0.5, 0.8, t[t.len() - 1]]);
    let mut worst = Vec::new();
    for fc in [6.0, 20.0] {
        let settings = BalanceSettings { lowpass_hz: Some(fc), frame: ReactionFrame::World };
        let study = balance_study(
            &model,
            TrialMotion::Positions { time: &t, q: &q },
            &[upper_body_load(&model)],
            &stages,
            &settings,
        )
        .unwrap();
        let w = compare(&study, &t, 1.0, 1..t.len() - 1, false);
        eprintln!("paper's pace, {fc} Hz: worst peak difference {:.2} %", 100.0 * w);
        worst.push(w);
    }
    assert!(worst[0] > 0.02, "6 Hz: {:.3} %", 100.0 * worst[0]);
    assert!(worst[1] < 5e-3, "20 Hz: {:.3} %", 100.0 * worst[1]);
}

#[test]
fn stages_found_from_the_foot_speed_are_where_it_crosses_the_threshold() {
    let model = exodyn_model::samples::balance_leg5();
    let t = times(1.0);
    let (q, v, a) = states(&t, 1.0);
    let settings = BalanceSettings { lowpass_hz: None, frame: ReactionFrame::World };
    let foot = model.frame_id("MT5").unwrap();
    let study = balance_study(
        &model,
        TrialMotion::States { time: &t, q: &q, v: &v, a: &a },
        &[],
        &Stages::Detect { point: foot, method: StageMethod::Threshold(None) },
        &settings,
    )
    .unwrap();
    let b = &study.boundaries;
    assert_eq!(b.len(), 4);
    // closed-form foot speed; the threshold is 10 % of its peak on the samples
    let speed = |t: f64| MOTION[0](t)[1].hypot(MOTION[1](t)[1]);
    let peak = t.iter().map(|&x| speed(x)).fold(0.0, f64::max);
    for &tb in &b[1..3] {
        let s = speed(tb);
        assert!(
            (s - 0.1 * peak).abs() < 0.02 * peak,
            "speed {s} at boundary {tb} s, threshold {}",
            0.1 * peak
        );
    }
    assert!(b[1] > 0.4 && b[1] < 0.6 && b[2] > 0.7 && b[2] < 0.9, "{b:?}");
}

#[test]
fn bad_input_is_an_error() {
    let model = exodyn_model::samples::balance_leg5();
    let t = times(1.0);
    let (q, _, _) = states(&t, 1.0);
    let settings = BalanceSettings::default();
    let motion = TrialMotion::Positions { time: &t, q: &q };
    // stages outside the trial
    let e = balance_study(&model, motion, &[], &Stages::Given(vec![0.0, 0.5, 2.5]), &settings)
        .unwrap_err();
    assert!(e.to_string().contains("outside the trial"), "{e}");
    // a load series with NaN
    let n = t.len();
    let mut force = vec![exodyn_model::Vec3::new(0.0, -400.0, 0.0); n];
    force[17].y = f64::NAN;
    let load = BodyLoad {
        segment: model.segment_id("hip").unwrap(),
        point: LoadPoint::Frame(model.frame_id("upper_body").unwrap()),
        force: LoadForce::Series { force, moment: vec![exodyn_model::Vec3::zeros(); n] },
    };
    let e = balance_study(&model, motion, &[load], &Stages::Given(vec![0.0, 1.0]), &settings)
        .unwrap_err();
    assert!(e.to_string().contains("frame 17"), "{e}");
}

/// `sample:balance_leg5` at q = 0 stands in seed 002's Stage I posture (§II: ψ 56.56°,
/// α 126.12°, β 0.18°, γ 3.73°) with Table I's link lengths, read off its markers.
#[test]
fn balance_leg5_stands_in_the_stage_one_posture_with_table_one_lengths() {
    use exodyn_dynamics::{Workspace, fk_positions, frame_pose};
    let model = exodyn_model::samples::balance_leg5();
    let mut ws = Workspace::new(&model);
    fk_positions(&model, &mut ws, &model.neutral_q()).unwrap();
    let p = |n: &str| frame_pose(&model, &ws, model.frame_id(n).unwrap()).unwrap().trans;
    let (mt, ank, kne, asi, sob) = (p("MT5"), p("ANK"), p("KNE"), p("ASI"), p("SOB"));
    let deg = |a: exodyn_model::Vec3, b: exodyn_model::Vec3| a.angle(&b).to_degrees();
    let x = exodyn_model::Vec3::x();
    assert!((deg(ank - mt, -x) - 56.56).abs() < 1e-9, "psi {}", deg(ank - mt, -x));
    assert!((deg(mt - ank, kne - ank) - 126.12).abs() < 1e-9);
    assert!((deg(kne - ank, asi - kne) - 0.18).abs() < 1e-6);
    assert!((deg(asi - kne, sob - asi) - 3.73).abs() < 1e-6);
    for (a, b, l) in [(mt, ank, 0.15), (ank, kne, 0.3), (kne, asi, 0.45), (asi, sob, 0.2)] {
        assert!(((b - a).norm() - l).abs() < 1e-12);
    }
    assert!(mt.norm() < 1e-15 && p("HEE").y.abs() < 1e-12);
    assert_eq!(model.nv(), 7);
    let total: f64 = model.segments().iter().map(|s| s.inertia.mass).sum();
    assert!((total - 11.25).abs() < 1e-12);
}

/// With seeded measurement noise on the sampled angles (0.01° rms; 0.1 mm on the foot's
/// translations) the default 6 Hz filter is what makes the peaks usable: measured 4.2 % worst
/// (the small stage I moments, e.g. the hip's 35 N m; forces within 1.1 %), against tens of
/// per cent unfiltered. Twice differentiated noise, not the filter's attenuation, sets this
/// error (docs/theory/joint-reactions.md).
#[test]
fn noisy_sampled_angles_need_the_filter() {
    let model = exodyn_model::samples::balance_leg5();
    let t = times(SLOW);
    let (mut q, _, _) = states(&t, SLOW);
    // Box–Muller on a xorshift64* stream, seed fixed
    let mut s = 0x2545_F491_4F6C_DD1Du64;
    let mut uniform = move || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        ((s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let nq = model.nq();
    for (k, x) in q.iter_mut().enumerate() {
        let g = (-2.0 * uniform().ln()).sqrt() * (2.0 * PI * uniform()).cos();
        let sigma = if k % nq < 2 { 1e-4 } else { 0.01f64.to_radians() };
        *x += sigma * g;
    }
    let stages = Stages::Given(vec![0.0, 0.5 * SLOW, 0.8 * SLOW, t[t.len() - 1]]);
    let mut worst = Vec::new();
    for lowpass_hz in [Some(6.0), None] {
        let settings = BalanceSettings { lowpass_hz, ..BalanceSettings::default() };
        let study = balance_study(
            &model,
            TrialMotion::Positions { time: &t, q: &q },
            &[upper_body_load(&model)],
            &stages,
            &settings,
        )
        .unwrap();
        let w = compare(&study, &t, SLOW, 1..t.len() - 1, false);
        eprintln!(
            "noisy sampled angles, filter {lowpass_hz:?} Hz: worst peak difference {:.2} %",
            100.0 * w
        );
        worst.push(w);
    }
    assert!(worst[0] < 0.05, "6 Hz: {:.2} %", 100.0 * worst[0]);
    assert!(
        worst[1] > 5.0 * worst[0],
        "unfiltered {:.2} % vs 6 Hz {:.2} %",
        100.0 * worst[1],
        100.0 * worst[0]
    );
}
