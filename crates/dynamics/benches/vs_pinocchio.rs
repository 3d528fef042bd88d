//! RNEA time per call on the reference chains `planar7` and `spatial21`, measured the way
//! `pinocchio_reference.py` measures Pinocchio (`rneaInParallel`, one thread, a few thousand
//! states per batch): batches over 4000 pseudo-random states, median and minimum ns per call
//! over the batches, both in wall-clock time and in process CPU time
//! (`clock_gettime(CLOCK_PROCESS_CPUTIME_ID)`, which leaves out the time the process waits for
//! a core on a loaded machine; the Python script uses `time.process_time_ns` likewise).
//!
//! Run: `cargo bench -p exodyn-dynamics --bench vs_pinocchio`

use exodyn_dynamics::{Workspace, rnea, rnea_general};
use exodyn_model::{Model, samples};
use std::hint::black_box;
use std::time::Instant;

#[repr(C)]
struct Timespec {
    tv_sec: i64,
    tv_nsec: i64,
}

unsafe extern "C" {
    fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
}

/// Process CPU time [ns] (Linux `CLOCK_PROCESS_CPUTIME_ID`).
fn cpu_ns() -> f64 {
    let mut ts = Timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec into the valid pointer given.
    unsafe { clock_gettime(2, &mut ts) };
    ts.tv_sec as f64 * 1e9 + ts.tv_nsec as f64
}

/// `n` states stored contiguously, stride nq + 2 nv (as Pinocchio's Q, V, A column arrays).
fn states(model: &Model, n: usize) -> Vec<f64> {
    let mut s = 0x1234_5678u64;
    let mut next = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    // one flat vector per state: q (nq, uniform ±π), v, a (uniform ±1), as the Python script
    (0..n)
        .map(|_| {
            let mut x: Vec<f64> = (0..model.nq()).map(|_| std::f64::consts::PI * next()).collect();
            x.extend((0..2 * model.nv()).map(|_| next()));
            x
        })
        .collect::<Vec<Vec<f64>>>()
        .concat()
}

fn main() {
    let reps: usize = std::env::var("REPS").ok().and_then(|s| s.parse().ok()).unwrap_or(200);
    for (name, model) in [("planar7", samples::planar7()), ("spatial21", samples::spatial21())] {
        let mut ws = Workspace::new(&model);
        let n_states: usize =
            std::env::var("STATES").ok().and_then(|s| s.parse().ok()).unwrap_or(4000);
        let xs = states(&model, n_states);
        let (nq, nv) = (model.nq(), model.nv());
        for (path, general) in [("rnea", false), ("rnea_general", true)] {
            if general && !model.is_planar() {
                continue;
            }
            let mut batch = || {
                let c0 = cpu_ns();
                let t0 = Instant::now();
                for x in xs.chunks_exact(nq + 2 * nv) {
                    let (q, rest) = x.split_at(nq);
                    let (v, a) = rest.split_at(nv);
                    let r = if general {
                        rnea_general(&model, &mut ws, q, v, a, None)
                    } else {
                        rnea(&model, &mut ws, q, v, a, None)
                    };
                    black_box(r.map(|t| t[0]).ok());
                }
                let n = n_states as f64;
                (t0.elapsed().as_nanos() as f64 / n, (cpu_ns() - c0) / n)
            };
            batch(); // warm-up
            let (mut wall, mut cpu): (Vec<f64>, Vec<f64>) = (0..reps).map(|_| batch()).unzip();
            wall.sort_by(f64::total_cmp);
            cpu.sort_by(f64::total_cmp);
            println!(
                "{{\"model\": \"{name}\", \"algorithm\": \"{path}\", \"dofs\": {nv}, \"ns_per_call\": {:.1}, \"ns_per_call_min\": {:.1}, \"cpu_ns_per_call\": {:.1}, \"cpu_ns_per_call_min\": {:.1}}}",
                wall[wall.len() / 2],
                wall[0],
                cpu[cpu.len() / 2],
                cpu[0]
            );
        }
    }
}
