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
        let name = if parallel { "pop100_gen200_rayon" } else { "pop100_gen200_serial" };
        g.bench_function(name, |b| b.iter(|| nsga2(black_box(&study), black_box(&s)).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
