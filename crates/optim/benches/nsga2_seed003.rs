//! NSGA-II, population 100 × 200 generations, on the fitted seed 003 quadratic surfaces:
//! minimise P7, P8 and P9 subject to P7 ≤ 0.2 mm and P8 ≤ 55 MPa (the paper's study with the
//! "seek 0" goals as objectives). Compared with pymoo 0.6.2 by `pymoo_seed003.py` beside this
//! file; docs/performance.md, section "NSGA-II".
//!
//! `cargo bench -p exodyn-optim --bench nsga2_seed003`

#[path = "../tests/common/seed003.rs"]
mod seed003;

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_optim::{Nsga2Settings, hypervolume, nsga2};
use seed003::{Objectives, Study};
use std::hint::black_box;

/// Hypervolume reference point: the constraint limits for P7 and P8, 0.65 kg for P9.
const REFERENCE: [f64; 3] = [0.2, 55.0, 0.65];

/// CPU time of this process (user + system) in seconds, from /proc/self/stat (Linux; clock
/// ticks of 10 ms); `None` elsewhere. Used to compare with pymoo on a loaded machine, where wall
/// time depends on the other processes.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let after = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = after.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn bench(c: &mut Criterion) {
    let study = Study::continuous(Objectives::All);
    let mut g = c.benchmark_group("nsga2_seed003");
    g.sample_size(20);
    for parallel in [false, true] {
        let s = Nsga2Settings {
            pop_size: 100,
            generations: 200,
            seed: 1,
            parallel,
            ..Default::default()
        };
        // report the hypervolume of seeds 1..=10 once, for the comparison with pymoo
        let hv: Vec<f64> = (1..=10)
            .map(|seed| {
                let pop = nsga2(&study, &Nsga2Settings { seed, ..s.clone() }).unwrap();
                hypervolume(&pop.front_objectives(), &REFERENCE).unwrap()
            })
            .collect();
        let mean = hv.iter().sum::<f64>() / hv.len() as f64;
        let min = hv.iter().cloned().fold(f64::INFINITY, f64::min);
        eprintln!(
            "parallel={parallel}: hypervolume over seeds 1-10: mean {mean:.6e} min {min:.6e}"
        );
        // wall and CPU time per run over 20 runs, outside criterion, for the pymoo comparison
        let (t0, c0) = (std::time::Instant::now(), cpu_seconds());
        for _ in 0..20 {
            black_box(nsga2(&study, &s).unwrap());
        }
        let wall = t0.elapsed().as_secs_f64() / 20.0;
        let cpu = cpu_seconds().zip(c0).map(|(b, a)| (b - a) / 20.0);
        eprintln!(
            "parallel={parallel}: per run: wall {:.1} ms, CPU {:?} ms",
            wall * 1e3,
            cpu.map(|c| (c * 1e4).round() / 10.0)
        );
        let name = if parallel { "pop100_gen200_rayon" } else { "pop100_gen200_serial" };
        g.bench_function(name, |b| b.iter(|| nsga2(black_box(&study), black_box(&s)).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
