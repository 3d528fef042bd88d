//! The whole `exodyn exo` in process (no process start): read the coordinates and events,
//! run seed 000's study and write its 24 outputs as one crash-consistent folder set (fsync of
//! every file, one rename, the replaced set removed), on a 10-s synthetic trial at 100 Hz
//! (`synthetic_walk(9, 1.1, 100.0)`, 1001 frames, least-norm in the indeterminate phases).
//! Output folders: the system's temporary folder (a disk: the fsyncs wait for it) and, where it
//! exists, `/dev/shm` (tmpfs: the same work without the disk). Run:
//! `cargo bench -p exodyn-pipeline --bench exo`.

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_pipeline::exo::{ExoOptions, run_exo};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn options(dir: &Path, output: PathBuf) -> ExoOptions {
    ExoOptions {
        coordinates: dir.join("walk10s.mot"),
        mass: 70.0,
        height: 1.77,
        grf: None,
        events: Some(dir.join("walk10s_events.csv")),
        grf_threshold: 20.0,
        weighting: Some("least-norm".into()),
        device: None,
        uncertainty: vec![0.3, 0.6, 0.9],
        monte_carlo: None,
        seed: None,
        normative: None,
        reference: None,
        with_hat: false,
        independent_sides: false,
        hat_follows_lumbar: false,
        opensim_kinematics: false,
        cutoff_hz: 6.0,
        driven_torso: false,
        output,
        force: true,
    }
}

fn bench(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("exodyn-bench-exo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap(); // ok: bench setup
    let (table, events) = exodyn_device::exo::synthetic::synthetic_walk(9, 1.1, 100.0);
    std::fs::write(dir.join("walk10s.mot"), exodyn_mocap::write_sto(&table, &[]).unwrap()).unwrap(); // ok: bench setup
    let mut ev = String::from("time,side,event\n");
    for e in &events {
        let side = if e.side == exodyn_device::exo::Side::Right { "r" } else { "l" };
        let kind = if e.heel_strike { "heel_strike" } else { "toe_off" };
        let _ = writeln!(ev, "{},{side},{kind}", e.time);
    }
    std::fs::write(dir.join("walk10s_events.csv"), ev).unwrap(); // ok: bench setup
    let mut group = c.benchmark_group("exo");
    group.sample_size(20);
    let disk = options(&dir, dir.join("out"));
    run_exo(&disk).unwrap(); // ok: bench setup (a previous set to replace, as with --force)
    group.bench_function("whole_command_10s_trial_disk", |b| b.iter(|| run_exo(&disk).unwrap()));
    let shm = Path::new("/dev/shm");
    if shm.is_dir() {
        let out = shm.join(format!("exodyn-bench-exo-{}", std::process::id()));
        let o = options(&dir, out.clone());
        run_exo(&o).unwrap(); // ok: bench setup
        group.bench_function("whole_command_10s_trial_tmpfs", |b| b.iter(|| run_exo(&o).unwrap()));
        let _ = std::fs::remove_dir_all(&out);
    }
    group.finish();
    // CPU time of the process (user + system, all threads) per run, from /proc/self/stat: on a
    // machine shared with other builds the wall time above is mostly waiting for a core
    if let Some(t0) = process_cpu_seconds() {
        let runs = 20;
        let w0 = std::time::Instant::now();
        for _ in 0..runs {
            run_exo(&disk).unwrap(); // ok: bench
        }
        let wall = w0.elapsed().as_secs_f64() / runs as f64;
        if let Some(t1) = process_cpu_seconds() {
            eprintln!(
                "exo/whole_command_10s_trial_disk: {:.1} ms CPU per run (user + system, mean of {runs}), {:.1} ms wall",
                (t1 - t0) / runs as f64 * 1e3,
                wall * 1e3
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// utime + stime of this process [s] (clock ticks of 10 ms).
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

criterion_group!(benches, bench);
criterion_main!(benches);
