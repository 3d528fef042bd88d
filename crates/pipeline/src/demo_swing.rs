//! The dynamics part of `exodyn demo`: the seed 000 swing-phase chain simulated, then analysed
//! back by inverse dynamics; its states are a valid `exodyn dyn` input.

use std::fmt::Write as _;

use exodyn_dynamics::{Workspace, aba, fk, kinetic_energy, potential_energy, rnea};
use exodyn_model::samples;
use exodyn_report::Provenance;

/// The simulated swing.
pub struct SwingDemo {
    /// States CSV: time [s], q:<dof> [rad], v:<dof> [rad/s], a:<dof> [rad/s²], tau:<dof> [N m].
    pub csv: String,
    /// Provenance of the CSV.
    pub provenance: Provenance,
    /// What the run shows, a few lines (RNEA error [N m], energy balance [J]).
    pub summary: String,
}

/// A 0.5 s swing of the seed 000 swing-phase chain simulated with RK4 (stance joints held by
/// PD control, swing leg passive), then inverse dynamics (RNEA) on the simulated states, which
/// must reproduce the applied torques.
pub fn swing_demo() -> anyhow::Result<SwingDemo> {
    use exodyn_dynamics::Integrator;
    let model = samples::seven_segment_swing();
    let nv = model.nv();
    let names = model.dof_names().to_vec();
    let q0 = [0.05, 0.05, 0.10, -0.35, 0.50, 0.0];
    let mut q = q0.to_vec();
    let mut v = vec![0.0, 0.0, 0.0, 2.0, 1.5, 0.0];
    // stance ankle, knee and hip held at q0 (PD, kp = 3000 N m/rad, kd = 150 N m s/rad)
    let control = move |_t: f64, q: &[f64], v: &[f64], tau: &mut [f64]| {
        for k in 0..tau.len() {
            tau[k] = if k < 3 { 3000.0 * (q0[k] - q[k]) - 150.0 * v[k] } else { 0.0 };
        }
    };
    let mut ws = Workspace::new(&model);
    let mut int = Integrator::new(&model);
    let (dt, steps, every) = (1e-3, 500, 10);
    let mut tau = vec![0.0; nv];
    let mut csv = String::from("time");
    for p in ["q", "v", "a", "tau"] {
        for n in &names {
            let _ = write!(csv, ",{p}:{n}");
        }
    }
    csv.push('\n');
    let mut max_err = 0.0f64;
    let mut peak = vec![0.0f64; nv];
    let zeros = vec![0.0; nv];
    fk(&model, &mut ws, &q, &v, &zeros)?;
    let e0 = kinetic_energy(&model, &ws) + potential_energy(&model, &ws);
    let mut work = 0.0;
    for k in 0..=steps {
        let t = k as f64 * dt;
        control(t, &q, &v, &mut tau);
        if k % every == 0 {
            let a = aba(&model, &mut ws, &q, &v, &tau, None)?.to_vec();
            let tau_id = rnea(&model, &mut ws, &q, &v, &a, None)?;
            for i in 0..nv {
                max_err = max_err.max((tau_id[i] - tau[i]).abs());
                peak[i] = peak[i].max(tau[i].abs());
            }
            let _ = write!(csv, "{t}");
            for x in q.iter().chain(&v).chain(&a).chain(&tau) {
                let _ = write!(csv, ",{x}");
            }
            csv.push('\n');
        }
        if k < steps {
            // actuator work by the trapezoidal rule on the power τ·v
            let p0: f64 = tau.iter().zip(&v).map(|(a, b)| a * b).sum();
            int.rk4_step(&model, &mut ws, t, dt, &mut q, &mut v, control)?;
            control(t + dt, &q, &v, &mut tau);
            let p1: f64 = tau.iter().zip(&v).map(|(a, b)| a * b).sum();
            work += 0.5 * dt * (p0 + p1);
        }
    }
    fk(&model, &mut ws, &q, &v, &zeros)?;
    let e1 = kinetic_energy(&model, &ws) + potential_energy(&model, &ws);
    let prov = Provenance::for_this_run()
        .setting("model", "sample:seven_segment_swing")
        .setting("integrator", "RK4, dt = 1 ms, rows every 10 ms")
        .setting("control", "stance joints PD kp=3000 N m/rad kd=150 N m s/rad; swing leg passive")
        .unit("q", "rad")
        .unit("v", "rad/s")
        .unit("a", "rad/s^2")
        .unit("tau", "N m")
        .convention("tau: joint moment applied to the child segment, positive along the DOF");
    let knee = model.dof_id("knee_l").map_or(0, |d| d.index());
    let summary = format!(
        "seven-segment swing (seed 000, 6 DOFs): 0.5 s simulated with RK4 at 1 ms; knee_l {:.3} -> {:.3} rad\n\
         inverse dynamics (RNEA) on the {} simulated states reproduces the applied torques to {:.1e} N m\n\
         peak stance torques: ankle_r {:.1} N m, knee_r {:.1} N m, hip_r {:.1} N m\n\
         energy balance: E(0.5 s) - E(0) = {:.4} J, actuator work = {:.4} J",
        q0[knee],
        q[knee],
        steps / every + 1,
        max_err,
        peak[0],
        peak[1],
        peak[2],
        e1 - e0,
        work
    );
    Ok(SwingDemo { csv, provenance: prov, summary })
}
