//! `exodyn bench`: times RNEA, CRBA and ABA on the sample models (like MuJoCo's `testspeed`).

use exodyn_dynamics::{Workspace, aba, crba, rnea};
use exodyn_model::{Model, samples};
use std::hint::black_box;
use std::time::Instant;

/// Arguments of `exodyn bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print JSON rows {"model", "algorithm", "dofs", "ns_per_call"} instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Timed batches per (model, algorithm); the median batch is reported.
    #[arg(long, default_value_t = 31)]
    pub batches: usize,
    /// Calls per batch.
    #[arg(long, default_value_t = 2000)]
    pub calls: usize,
    /// Only these models (comma separated sample names; default: all samples).
    #[arg(long, value_delimiter = ',')]
    pub models: Vec<String>,
}

/// Deterministic pseudo-random states (SplitMix64), as the criterion benchmarks use.
fn states(model: &Model, n: usize) -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let mut s = 0x1234_5678u64;
    let mut next = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..n)
        .map(|_| {
            let mut q: Vec<f64> = (0..model.nq()).map(|_| 3.0 * next()).collect();
            model.normalize_q(&mut q);
            let v = (0..model.nv()).map(|_| next()).collect();
            let a = (0..model.nv()).map(|_| next()).collect();
            (q, v, a)
        })
        .collect()
}

/// Median ns per call of `f` over `batches` batches of `calls` calls, after a warm-up batch.
fn time(batches: usize, calls: usize, mut f: impl FnMut(usize)) -> f64 {
    for k in 0..calls {
        f(k);
    }
    let mut per_call: Vec<f64> = (0..batches.max(1))
        .map(|_| {
            let t0 = Instant::now();
            for k in 0..calls.max(1) {
                f(k);
            }
            t0.elapsed().as_nanos() as f64 / calls.max(1) as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    per_call[per_call.len() / 2]
}

/// Runs `exodyn bench`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let names: Vec<String> = if args.models.is_empty() {
        samples::NAMES.iter().map(|s| s.to_string()).collect()
    } else {
        args.models.clone()
    };
    let mut rows = Vec::new();
    for name in &names {
        let model = samples::by_name(name).ok_or_else(|| {
            crate::exit::UsageError(format!(
                "unknown sample model `{name}` (known: {})",
                samples::NAMES.join(", ")
            ))
        })?;
        let mut ws = Workspace::new(&model);
        let xs = states(&model, 64);
        let pick = |k: usize| &xs[k % xs.len()];
        let t_rnea = time(args.batches, args.calls, |k| {
            let (q, v, a) = pick(k);
            black_box(rnea(&model, &mut ws, q, v, a, None).map(|t| t[0]).ok());
        });
        let t_crba = time(args.batches, args.calls, |k| {
            black_box(crba(&model, &mut ws, &pick(k).0).map(|m| m[(0, 0)]).ok());
        });
        let t_aba = time(args.batches, args.calls, |k| {
            let (q, v, a) = pick(k);
            black_box(aba(&model, &mut ws, q, v, a, None).map(|t| t[0]).ok());
        });
        for (alg, t) in [("rnea", t_rnea), ("crba", t_crba), ("aba", t_aba)] {
            rows.push(serde_json::json!({"model": name, "algorithm": alg, "dofs": model.nv(), "ns_per_call": (t * 10.0).round() / 10.0}));
        }
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        println!(
            "{:<20} {:>5} {:>12} {:>12} {:>12}",
            "model", "dofs", "rnea ns", "crba ns", "aba ns"
        );
        for chunk in rows.chunks(3) {
            let g = |i: usize, k: &str| chunk[i][k].clone();
            println!(
                "{:<20} {:>5} {:>12} {:>12} {:>12}",
                g(0, "model").as_str().unwrap_or(""),
                g(0, "dofs"),
                g(0, "ns_per_call"),
                g(1, "ns_per_call"),
                g(2, "ns_per_call")
            );
        }
        println!(
            "(median of {} batches x {} calls after a warm-up batch; single thread)",
            args.batches, args.calls
        );
    }
    Ok(())
}
