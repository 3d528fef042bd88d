//! CPU time (from /proc/thread-self/schedstat, Linux) and wall time of 3600-position turns of
//! the seed 003 leg: a figure that stays meaningful on a shared, loaded machine, where
//! criterion's wall-clock medians include time the thread waited for a core.
//! Run: `cargo run --release -p exodyn-linkage --example cpu_time`.

use exodyn_linkage::Analysis;
use exodyn_linkage::presets::{LegGeometry, LegMasses, seed003_leg};
fn cpu_ns() -> u64 {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap();
    s.split_whitespace().next().unwrap().parse().unwrap()
}
fn main() {
    let mech = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap().build().unwrap();
    let mut an = Analysis::new(&mech).unwrap();
    let reps = 100;
    let c0 = cpu_ns();
    let w0 = std::time::Instant::now();
    let mut acc = 0.0;
    for _ in 0..reps {
        for k in 0..3600 {
            an.solve_all(std::f64::consts::TAU * k as f64 / 3600.0).unwrap();
            acc += an.drive_torque();
        }
    }
    let cpu = (cpu_ns() - c0) as f64 / reps as f64 / 1e6;
    let wall = w0.elapsed().as_secs_f64() / reps as f64 * 1e3;
    println!("per 3600-position turn: cpu {cpu:.3} ms, wall {wall:.3} ms ({acc})");
    // positions only
    let c0 = cpu_ns();
    for _ in 0..reps {
        for k in 0..3600 {
            an.solve_position(std::f64::consts::TAU * k as f64 / 3600.0).unwrap();
        }
    }
    println!("positions only: cpu {:.3} ms", (cpu_ns() - c0) as f64 / reps as f64 / 1e6);
}
