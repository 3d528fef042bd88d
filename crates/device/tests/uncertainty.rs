//! Eq. 8 sensitivities against finite differences of RNEA on perturbed models, exactness of
//! the band (τ is linear in the parameters), and the correction factors' definition.

use exodyn_device::uncertainty::{sensitivities, uncertainty_bands};
use exodyn_dynamics::{Workspace, inertial_parameters, regressor, rnea};
use exodyn_model::{Model, ModelSpec, SegmentId, samples};

fn state(model: &Model, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = model.nv();
    let q = (0..n).map(|i| 0.2 + 0.3 * (2.0 * t + i as f64).sin()).collect();
    let v = (0..n).map(|i| 0.6 * (2.0 * t + i as f64).cos()).collect();
    let a = (0..n).map(|i| -1.2 * (2.0 * t + i as f64).sin() + 0.1 * i as f64).collect();
    (q, v, a)
}

fn tau(spec: &ModelSpec, s: &(Vec<f64>, Vec<f64>, Vec<f64>)) -> Vec<f64> {
    let m = spec.compile().unwrap();
    let mut ws = Workspace::new(&m);
    rnea(&m, &mut ws, &s.0, &s.1, &s.2, None).unwrap().to_vec()
}

fn all_segments(m: &Model) -> Vec<SegmentId> {
    (0..m.n_segments()).map(SegmentId).collect()
}

#[test]
fn sensitivities_equal_finite_differences_of_rnea() {
    for name in ["seven_segment", "lower_body_3d", "double_pendulum"] {
        let spec = samples::spec_by_name(name).unwrap();
        let model = spec.compile().unwrap();
        let nv = model.nv();
        let segs = all_segments(&model);
        let st = if name == "lower_body_3d" {
            // quaternion coordinates need a valid configuration: neutral q
            let (_, v, a) = state(&model, 0.3);
            (model.neutral_q(), v, a)
        } else {
            state(&model, 0.3)
        };
        let mut ws = Workspace::new(&model);
        let mut dm = vec![0.0; segs.len() * nv];
        let mut di = vec![0.0; segs.len() * nv];
        sensitivities(&model, &mut ws, (&st.0, &st.1, &st.2), &segs, &mut dm, &mut di).unwrap();
        for (s, seg) in segs.iter().enumerate() {
            let sname = &model.segments()[seg.index()].name;
            let k = spec.segments.iter().position(|x| &x.name == sname).unwrap();
            let h = 1e-4;
            let fd = |f: &dyn Fn(&mut ModelSpec, f64)| -> Vec<f64> {
                let (mut up, mut dn) = (spec.clone(), spec.clone());
                f(&mut up, h);
                f(&mut dn, -h);
                let (tu, td) = (tau(&up, &st), tau(&dn, &st));
                tu.iter().zip(&td).map(|(a, b)| (a - b) / (2.0 * h)).collect()
            };
            let fm = fd(&|sp: &mut ModelSpec, d| sp.segments[k].mass += d);
            let fi = fd(&|sp: &mut ModelSpec, d| sp.segments[k].inertia *= 1.0 + d);
            for j in 0..nv {
                let (a, b) = (dm[s * nv + j], fm[j]);
                assert!(
                    (a - b).abs() < 1e-6 * (1.0 + b.abs()),
                    "{name} {sname} dof {j} mass: {a} vs {b}"
                );
                let (a, b) = (di[s * nv + j], fi[j]);
                assert!(
                    (a - b).abs() < 1e-6 * (1.0 + b.abs()),
                    "{name} {sname} dof {j} inertia: {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn band_is_exact_because_torque_is_linear_in_the_parameters() {
    // a 90 % change of one segment's mass (and separately its inertia) moves τ by exactly
    // 0.9 m ∂τ/∂m (resp. 0.9 ∂τ/∂s): no second-order term exists
    let spec = samples::spec_by_name("seven_segment").unwrap();
    let model = spec.compile().unwrap();
    let nv = model.nv();
    let st = state(&model, 1.1);
    let segs = all_segments(&model);
    let mut ws = Workspace::new(&model);
    let mut dm = vec![0.0; segs.len() * nv];
    let mut di = vec![0.0; segs.len() * nv];
    sensitivities(&model, &mut ws, (&st.0, &st.1, &st.2), &segs, &mut dm, &mut di).unwrap();
    let t0 = tau(&spec, &st);
    for (s, seg) in segs.iter().enumerate() {
        let sname = &model.segments()[seg.index()].name;
        let k = spec.segments.iter().position(|x| &x.name == sname).unwrap();
        let m = spec.segments[k].mass;
        let mut up = spec.clone();
        up.segments[k].mass *= 1.9;
        let mut ui = spec.clone();
        ui.segments[k].inertia *= 1.9;
        let (tm, ti) = (tau(&up, &st), tau(&ui, &st));
        for j in 0..nv {
            let pred_m = t0[j] + 0.9 * m * dm[s * nv + j];
            let pred_i = t0[j] + 0.9 * di[s * nv + j];
            assert!((tm[j] - pred_m).abs() < 1e-9 * (1.0 + tm[j].abs()), "{sname} {j}");
            assert!((ti[j] - pred_i).abs() < 1e-9 * (1.0 + ti[j].abs()), "{sname} {j}");
        }
    }
}

#[test]
fn regressor_times_parameters_is_rnea() {
    // the identity the whole method rests on
    let model = samples::seven_segment();
    let st = state(&model, 0.7);
    let mut ws = Workspace::new(&model);
    let t = rnea(&model, &mut ws, &st.0, &st.1, &st.2, None).unwrap().to_vec();
    let mut pi = vec![0.0; 10 * model.n_segments()];
    assert!(inertial_parameters(&model, &mut pi));
    let y = regressor(&model, &mut ws, &st.0, &st.1, &st.2).unwrap();
    for (k, tk) in t.iter().enumerate() {
        let yp: f64 = (0..pi.len()).map(|c| y[(k, c)] * pi[c]).sum();
        assert!((yp - tk).abs() < 1e-9 * (1.0 + tk.abs()));
    }
}

#[test]
fn bands_follow_eq8_and_correction_factors_bound_the_band() {
    let model = samples::seven_segment_swing();
    let (nq, nv) = (model.nq(), model.nv());
    let frames = 25;
    let (mut q, mut v, mut a) = (vec![], vec![], vec![]);
    for f in 0..frames {
        let s = state(&model, f as f64 * 0.04);
        q.extend(s.0);
        v.extend(s.1);
        a.extend(s.2);
    }
    let segs = all_segments(&model);
    let b = uncertainty_bands(&model, &q, &v, &a, &segs).unwrap();
    assert_eq!(b.n_frames(), frames);
    // Eq. 8 by hand at one frame, from the sensitivities
    let f = 7;
    let mut ws = Workspace::new(&model);
    let mut dm = vec![0.0; segs.len() * nv];
    let mut di = vec![0.0; segs.len() * nv];
    let st = (&q[f * nq..(f + 1) * nq], &v[f * nv..(f + 1) * nv], &a[f * nv..(f + 1) * nv]);
    sensitivities(&model, &mut ws, st, &segs, &mut dm, &mut di).unwrap();
    for k in 0..nv {
        let mut s2 = 0.0;
        for (s, seg) in segs.iter().enumerate() {
            let m = model.segments()[seg.index()].inertia.to_parameters()[0];
            s2 += (dm[s * nv + k] * 0.6 * m).powi(2) + (di[s * nv + k] * 0.6).powi(2);
        }
        let u = 0.6 * b.unit_uncertainty[f * nv + k];
        assert!((u - s2.sqrt()).abs() < 1e-9 * (1.0 + u));
    }
    // correction factors: ≥ 1, growing with p, and equal to the band's outer peak / nominal peak
    let (c3, c6, c9) =
        (b.correction_factors(0.3), b.correction_factors(0.6), b.correction_factors(0.9));
    for k in 0..nv {
        assert!(
            c3[k] >= 1.0 && c6[k] > c3[k] && c9[k] > c6[k],
            "dof {k}: {} {} {}",
            c3[k],
            c6[k],
            c9[k]
        );
        let col = |v: &Vec<f64>| v.iter().skip(k).step_by(nv).copied().collect::<Vec<_>>();
        let (t, u) = (col(&b.nominal), col(&b.unit_uncertainty));
        let peak = t.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let upper = t.iter().zip(&u).fold(0.0f64, |m, (x, s)| m.max(x.abs() + 0.9 * s));
        assert!((c9[k] - upper / peak).abs() < 1e-12);
    }
    // wrong sizes are an error, not a panic
    assert!(uncertainty_bands(&model, &q[1..], &v, &a, &segs).is_err());
}
