//! CPU time (from /proc/thread-self/schedstat, Linux) of 10 s of level walking of the seed 003
//! leg pair (the `walk` benchmark's run), meaningful on a loaded machine.
//! Run: `cargo run --release -p exodyn-linkage --example walk_cpu_time`.

use exodyn_linkage::ode::Tolerance;
use exodyn_linkage::presets::{LegGeometry, LegMasses, seed003_leg, seed003_walk};
use exodyn_linkage::walker::{LegLoads, Walker};

fn cpu_ns() -> u64 {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap();
    s.split_whitespace().next().unwrap().parse().unwrap()
}

fn main() {
    let mech = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap().build().unwrap();
    let ws = seed003_walk(&mech, 2, 3.7).unwrap();
    let tol = Tolerance { rtol: 1e-6, atol: 1e-8, max_step: 0.005, min_step: 1e-11 };
    for rep in 0..5 {
        let c0 = cpu_ns();
        let w0 = std::time::Instant::now();
        let mut w = Walker::new(&mech, ws.clone(), 0.0).unwrap();
        let weight = w.total_mass() * 9.80665;
        let mut y = w.initial_state(0.0, 0.0, weight / 2.0);
        let n = w.n_dof();
        y[n + 3] = 3.7;
        let mut loads = vec![LegLoads::default(); 2];
        let stats =
            w.simulate(&mut y, 10.0, 0.005, &tol, |w, _, y| w.leg_loads(y, &mut loads)).unwrap();
        println!(
            "run {rep}: 10 s walked in cpu {:.3} s, wall {:.3} s; {} steps, {} rejected, {} \
             evaluations; frame at x = {:.3} m",
            (cpu_ns() - c0) as f64 / 1e9,
            w0.elapsed().as_secs_f64(),
            stats.accepted,
            stats.rejected,
            stats.evaluations,
            y[0]
        );
    }
}
