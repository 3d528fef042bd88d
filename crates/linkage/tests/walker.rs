//! Floating-frame forward dynamics with ground contact (crate::walker): energy conservation of a
//! free four-bar, Coulomb's stick/slip limit for a block on a ramp, constraint drift and the
//! weight balance of the seed 003 leg walking on level ground, and the kinetostatic drive
//! torques matching the motor's.

use exodyn_linkage::contact::ContactModel;
use exodyn_linkage::mechanism::Mechanism;
use exodyn_linkage::ode::Tolerance;
use exodyn_linkage::presets::{LegGeometry, LegMasses, four_bar, seed003_leg};
use exodyn_linkage::terrain::Terrain;
use exodyn_linkage::vec2::Vec2;
use exodyn_linkage::walker::{
    Attach, ContactPoint, FrameBody, FrameMotion, LegLoads, Motor, Walker, WalkerSpec,
};
use exodyn_linkage::{Branch, dynamics};

const G: f64 = 9.80665;

fn base_spec(legs: Vec<f64>, frame_motion: FrameMotion, motor: Motor) -> WalkerSpec {
    WalkerSpec {
        legs,
        frame: FrameBody { mass: 10.0, inertia: 0.5, com: Vec2::new(-0.135, 0.21) },
        frame_motion,
        motor,
        contact: ContactModel::default(),
        contacts: Vec::new(),
        terrain: Terrain::level(0.0),
        humans: Vec::new(),
        gravity: Vec2::new(0.0, -G),
        max_pitch: 1.0,
        max_tracking_error: 0.5,
    }
}

#[test]
fn free_four_bar_conserves_energy_over_10_s() {
    let mech = four_bar(0.04, 0.12, 0.09, 0.10, 0.0, Branch::Left, 1.2).unwrap().build().unwrap();
    let spec = base_spec(vec![0.0], FrameMotion::Fixed, Motor::Free);
    let mut w = Walker::new(&mech, spec, 0.0).unwrap();
    let mut y = w.initial_state(0.0, 0.0, 0.0);
    let n = w.n_dof();
    y[n + 3] = 12.0; // crank rate [rad/s]: turns over the top under gravity
    let tol = Tolerance { rtol: 1e-12, atol: 1e-13, max_step: 0.01, min_step: 1e-12 };
    let mut e = Vec::new();
    let mut rates = Vec::new();
    w.simulate(&mut y, 10.0, 0.01, &tol, |w, _t, y| {
        e.push(w.energy());
        rates.push(y[n + 3]);
    })
    .unwrap();
    let e0 = e[0];
    let swing = e.iter().map(|v| (v - e0).abs()).fold(0.0, f64::max);
    // kinetic energy at the start (potential is measured from the origin, so use T)
    let mut an = exodyn_linkage::Analysis::new(&mech).unwrap();
    an.solve_position(0.0).unwrap();
    an.set_crank_motion(12.0, 0.0);
    an.solve_velocity().unwrap();
    let ke_max = an.kinetic_energy();
    eprintln!("energy drift {swing:e} J over 10 s (T0 = {ke_max:e} J)");
    assert!(swing < 1e-6 * ke_max, "energy drift {swing:e} J over 10 s (T0 = {ke_max:e} J)");
    // the motion is not uniform (gravity does work back and forth)
    let (lo, hi) = rates.iter().fold((f64::MAX, f64::MIN), |(a, b), &r| (a.min(r), b.max(r)));
    assert!(hi - lo > 1.0, "crank rate {lo}…{hi} rad/s");
}

#[test]
fn fixed_frame_matches_the_one_dof_reduction() {
    // the same torque-driven leg by Eq. 33 (crate::dynamics, RK4) and by the walker (Eq. W2)
    let mech = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap().build().unwrap();
    let ref_states = dynamics::simulate(&mech, 0.3, 0.0, 2.0, 1e-4, 10_000).unwrap();
    let spec = base_spec(vec![0.0], FrameMotion::Fixed, Motor::Torque(0.3));
    let mut w = Walker::new(&mech, spec, 0.0).unwrap();
    let mut y = w.initial_state(0.0, 0.0, 0.0);
    let n = w.n_dof();
    y[n + 3] = 2.0;
    let tol = Tolerance { rtol: 1e-11, atol: 1e-12, max_step: 0.01, min_step: 1e-12 };
    w.simulate(&mut y, 1.0, 0.5, &tol, |_, _, _| {}).unwrap();
    let last = ref_states.last().unwrap();
    assert!((y[3] - last.phi).abs() < 1e-7, "φ {} vs {}", y[3], last.phi);
    assert!((y[n + 3] - last.rate).abs() < 1e-6, "φ̇ {} vs {}", y[n + 3], last.rate);
}

/// A 2 kg block 0.2 × 0.1 m resting on an inclined plane of `slope` with friction `mu`;
/// returns its velocity along the slope (up positive) at 0.5 s and 1.5 s.
fn block_on_ramp(slope: f64, mu: f64) -> (f64, f64, f64) {
    let mech = four_bar(0.04, 0.12, 0.09, 0.10, 0.0, Branch::Left, 1.2).unwrap().build().unwrap();
    let mut spec = base_spec(Vec::new(), FrameMotion::Free, Motor::Free);
    spec.frame = FrameBody {
        mass: 2.0,
        inertia: 2.0 * (0.2f64.powi(2) + 0.1f64.powi(2)) / 12.0,
        com: Vec2::ZERO,
    };
    spec.contact.friction = mu;
    spec.terrain = Terrain::incline(0.0, slope);
    spec.contacts = vec![
        ContactPoint { name: "heel".into(), attach: Attach::Frame, local: Vec2::new(-0.1, -0.05) },
        ContactPoint { name: "toe".into(), attach: Attach::Frame, local: Vec2::new(0.1, -0.05) },
    ];
    let depth = spec.contact.static_depth(2.0 * G * slope.cos() / 2.0);
    let mut w = Walker::new(&mech, spec, 0.0).unwrap();
    let mut y = w.initial_state(0.0, 0.0, 0.0);
    let nrm = Vec2::new(-slope.sin(), slope.cos());
    let c = nrm * (0.05 - depth);
    y[0] = c.x;
    y[1] = c.y;
    y[2] = slope;
    let nd = w.n_dof();
    let tol = Tolerance { rtol: 1e-8, atol: 1e-10, max_step: 0.005, min_step: 1e-12 };
    let tang = Vec2::new(slope.cos(), slope.sin());
    let mut v = Vec::new();
    w.simulate(&mut y, 1.5, 0.5, &tol, |_, _, y| v.push(Vec2::new(y[nd], y[nd + 1]).dot(tang)))
        .unwrap();
    (v[1], v[3], y[2] - slope)
}

#[test]
fn block_on_ramp_sticks_or_slides_as_coulomb_says() {
    let slope = 20f64.to_radians();
    // μ = 0.2 < tan 20° = 0.364: slides down with a = g (sin θ − μ cos θ)
    let (v1, v2, pitch) = block_on_ramp(slope, 0.2);
    let a = (v2 - v1) / 1.0;
    let exact = -G * (slope.sin() - 0.2 * slope.cos());
    assert!((a - exact).abs() < 0.01 * exact.abs(), "sliding: a = {a} m/s², Coulomb {exact}");
    assert!(pitch.abs() < 0.01, "the block tips by {pitch} rad");
    // μ = 0.8 > tan 20°: sticks; the regularised law leaves the creep speed v with
    // μ v/√(v² + v_s²) = tan θ, i.e. v = v_s r/√(1 − r²), r = tan θ / μ
    let (v1, v2, _) = block_on_ramp(slope, 0.8);
    let r = slope.tan() / 0.8;
    let creep = -0.01 * r / (1.0 - r * r).sqrt();
    for v in [v1, v2] {
        assert!((v - creep).abs() < 0.02 * creep.abs(), "sticking: v = {v} m/s, creep {creep}");
    }
}

fn seed003_walker(mech: &Mechanism, legs: Vec<f64>) -> Walker<'_> {
    let omega = 3.7;
    let mut spec = base_spec(
        legs.clone(),
        FrameMotion::Upright,
        Motor::Servo { omega, kp: 2000.0, kd: 20.0, max_torque: 1e4 },
    );
    let m = mech.point_id("M").unwrap();
    let np = &mech.points[m];
    spec.contacts = (0..legs.len())
        .map(|k| ContactPoint {
            name: format!("M{}", k + 1),
            attach: Attach::Link { leg: k, link: np.link },
            local: np.local,
        })
        .collect();
    Walker::new(mech, spec, 0.0).unwrap()
}

#[test]
fn level_walking_drift_weight_balance_and_drive_torque() {
    let mech = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap().build().unwrap();
    let mut w = seed003_walker(&mech, vec![0.0, std::f64::consts::PI]);
    let weight = w.total_mass() * G;
    let mut y = w.initial_state(0.0, 0.0, weight);
    let tol = Tolerance { rtol: 1e-6, atol: 1e-8, max_step: 0.005, min_step: 1e-10 };
    let mut loads = vec![LegLoads::default(); 2];
    let mut rows: Vec<(f64, f64, f64, f64, f64, f64)> = Vec::new();
    let mut torque_mismatch: f64 = 0.0;
    w.simulate(&mut y, 10.0, 0.005, &tol, |w, t, y| {
        w.leg_loads(y, &mut loads);
        let fy: f64 = w.contact_forces.iter().map(|c| c.force.y).sum();
        let tq = loads.iter().map(|l| l.drive_torque).sum::<f64>();
        torque_mismatch = torque_mismatch.max((tq - w.motor_torque()).abs());
        let (e, wk) = (w.energy(), y[y.len() - 1]);
        rows.push((t, y[0], fy, w.closure(), e, wk));
    })
    .unwrap();
    // constraint drift bounded
    let drift = rows.iter().map(|r| r.3).fold(0.0, f64::max);
    assert!(drift < 1e-9, "closure residual {drift:e}");
    // kinetostatics reproduces the motor torque (sum over both legs)
    assert!(
        torque_mismatch < 1e-6 * 1e3,
        "drive torques differ from the motor's by {torque_mismatch}"
    );
    // energy monitor: E − E0 − W stays at the integration error
    let e0 = rows[0].4;
    let wmax = rows.iter().map(|r| r.5.abs()).fold(0.0, f64::max);
    let bal = rows.iter().map(|r| (r.4 - e0 - r.5).abs()).fold(0.0, f64::max);
    assert!(bal < 1e-3 * wmax.max(1.0), "energy balance off by {bal} J (work {wmax} J)");
    // the frame progresses
    let progress = (rows.last().unwrap().1 - rows[0].1).abs();
    assert!(progress > 0.5, "progression {progress} m in 10 s");
    // weight balance over whole crank turns after the first (period 2π/ω)
    let period = std::f64::consts::TAU / 3.7;
    let (t0, t1) = (period, period * (10.0 / period).floor());
    let sel: Vec<f64> = rows.iter().filter(|r| r.0 >= t0 && r.0 < t1).map(|r| r.2).collect();
    let mean = sel.iter().sum::<f64>() / sel.len() as f64;
    assert!(
        (mean - weight).abs() < 0.02 * weight,
        "mean contact force {mean} N vs weight {weight} N"
    );
}

#[test]
fn a_free_frame_on_point_feet_falls_over_with_a_clear_error() {
    let mech = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap().build().unwrap();
    let mut spec = exodyn_linkage::presets::seed003_walk(&mech, 2, 3.7).unwrap();
    spec.frame_motion = FrameMotion::Free;
    let mut w = Walker::new(&mech, spec, 0.0).unwrap();
    let weight = w.total_mass() * G;
    let mut y = w.initial_state(0.0, 0.0, weight / 2.0);
    let tol = Tolerance::default();
    let e = w.simulate(&mut y, 10.0, 0.01, &tol, |_, _, _| {}).unwrap_err().to_string();
    eprintln!("{e}");
    assert!(e.contains("falls"), "{e}");
}

#[test]
fn a_crank_that_cannot_turn_locks_with_a_clear_error() {
    // not Grashof (0.09 + 0.12 > 0.09 + 0.10): the crank cannot turn fully, the dyad opens near
    // crank angle 0
    let half_pi = std::f64::consts::FRAC_PI_2;
    let mech =
        four_bar(0.09, 0.12, 0.09, 0.10, half_pi, Branch::Left, 1.2).unwrap().build().unwrap();
    let spec = base_spec(
        vec![0.0],
        FrameMotion::Fixed,
        Motor::Servo { omega: 3.0, kp: 200.0, kd: 2.0, max_torque: 1e3 },
    );
    let mut w = Walker::new(&mech, spec, half_pi).unwrap();
    let mut y = w.initial_state(0.0, 0.0, 0.0);
    let n = w.n_dof();
    y[n + 3] = 3.0;
    let e =
        w.simulate(&mut y, 5.0, 0.01, &Tolerance::default(), |_, _, _| {}).unwrap_err().to_string();
    eprintln!("{e}");
    assert!(e.contains("locks") || e.contains("stalls"), "{e}");
}

#[test]
fn strapped_human_legs_keep_the_energy_balance_and_the_drive_torque() {
    use exodyn_linkage::walker::{Cuff, HumanLeg, HumanSegment};
    let mech = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap().build().unwrap();
    let q = mech.reference_coords();
    let (f, h, m) =
        (mech.point_id("F").unwrap(), mech.point_id("H").unwrap(), mech.point_id("M").unwrap());
    let (femur, tibia) = (mech.link_id("femur").unwrap(), mech.link_id("tibia").unwrap());
    let seg = |length, mass, com, inertia| HumanSegment { length, mass, com, inertia };
    let leg = HumanLeg {
        hip: mech.point_position(&q, f),
        segments: [
            seg(0.43, 7.5, 0.186, 0.12),
            seg(0.43, 3.49, 0.186, 0.05),
            seg(0.266, 1.09, 0.133, 0.005),
        ],
        thigh_line: (f, h),
        shank_line: (h, m),
        foot_angle: -std::f64::consts::FRAC_PI_2,
        cuffs: vec![
            Cuff { segment: 0, along: 0.26, link: femur, stiffness: 2e4, damping: 200.0 },
            Cuff { segment: 1, along: 0.13, link: tibia, stiffness: 2e4, damping: 200.0 },
        ],
        ankle_stiffness: 50.0,
        ankle_damping: 1.0,
    };
    let mut spec = base_spec(
        vec![0.0, std::f64::consts::PI],
        FrameMotion::Fixed,
        Motor::Servo { omega: 3.7, kp: 2000.0, kd: 20.0, max_torque: 1e4 },
    );
    spec.humans = vec![leg.clone(), leg];
    let mut w = Walker::new(&mech, spec, 0.0).unwrap();
    let mut y = w.initial_state(0.0, 0.0, 0.0);
    let n = w.n_dof();
    assert_eq!(n, 10);
    y[n + 3] = 3.7;
    let tol = Tolerance { rtol: 1e-9, atol: 1e-11, max_step: 0.005, min_step: 1e-12 };
    let mut loads = vec![LegLoads::default(); 2];
    let (mut e0, mut bal, mut wmax, mut cuff_max, mut tq_err) =
        (None, 0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    w.simulate(&mut y, 3.0, 0.01, &tol, |w, _t, y| {
        w.leg_loads(y, &mut loads);
        let e = w.energy();
        let e0 = *e0.get_or_insert(e);
        let work = y[y.len() - 1];
        bal = bal.max((e - e0 - work).abs());
        wmax = wmax.max(work.abs());
        cuff_max = cuff_max.max(w.cuff_forces.iter().map(|c| c.force.norm()).fold(0.0, f64::max));
        let tq: f64 = loads.iter().map(|l| l.drive_torque).sum();
        tq_err = tq_err.max((tq - w.motor_torque()).abs());
    })
    .unwrap();
    assert!(cuff_max > 10.0, "the cuffs carry the human legs: {cuff_max} N");
    assert!(bal < 1e-5 * wmax.max(1.0), "E − E0 − W = {bal} J (work {wmax} J)");
    assert!(tq_err < 1e-6, "drive torques differ from the motor's by {tq_err} N m");
}
