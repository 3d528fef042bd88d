//! Layer 3: invariants under forward simulation. A passive chain conserves energy under RK4:
//! the stated tolerance is a relative drift |E(t) − E(0)| / max(|E(0)|, T_max) below 1e-6 over
//! 1 s at dt = 0.5 ms from a random state (double pendulum, seven-segment chain, floating 3D lower body). Momentum is
//! conserved without gravity (floating 3D lower body, joint torques acting: relative change
//! below 1e-9 over 0.2 s at dt = 1 ms). RK4 converges with order 4 and the
//! semi-implicit Euler step with order 1 (state error against a fine RK4 reference).

mod common;
use exodyn_dynamics::*;
use exodyn_model::{Model, samples};

fn energy(model: &Model, ws: &mut Workspace, q: &[f64], v: &[f64]) -> (f64, f64) {
    let zeros = vec![0.0; model.nv()];
    fk(model, ws, q, v, &zeros).unwrap();
    (kinetic_energy(model, ws), potential_energy(model, ws))
}

fn passive(_: f64, _: &[f64], _: &[f64], tau: &mut [f64]) {
    tau.fill(0.0);
}

fn drift(model: &Model, seed: u64) -> f64 {
    let mut ws = Workspace::new(model);
    let mut int = Integrator::new(model);
    let (mut q, mut v, _) = common::random_state(model, seed);
    let (t0, v0) = energy(model, &mut ws, &q, &v);
    let e0 = t0 + v0;
    let mut worst = 0.0f64;
    let mut tmax = t0;
    let dt = 5e-4;
    for k in 0..2000 {
        int.rk4_step(model, &mut ws, k as f64 * dt, dt, &mut q, &mut v, passive).unwrap();
        let (t, p) = energy(model, &mut ws, &q, &v);
        tmax = tmax.max(t);
        worst = worst.max((t + p - e0).abs());
    }
    worst / e0.abs().max(tmax)
}

#[test]
fn rk4_conserves_energy_of_passive_chains() {
    for m in [
        samples::double_pendulum(),
        samples::seven_segment(),
        samples::lower_body_3d(),
        samples::planar7(),
    ] {
        let d = drift(&m, 11);
        println!("{}: relative energy drift {d:e}", m.name());
        assert!(d < 1e-6, "{}: relative energy drift {d:e}", m.name());
    }
}

#[test]
fn momentum_is_conserved_without_gravity() {
    let m = samples::lower_body_3d().with_gravity(Vec3::zeros());
    let mut ws = Workspace::new(&m);
    let mut int = Integrator::new(&m);
    let (mut q, mut v, _) = common::random_state(&m, 4);
    let zeros = vec![0.0; m.nv()];
    fk(&m, &mut ws, &q, &v, &zeros).unwrap();
    let h0 = momentum(&m, &ws);
    // with joint torques (internal), the total momentum still cannot change
    let torque = |t: f64, _: &[f64], _: &[f64], tau: &mut [f64]| {
        for (k, x) in tau.iter_mut().enumerate() {
            *x = if k < 6 { 0.0 } else { 0.5 * (3.0 * t + k as f64).sin() };
        }
    };
    for k in 0..200 {
        int.rk4_step(&m, &mut ws, k as f64 * 1e-3, 1e-3, &mut q, &mut v, torque).unwrap();
    }
    fk(&m, &mut ws, &q, &v, &zeros).unwrap();
    let h1 = momentum(&m, &ws);
    let scale = h0.ang.norm() + h0.lin.norm();
    assert!((h1.ang - h0.ang).norm() + (h1.lin - h0.lin).norm() < 1e-9 * scale, "{h0:?} -> {h1:?}");
}

fn simulate(model: &Model, dt: f64, t_end: f64, rk4: bool) -> (Vec<f64>, Vec<f64>) {
    let mut ws = Workspace::new(model);
    let mut int = Integrator::new(model);
    let (mut q, mut v, _) = common::random_state(model, 2);
    let steps = (t_end / dt).round() as usize;
    for k in 0..steps {
        let t = k as f64 * dt;
        if rk4 {
            int.rk4_step(model, &mut ws, t, dt, &mut q, &mut v, passive).unwrap();
        } else {
            int.semi_implicit_euler_step(model, &mut ws, t, dt, &mut q, &mut v, passive).unwrap();
        }
    }
    (q, v)
}

fn err(a: &(Vec<f64>, Vec<f64>), b: &(Vec<f64>, Vec<f64>)) -> f64 {
    common::max_abs_diff(&a.0, &b.0).max(common::max_abs_diff(&a.1, &b.1))
}

#[test]
fn convergence_orders() {
    for m in [samples::double_pendulum(), samples::lower_body_3d()] {
        let reference = simulate(&m, 1e-4, 0.5, true);
        let e1 = err(&simulate(&m, 1e-2, 0.5, true), &reference);
        let e2 = err(&simulate(&m, 5e-3, 0.5, true), &reference);
        let order = (e1 / e2).log2();
        assert!(order > 3.5, "{}: RK4 observed order {order}", m.name());
        let s1 = err(&simulate(&m, 2e-3, 0.5, false), &reference);
        let s2 = err(&simulate(&m, 1e-3, 0.5, false), &reference);
        let order = (s1 / s2).log2();
        assert!(
            order > 0.8 && order < 1.5,
            "{}: semi-implicit Euler observed order {order}",
            m.name()
        );
    }
}
