//! Why the phase model's single-support stance-leg torques differ from the measured-GRF inverse
//! dynamics (issue 13, docs/validation.md "Seed 000's study on gait trials").
//!
//! In single support the stance foot is flat (3 constraint rows, 6 torques, 9 DOFs): the three
//! unactuated base equations fix the contact wrench, so the top-down torques are those of the
//! bottom-up (measured-GRF) inverse dynamics with the foot's ground reaction corrected by the
//! bottom-up base residual `r = (F_x, F_y, M_hip)` (the generalized forces `tau[0..3]` the
//! planar base would need). Moving that wrench from the base to the foot changes each stance
//! joint J's torque by `−(M_hip + ((H − J) × F)_z)` and leaves the swing leg alone. The test
//! checks this identity frame by frame and then maps OpenSim's own residuals (its subject-
//! specific 3-D model's `pelvis_tx_force`, `pelvis_ty_force`, `pelvis_tilt_moment` in
//! `inverse_dynamics.sto`) through the same lever arms: the gap any top-down model of this
//! trial has, whatever its segment parameters, as long as the kinematics and the plates are
//! those of the files.

use exodyn_device::exo::study::{EventSource, StudyOptions};
use exodyn_device::exo::*;
use exodyn_dynamics::{Workspace, fk_positions};

/// The stance joints' positions (hip, knee, ankle) of side `k` at `q`.
fn joints(solver: &PhaseSolver, ws: &mut Workspace, q: &[f64], k: usize) -> [[f64; 2]; 3] {
    fk_positions(&solver.model, ws, q).unwrap();
    let side = if k == 0 { "r" } else { "l" };
    ["thigh", "shank", "foot"].map(|s| {
        let id = solver.model.segment_id(&format!("{s}_{side}")).unwrap().0;
        let p = ws.pose_world()[id].trans;
        [p.x, p.y]
    })
}

/// The torque change of the stance joints when the base wrench `(f, m_hip)` moves to the foot.
fn moved(j: &[[f64; 2]; 3], f: [f64; 2], m_hip: f64) -> [f64; 3] {
    let h = j[0];
    std::array::from_fn(|i| {
        let d = [h[0] - j[i][0], h[1] - j[i][1]];
        -(m_hip + d[0] * f[1] - d[1] * f[0])
    })
}

/// Gap (model − measured-GRF ID), OpenSim's floor [N m/kg] and the identity's worst relative
/// error over the single-support frames of gait2354, with or without the driven torso.
fn gap_and_floor(dir: &std::path::Path, driven_torso: bool) -> ([f64; 3], [f64; 3], f64) {
    let ik = exodyn_mocap::read_sto(&dir.join("OutputReference/subject01_walk1_ik.mot")).unwrap();
    let grf_t = exodyn_mocap::read_sto(&dir.join("subject01_walk1_grf.mot")).unwrap();
    let id = exodyn_mocap::read_sto(
        &dir.join("OutputReference/ResultsInverseDynamics/inverse_dynamics.sto"),
    )
    .unwrap();
    let grf = GroundReactions::from_table(&grf_t, "grf.mot").unwrap();
    let mass = 72.6;
    let mut opts = StudyOptions { mass_kg: mass, height_m: 1.8034, ..Default::default() };
    opts.states.opensim_kinematics = true;
    opts.states.driven_torso = driven_torso;
    let ev = EventSource::Plates { grf: grf.clone(), threshold: 20.0, source: "grf.mot".into() };
    let r = run_study(&ik, "ik.mot", &ev, None, &opts).unwrap();
    let mut solver = PhaseSolver::new(&r.params).unwrap();
    let mut ws = Workspace::new(&solver.model);
    let mut fext = Vec::new();
    let col = |n: &str| id.column_by_name(n).unwrap();
    let (otx, oty, otilt) =
        (col("pelvis_tx_force"), col("pelvis_ty_force"), col("pelvis_tilt_moment"));
    // the hip centre in the pelvis frame of the scaled subject01_simbody.osim (hip_r)
    let o = [-0.0724376, -0.0677245];
    let (mut worst, mut n, mut n_inner, mut inner) = (0.0f64, 0usize, 0usize, [0.0; 3]);
    let (mut gap, mut floor, mut ours_r, mut osim_r) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    for f in 0..r.states.n_frames() {
        let k = match r.phases[f] {
            Phase::SingleSupport(Side::Right) => 0,
            Phase::SingleSupport(Side::Left) => 1,
            _ => continue,
        };
        let t = r.states.times[f];
        let state = r.states.frame(f);
        solver.set_lumbar(r.states.lumbar(f));
        let (bu, _) = solver.measured_id(state, t, &grf, &mut fext).unwrap();
        // the identity holds for the stance foot's reaction alone: the plates' sub-threshold
        // load on the swing foot (the frames next to a contact) is not in the phase model
        let mut sample = [[0.0; 5]; 2];
        sample[k] = grf.at(if k == 0 { Side::Right } else { Side::Left }, t);
        let single = GroundReactions { times: vec![t], samples: vec![sample] };
        let (bu1, res) = solver.measured_id(state, t, &single, &mut fext).unwrap();
        let j = joints(&solver, &mut ws, state.0, k);
        let d = moved(&j, [res[0], res[1]], res[2]);
        for i in 0..3 {
            let td = r.human_torques[f][3 * k + i];
            let predicted = bu1[3 * k + i] + d[i];
            worst = worst.max((td - predicted).abs() / td.abs().max(1.0));
            gap[i] += (td - bu[3 * k + i]).powi(2);
            if f >= 5 && f + 5 < r.states.n_frames() {
                inner[i] += (td - bu[3 * k + i]).powi(2);
            }
        }
        // OpenSim's residual at its pelvis origin O, moved to the hip H: M_H = M_O + (O − H) × F
        let row = id.time.iter().position(|&x| (x - t).abs() < 1e-3).unwrap();
        let (s, c) = state.0[2].sin_cos();
        let oh = [-(c * o[0] - s * o[1]), -(s * o[0] + c * o[1])];
        let fo = [otx[row], oty[row]];
        let m_h = otilt[row] + oh[0] * fo[1] - oh[1] * fo[0];
        let d = moved(&j, fo, m_h);
        for i in 0..3 {
            floor[i] += d[i].powi(2);
        }
        for (i, (a, b)) in [res[0], res[1], res[2]].iter().zip([fo[0], fo[1], m_h]).enumerate() {
            ours_r[i] += a * a;
            osim_r[i] += b * b;
        }
        n += 1;
        if f >= 5 && f + 5 < r.states.n_frames() {
            n_inner += 1;
        }
    }
    let inner = inner.map(|v| (v / n_inner as f64).sqrt() / mass);
    eprintln!(
        "without the first and last 5 frames (filter end effects), {n_inner} frames: hip {:.3} knee {:.3} ankle {:.3} N m/kg",
        inner[0], inner[1], inner[2]
    );
    let rms = |x: [f64; 3], m: f64| x.map(|v| (v / n as f64).sqrt() / m);
    let (gap, floor) = (rms(gap, mass), rms(floor, mass));
    eprintln!(
        "driven torso {driven_torso}: single support, {n} frames; identity worst relative error {worst:.2e}"
    );
    eprintln!(
        "model − measured-GRF ID, stance leg [N m/kg]: hip {:.3} knee {:.3} ankle {:.3}",
        gap[0], gap[1], gap[2]
    );
    eprintln!(
        "OpenSim's own residual moved to the stance foot [N m/kg]: hip {:.3} knee {:.3} ankle {:.3}",
        floor[0], floor[1], floor[2]
    );
    let (a, b) = (rms(ours_r, 1.0), rms(osim_r, 1.0));
    eprintln!(
        "base residual RMS (F_x [N], F_y [N], M_hip [N m]): this model {:.1} {:.1} {:.1}; OpenSim's 3-D model {:.1} {:.1} {:.1}",
        a[0], a[1], a[2], b[0], b[1], b[2]
    );
    assert!(n > 40, "{n} single-support frames");
    (gap, floor, worst)
}

#[test]
fn single_support_gap_is_the_base_residual_and_opensims_own_residual_sets_a_floor() {
    let Some(dir) = exodyn_testdata::require("opensim-gait2354") else { return };
    let (gap, floor, worst) = gap_and_floor(&dir, false);
    // the gap is exactly the moved residual
    assert!(worst < 1e-9, "identity: {worst:e}");
    // OpenSim's own residual alone exceeds 0.15 N m/kg at every stance joint
    assert!(floor.iter().all(|x| *x > 0.15), "{floor:?}");
    // Table 2's rigid HAT: the gap is twice the floor
    assert!(gap.iter().zip(&floor).all(|(g, f)| g > f), "{gap:?} vs {floor:?}");
    // the kinematically driven torso brings it down to the floor (within 0.03 N m/kg)
    let (gt, ft, wt) = gap_and_floor(&dir, true);
    assert!(wt < 1e-9, "identity with the torso: {wt:e}");
    assert!(ft == floor, "the floor does not depend on the model");
    assert!(gt.iter().zip(&floor).all(|(g, f)| (g - f).abs() < 0.03), "{gt:?} vs {floor:?}");
}

/// subject01_simbody.osim (OpenSim's scaled gait2354 of this trial), sagittal: mass [kg],
/// centre of mass [m] and I_zz about it [kg m²] of each body, joint locations [m].
mod subject01 {
    pub const PELVIS: (f64, [f64; 2], f64) = (11.3751712907406, [-0.0724376, 0.0], 0.0559245);
    pub const TORSO: (f64, [f64; 2], f64) = (33.0684545650479, [-0.0323916, 0.34551], 1.38256);
    pub const FEMUR: (f64, f64, f64) = (8.98403823076288, -0.195031, 0.136382);
    pub const TIBIA: (f64, f64, f64) = (3.58100089669871, -0.184557, 0.0493565);
    /// talus + calcn + toes: mass, centre of mass from the ankle (talus origin), I_zz about it
    /// (calcn at subtalar (−0.05433, −0.04673), its COM (0.10271, 0.03081); toes at mtp
    /// (0.18364, −0.00205) of calcn, COM (0.03554, 0.00616); parallel-axis sums by hand).
    pub const FOOT: (f64, [f64; 2], f64) = (1.51315, [0.0614, -0.0186], 0.0080);
    pub const HIP: [f64; 2] = [-0.0724376, -0.0677245];
    pub const BACK: [f64; 2] = [-0.103175, 0.083503];
    /// femur (knee translation at small flexion, 0.396 × 1.14724) and tibia (ankle) lengths.
    pub const LENGTHS: [f64; 2] = [0.4543, 0.425065];
}

/// Which groups of the Table 2 model take the subject's values.
#[derive(Clone, Copy)]
struct Swap {
    hat: bool,
    thigh: bool,
    shank: bool,
    foot: bool,
    lengths: bool,
    /// The torso as its own body driven by the filtered lumbar_extension (the HAT is then the
    /// pelvis alone and the torso's wrench is added to the base residual).
    torso: bool,
}

/// The model with the chosen groups of subject01, the torso at lumbar extension `lumbar` [rad].
fn subject_params(base: &ExoParameters, w: Swap, lumbar: f64) -> ExoParameters {
    use subject01::*;
    let mut p = base.clone();
    if w.lengths {
        p.l_gt *= LENGTHS[0] / p.l_t;
        p.l_gs *= LENGTHS[1] / p.l_s;
        p.l_t = LENGTHS[0];
        p.l_s = LENGTHS[1];
    }
    if w.torso {
        p.human[3] = SegmentInertia { mass: PELVIS.0, inertia: PELVIS.2 };
        p.hat_com_x = PELVIS.1[0] - HIP[0];
        p.l_gh = PELVIS.1[1] - HIP[1];
    } else if w.hat {
        let (mp, mt) = (PELVIS.0, TORSO.0);
        let cp = [PELVIS.1[0] - HIP[0], PELVIS.1[1] - HIP[1]];
        let (s, c) = lumbar.sin_cos();
        let (tx, ty) = (TORSO.1[0], TORSO.1[1]);
        let ct = [BACK[0] - HIP[0] + c * tx - s * ty, BACK[1] - HIP[1] + s * tx + c * ty];
        let m = mp + mt;
        let g = [(mp * cp[0] + mt * ct[0]) / m, (mp * cp[1] + mt * ct[1]) / m];
        let d2 = |a: [f64; 2]| (a[0] - g[0]).powi(2) + (a[1] - g[1]).powi(2);
        p.human[3] =
            SegmentInertia { mass: m, inertia: PELVIS.2 + TORSO.2 + mp * d2(cp) + mt * d2(ct) };
        p.hat_com_x = g[0];
        p.l_gh = g[1];
    }
    if w.thigh {
        p.human[2] = SegmentInertia { mass: FEMUR.0, inertia: FEMUR.2 };
        p.l_gt = p.l_t + FEMUR.1;
    }
    if w.shank {
        p.human[1] = SegmentInertia { mass: TIBIA.0, inertia: TIBIA.2 };
        p.l_gs = p.l_s + TIBIA.1;
    }
    if w.foot {
        p.human[0] = SegmentInertia { mass: FOOT.0, inertia: FOOT.2 };
        p.foot[2] = exodyn_model::Vec3::new(FOOT.1[0], FOOT.1[1], 0.0);
    }
    p
}

/// Per single-support frame: the bottom-up base residual of a model under the stance foot's
/// reaction alone, and its gravity-only part (q, no motion, no reaction).
fn residuals(
    p: &ExoParameters,
    r: &exodyn_device::exo::StudyResult,
    ik: &exodyn_mocap::Table,
    grf: &GroundReactions,
    w: Swap,
    per_frame_lumbar: bool,
) -> Vec<(usize, [f64; 3], [f64; 3])> {
    let lumbar = ik.column_by_name("lumbar_extension").unwrap();
    let deg = if ik.in_degrees { std::f64::consts::PI / 180.0 } else { 1.0 };
    let mean = lumbar.iter().sum::<f64>() / lumbar.len() as f64 * deg;
    let lk = exodyn_signal::opensim_id_kinematics(
        &ik.time,
        &lumbar.iter().map(|x| x * deg).collect::<Vec<_>>(),
        Some(6.0),
        ik.time[0],
        ik.time[ik.time.len() - 1],
    )
    .unwrap();
    let mut out = Vec::new();
    let mut fext = Vec::new();
    let zeros = [0.0; 9];
    let none = GroundReactions::default();
    for f in 0..r.states.n_frames() {
        let k = match r.phases[f] {
            Phase::SingleSupport(Side::Right) => 0,
            Phase::SingleSupport(Side::Left) => 1,
            _ => continue,
        };
        let t = r.states.times[f];
        let row = ik.time.iter().position(|&x| (x - t).abs() < 1e-6).unwrap();
        let l = if per_frame_lumbar { lumbar[row] * deg } else { mean };
        let mut solver = PhaseSolver::new(&subject_params(p, w, l)).unwrap();
        let mut sample = [[0.0; 5]; 2];
        sample[k] = grf.at(if k == 0 { Side::Right } else { Side::Left }, t);
        let single = GroundReactions { times: vec![t], samples: vec![sample] };
        let state = r.states.frame(f);
        let (_, res) = solver.measured_id(state, t, &single, &mut fext).unwrap();
        let (_, mut grav) =
            solver.measured_id((state.0, &zeros, &zeros), t, &none, &mut fext).unwrap();
        let mut res = res;
        if w.torso {
            // c_t = p + R(θ) b + R(θ + λ) c: its acceleration, and the torso's wrench about H
            use subject01::*;
            let i = lk.times.iter().position(|&x| (x - t).abs() < 1e-6).unwrap();
            let (q, v, a) = state;
            let (th, thd, thdd) = (q[2], v[2], a[2]);
            let (l, ld, ldd) = (lk.q[i], lk.qd[i], lk.qdd[i]);
            let rot = |ang: f64, x: [f64; 2]| {
                let (s, c) = ang.sin_cos();
                [c * x[0] - s * x[1], s * x[0] + c * x[1]]
            };
            let u = rot(th, [BACK[0] - HIP[0], BACK[1] - HIP[1]]);
            let wv = rot(th + l, TORSO.1);
            let (om, al) = (thd + ld, thdd + ldd);
            let acc = [
                a[0] - thdd * u[1] - thd * thd * u[0] - al * wv[1] - om * om * wv[0],
                a[1] + thdd * u[0] - thd * thd * u[1] + al * wv[0] - om * om * wv[1],
            ];
            let (m, g) = (TORSO.0, p.g);
            let r_ct = [u[0] + wv[0], u[1] + wv[1]];
            let wrench = |ax: f64, ay: f64, alpha: f64| {
                let f = [m * ax, m * (ay + g)];
                [f[0], f[1], r_ct[0] * f[1] - r_ct[1] * f[0] + TORSO.2 * alpha]
            };
            let full = wrench(acc[0], acc[1], al);
            let static_ = wrench(0.0, 0.0, 0.0);
            for k in 0..3 {
                res[k] += full[k];
                grav[k] += static_[k];
            }
        }
        out.push((f, res, grav));
    }
    out
}

/// Table 2 scaled against the subject's own segment parameters, group by group: how much of
/// the single-support gap is the model's body and how much is left (OpenSim's residual).
#[test]
fn subject_segment_parameters_shrink_the_gap_towards_opensims_residual() {
    let Some(dir) = exodyn_testdata::require("opensim-gait2354") else { return };
    let ik = exodyn_mocap::read_sto(&dir.join("OutputReference/subject01_walk1_ik.mot")).unwrap();
    let grf_t = exodyn_mocap::read_sto(&dir.join("subject01_walk1_grf.mot")).unwrap();
    let grf = GroundReactions::from_table(&grf_t, "grf.mot").unwrap();
    let mass = 72.6;
    let mut opts = StudyOptions { mass_kg: mass, height_m: 1.8034, ..Default::default() };
    opts.states.opensim_kinematics = true;
    opts.states.hip_offset = subject01::HIP;
    let ev = EventSource::Plates { grf: grf.clone(), threshold: 20.0, source: "grf.mot".into() };
    let r = run_study(&ik, "ik.mot", &ev, None, &opts).unwrap();
    let base = r.params.clone();
    let solver = PhaseSolver::new(&base).unwrap();
    let mut ws = Workspace::new(&solver.model);
    let gap_of = |res: &[(usize, [f64; 3], [f64; 3])], ws: &mut Workspace, part: usize| {
        let mut s = [0.0; 3];
        for (f, rr, gg) in res {
            let k = if r.phases[*f] == Phase::SingleSupport(Side::Right) { 0 } else { 1 };
            let j = joints(&solver, ws, r.states.frame(*f).0, k);
            let x = match part {
                0 => *rr,
                1 => *gg,
                _ => [rr[0] - gg[0], rr[1] - gg[1], rr[2] - gg[2]],
            };
            let d = moved(&j, [x[0], x[1]], x[2]);
            for i in 0..3 {
                s[i] += d[i] * d[i];
            }
        }
        s.map(|v| (v / res.len() as f64).sqrt() / mass)
    };
    let no =
        Swap { hat: false, thigh: false, shank: false, foot: false, lengths: false, torso: false };
    let steps = [
        ("Table 2 scaled (as exodyn exo)", no, false),
        (
            "+ subject HAT (pelvis + torso at the mean lumbar angle)",
            Swap { hat: true, ..no },
            false,
        ),
        ("+ torso at each frame's lumbar angle", Swap { hat: true, ..no }, true),
        ("+ torso driven by lumbar_extension (its own motion)", Swap { torso: true, ..no }, true),
        ("+ subject thighs", Swap { torso: true, thigh: true, ..no }, true),
        ("+ subject shanks", Swap { torso: true, thigh: true, shank: true, ..no }, true),
        ("+ subject feet", Swap { torso: true, thigh: true, shank: true, foot: true, ..no }, true),
        (
            "+ subject segment lengths",
            Swap { torso: true, thigh: true, shank: true, foot: true, lengths: true, ..no },
            true,
        ),
    ];
    let mut gaps = Vec::new();
    for (name, w, per) in steps {
        let res = residuals(&base, &r, &ik, &grf, w, per);
        let g = gap_of(&res, &mut ws, 0);
        eprintln!("{name:<58} gap hip {:.3} knee {:.3} ankle {:.3} N m/kg", g[0], g[1], g[2]);
        gaps.push(g);
    }
    // the change from Table 2 to the subject, split into its gravity and motion terms
    let a = residuals(&base, &r, &ik, &grf, no, false);
    let b = residuals(&base, &r, &ik, &grf, steps[steps.len() - 1].1, true);
    let diff: Vec<_> = a
        .iter()
        .zip(&b)
        .map(|(x, y)| {
            (
                x.0,
                std::array::from_fn(|i| x.1[i] - y.1[i]),
                std::array::from_fn(|i| x.2[i] - y.2[i]),
            )
        })
        .collect();
    for (part, name) in [(1, "gravity"), (2, "motion (inertial)")] {
        let g = gap_of(&diff, &mut ws, part);
        eprintln!(
            "Table 2 − subject, {name:<18} hip {:.3} knee {:.3} ankle {:.3} N m/kg",
            g[0], g[1], g[2]
        );
    }
    let (first, last) = (gaps[0], gaps[gaps.len() - 1]);
    assert!(last.iter().zip(&first).all(|(l, f)| l < f), "{first:?} -> {last:?}");
}

/// The driven torso's load equals what the engine computes for the torso as a real segment:
/// the base rows of the RNEA of a 10-DOF model (the 9-DOF model plus the torso on a revolute
/// `lumbar` joint) minus those of the 9-DOF model, at random states.
#[test]
fn driven_torso_load_is_the_base_rows_of_a_model_with_the_torso_as_a_segment() {
    use exodyn_model::{JointKind, JointSpec, Mat3, Pose, Vec3};
    let p = ExoParameters::scaled(72.6, 1.8034).with_driven_torso(1.8034);
    let t = p.torso.unwrap();
    let nine = p.spec().compile().unwrap();
    let mut spec = p.spec();
    spec.segment(
        "torso",
        Some("hat"),
        JointSpec::new("lumbar_extension", JointKind::revolute_z())
            .at(Pose::from_translation(Vec3::new(t.joint[0], t.joint[1], 0.0))),
        t.mass,
        Vec3::new(t.com[0], t.com[1], 0.0),
        Mat3::from_diagonal(&Vec3::new(t.inertia, 0.1 * t.inertia, t.inertia)),
    );
    let ten = spec.compile().unwrap();
    assert_eq!(ten.nv(), 10);
    let (mut w9, mut w10) = (Workspace::new(&nine), Workspace::new(&ten));
    let mut seed = 7u64;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let mut worst = 0.0f64;
    for _ in 0..20 {
        let q: Vec<f64> = (0..10).map(|_| rnd()).collect();
        let v: Vec<f64> = (0..10).map(|_| 3.0 * rnd()).collect();
        let a: Vec<f64> = (0..10).map(|_| 10.0 * rnd()).collect();
        let b9 = exodyn_dynamics::rnea(&nine, &mut w9, &q[..9], &v[..9], &a[..9], None)
            .unwrap()
            .to_vec();
        let b10 = exodyn_dynamics::rnea(&ten, &mut w10, &q, &v, &a, None).unwrap().to_vec();
        let load = p.torso_load([q[2], v[2], a[2]], [a[0], a[1]], [q[9], v[9], a[9]]);
        for k in 0..3 {
            worst = worst.max((b10[k] - b9[k] - load[k]).abs() / load[k].abs().max(1.0));
        }
        // the legs' rows do not see the torso
        for k in 3..9 {
            worst = worst.max((b10[k] - b9[k]).abs());
        }
    }
    assert!(worst < 1e-9, "{worst:e}");
    // and the total mass keeps the HAT's
    let plain = ExoParameters::scaled(72.6, 1.8034);
    assert!((p.total_mass() - plain.total_mass()).abs() < 1e-12);
}

/// One of Winter's Appendix A tables: the numeric rows (frame in column 1), `skip` header lines.
fn winter_rows(dir: &std::path::Path, name: &str, skip: usize) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(dir.join(name)).unwrap();
    text.lines()
        .skip(skip)
        .map(|l| l.split(',').map(|x| x.trim().parse::<f64>().unwrap_or(f64::NAN)).collect())
        .filter(|f: &Vec<f64>| f.len() > 3 && f[1].is_finite())
        .collect()
}

/// Winter's stride, top-down against bottom-up with his own data: the base residual of his
/// segments (Dempster's masses and radii of gyration as in his Table 4.1, the centres of mass,
/// their accelerations and the angular accelerations of A.3; the left leg the right one half a
/// stride away, moved by the hip's displacement, as `exo::winter` builds it) and the A.5
/// reactions, moved to the right stance leg's markers in right single support. That is the gap
/// any top-down model of this stride has; the 7-segment model's is of the same size.
#[test]
fn winter_stride_top_down_gap_is_in_the_data() {
    let Some(dir) = exodyn_testdata::require("winter/csv") else { return };
    let a2 = winter_rows(&dir, "A2.Filtered_Marker_Kinematics.csv", 4);
    let a3 = winter_rows(&dir, "A3.Linear_AngularKinematics.csv", 4);
    let a5 = winter_rows(&dir, "A5.ReactionForces_Moments.csv", 5);
    let n = a2.len().min(a3.len()).min(a5.len());
    let col = |r: &Vec<Vec<f64>>, c: usize| -> Vec<f64> {
        r[..n].iter().map(|x| x.get(c).copied().unwrap_or(f64::NAN)).collect()
    };
    let zero_nan = |v: Vec<f64>| -> Vec<f64> {
        v.into_iter().map(|x| if x.is_finite() { x } else { 0.0 }).collect()
    };
    let t = col(&a3, 2);
    let (mass, g) = (56.7, 9.81);
    // Winter Table 4.1: mass fraction, radius of gyration about the COM / segment length
    let segs = [
        ("foot", 3, 0.0145, 0.475),
        ("leg", 13, 0.0465, 0.302),
        ("thigh", 23, 0.100, 0.323),
        ("hat", 33, 0.678, 0.496),
    ];
    let (hx, hy, hax, hay) = (col(&a2, 10), col(&a2, 13), col(&a2, 12), col(&a2, 15));
    let (kx, ky, ax_, ay_) = (col(&a2, 17), col(&a2, 20), col(&a2, 31), col(&a2, 34));
    let (rbx, rby) = (col(&a2, 3), col(&a2, 6));
    let mean_len = |x0: &[f64], y0: &[f64], x1: &[f64], y1: &[f64]| {
        (0..n).map(|i| ((x0[i] - x1[i]).powi(2) + (y0[i] - y1[i]).powi(2)).sqrt()).sum::<f64>()
            / n as f64
    };
    // segment lengths: thigh GT–knee, leg knee–ankle (A.2); foot 0.2 m; HAT GT to the rib-cage
    // marker taken as 0.8 of GT–shoulder (the inertia of the HAT is the least certain term)
    let lengths = [
        0.2,
        mean_len(&kx, &ky, &ax_, &ay_),
        mean_len(&hx, &hy, &kx, &ky),
        mean_len(&hx, &hy, &rbx, &rby) / 0.8,
    ];
    let period = t[96] - t[27];
    let half = 0.5 * period;
    let lerp = |x: &[f64], at: f64| {
        let i = t.partition_point(|&v| v <= at).clamp(1, n - 1);
        let w = (at - t[i - 1]) / (t[i] - t[i - 1]);
        x[i - 1] + w * (x[i] - x[i - 1])
    };
    let sh =
        |x: &[f64], i: usize| lerp(x, if t[i] - half >= t[0] { t[i] - half } else { t[i] + half });
    let (rx, ry, cop) = (zero_nan(col(&a5, 3)), zero_nan(col(&a5, 4)), zero_nan(col(&a5, 7)));
    let mut sums = [0.0f64; 3];
    let mut frames = 0;
    for i in 0..n {
        // right single support: the right foot loaded, the left (shifted) not, within the stride
        if !(ry[i] > 20.0 && sh(&ry, i) <= 20.0 && t[i] < t[96]) {
            continue;
        }
        let h = [hx[i], hy[i]];
        let dh = [hx[i] - sh(&hx, i), hy[i] - sh(&hy, i)];
        let dha = [hax[i] - sh(&hax, i), hay[i] - sh(&hay, i)];
        let (mut f, mut m) = ([0.0; 2], 0.0);
        let mut add = |c: [f64; 2], a: [f64; 2], alpha: f64, ms: f64, inertia: f64| {
            let fi = [ms * a[0], ms * (a[1] + g)];
            f[0] += fi[0];
            f[1] += fi[1];
            m += (c[0] - h[0]) * fi[1] - (c[1] - h[1]) * fi[0] + inertia * alpha;
        };
        for (k, (_, b, frac, rg)) in segs.iter().enumerate() {
            let ms = frac * mass;
            let inertia = ms * (rg * lengths[k]).powi(2);
            let c0 = col(&a3, b + 3);
            let c1 = col(&a3, b + 6);
            let (a0, a1, al) = (col(&a3, b + 5), col(&a3, b + 8), col(&a3, b + 2));
            add([c0[i], c1[i]], [a0[i], a1[i]], al[i], ms, inertia);
            if *b != 33 {
                add(
                    [sh(&c0, i) + dh[0], sh(&c1, i) + dh[1]],
                    [sh(&a0, i) + dha[0], sh(&a1, i) + dha[1]],
                    sh(&al, i),
                    ms,
                    inertia,
                );
            }
        }
        // the measured reaction (right foot; the left one is zero here) at its centre of pressure
        f[0] -= rx[i];
        f[1] -= ry[i];
        m -= (cop[i] - h[0]) * ry[i] - (0.0 - h[1]) * rx[i];
        for (j, p) in [[hx[i], hy[i]], [kx[i], ky[i]], [ax_[i], ay_[i]]].iter().enumerate() {
            let d = [h[0] - p[0], h[1] - p[1]];
            sums[j] += (m + d[0] * f[1] - d[1] * f[0]).powi(2);
        }
        frames += 1;
    }
    let floor = sums.map(|s| (s / frames as f64).sqrt() / mass);
    eprintln!(
        "Winter, right single support ({frames} frames): his data's own top-down gap hip {:.3} knee {:.3} ankle {:.3} N m/kg",
        floor[0], floor[1], floor[2]
    );
    // the 7-segment model's gap on the same frames (the right leg: Winter's measured one)
    let w = exodyn_device::exo::winter::winter_stride(&dir).unwrap();
    let ev = EventSource::Plates { grf: w.grf.clone(), threshold: 20.0, source: "winter".into() };
    let mut opts = StudyOptions {
        mass_kg: mass,
        height_m: 1.73,
        segment_lengths: Some(w.lengths),
        ..Default::default()
    };
    opts.states.hip_offset = [0.0, 0.0];
    let r = run_study(&w.table, "winter", &ev, None, &opts).unwrap();
    let model: Vec<f64> = ["hip_flexion_r", "knee_angle_r", "ankle_angle_r"]
        .iter()
        .map(|j| {
            r.rmse_measured
                .iter()
                .find(|x| x.phase == "single_support_r" && x.joint == *j)
                .unwrap()
                .rmse
        })
        .collect();
    eprintln!(
        "Winter, right single support: the model's gap hip {:.3} knee {:.3} ankle {:.3} N m/kg",
        model[0], model[1], model[2]
    );
    assert!(frames > 20, "{frames}");
    // the data's own gap is far above 0.15 at every joint and within 0.15 of the model's
    assert!(floor.iter().all(|x| *x > 0.4), "{floor:?}");
    assert!(floor.iter().zip(&model).all(|(f, m)| (f - m).abs() < 0.15), "{floor:?} vs {model:?}");
}
