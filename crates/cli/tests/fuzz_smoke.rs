//! Bounded smoke run of every fuzz target (issue #22 item 3), on the stable toolchain: the
//! targets' bodies (`fuzz/src/targets.rs`, the same the libFuzzer binaries run) on their seed
//! files (the repository's examples and fixtures, the shared data when present), on every kept
//! regression input (`fuzz/regressions/<target>/`: each a crash found by fuzzing and fixed),
//! and on seeded mutations of the seeds (byte flips, inserted digits and separators, cuts,
//! duplicated spans: ChaCha8, a fixed seed per target). A panic fails the test naming the
//! target and the input. The long coverage-guided runs are `fuzz/run.sh` (docs/reliability.md).

#[path = "../../../fuzz/src/targets.rs"]
#[allow(dead_code)]
mod targets;

use std::path::{Path, PathBuf};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
/// Mutations per target (each seed in turn).
const MUTATIONS: usize = 1500;
/// Seeds are cut to this many bytes before mutation (the C3D trials are 300 KB).
const SEED_BYTES: usize = 96 * 1024;

/// File-name tests of each target's seeds.
fn wants(target: &str, name: &str) -> bool {
    let n = name.to_ascii_lowercase();
    match target {
        "c3d_read" => n.ends_with(".c3d"),
        "trc_read" => n.ends_with(".trc"),
        "sto_read" => n.ends_with(".sto") || n.ends_with(".mot"),
        "csv_read" => n.ends_with(".csv"),
        "osim_read" => n.ends_with(".osim"),
        "external_loads_read" => n.ends_with(".xml") && (n.contains("grf") || n.contains("loads")),
        "setup_read" => n.ends_with(".xml") && (n.contains("setup") || n.contains("tasks")),
        "model_toml_read" => n.ends_with(".toml") && !n.contains("cargo"),
        "mechanism_read" => n.ends_with(".toml") && !n.contains("cargo"),
        "model_json_read" => n.ends_with(".json"),
        _ => false,
    }
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>, depth: usize) {
    let Ok(rd) = std::fs::read_dir(dir) else { return };
    for e in rd.flatten() {
        let p = e.path();
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') || name == "target" || name == "fuzz" {
            continue;
        }
        if p.is_dir() && depth > 0 {
            walk(&p, out, depth - 1);
        } else if p.is_file() {
            out.push(p);
        }
    }
}

fn seeds(target: &str) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    walk(&Path::new(ROOT).join("examples"), &mut files, 4);
    walk(&Path::new(ROOT).join("crates"), &mut files, 5);
    if let Some(d) = exodyn_testdata::data_dir() {
        walk(&d, &mut files, 6);
    }
    let mut out: Vec<(String, Vec<u8>)> = Vec::new();
    for f in files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        if !wants(target, &name) {
            continue;
        }
        if let Ok(mut b) = std::fs::read(&f) {
            b.truncate(SEED_BYTES);
            out.push((f.display().to_string(), b));
        }
    }
    out.sort();
    out.dedup_by(|a, b| a.1 == b.1);
    // at most 12 seeds a target, spread over the list, to bound the run
    let step = out.len().div_ceil(12).max(1);
    out.into_iter().step_by(step).collect()
}

fn regressions(target: &str) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    walk(&Path::new(ROOT).join("fuzz").join("regressions").join(target), &mut files, 0);
    files.sort();
    files.into_iter().map(|f| (f.display().to_string(), std::fs::read(&f).unwrap())).collect()
}

fn mutate(rng: &mut ChaCha8Rng, seed: &[u8]) -> Vec<u8> {
    let mut b = seed.to_vec();
    const TOKENS: &[&[u8]] = &[
        b"\t",
        b"\n",
        b",",
        b" ",
        b"-",
        b".",
        b"e",
        b"9",
        b"0",
        b"nan",
        b"inf",
        b"1e308",
        b"-1",
        b"65535",
        b"4294967295",
        b"\"",
        b"<",
        b">",
        b"/>",
        b"=",
        b"[",
        b"]",
        b"{",
        b"}",
        b"\xff",
    ];
    for _ in 0..rng.random_range(1..6) {
        let at = if b.is_empty() { 0 } else { rng.random_range(0..b.len()) };
        match rng.random_range(0..6) {
            0 if !b.is_empty() => b[at] = rng.random(),
            1 => {
                let t = TOKENS[rng.random_range(0..TOKENS.len())];
                b.splice(at..at, t.iter().copied());
            }
            2 if !b.is_empty() => {
                let end = (at + rng.random_range(1..64)).min(b.len());
                b.drain(at..end);
            }
            3 => b.truncate(at),
            4 if !b.is_empty() => {
                let end = (at + rng.random_range(1..256)).min(b.len());
                let span = b[at..end].to_vec();
                let to = rng.random_range(0..=b.len());
                b.splice(to..to, span);
            }
            _ if b.len() >= 2 => {
                // a binary word (C3D header counts) set to an extreme
                let w: u16 = [0, 1, 0x7fff, 0xffff][rng.random_range(0..4)];
                let at = at.min(b.len() - 2);
                b[at..at + 2].copy_from_slice(&w.to_le_bytes());
            }
            _ => {}
        }
    }
    b
}

fn run_one(target: &str, body: fn(&[u8]), what: &str, input: &[u8]) {
    let r = std::panic::catch_unwind(|| body(input));
    if r.is_err() {
        let keep = std::env::temp_dir().join(format!("exodyn-fuzz-crash-{target}"));
        let _ = std::fs::write(&keep, input);
        panic!("{target}: panicked on {what} (input kept in {})", keep.display());
    }
}

#[test]
fn every_fuzz_target_survives_its_seeds_regressions_and_mutations() {
    let mut summary = Vec::new();
    for (k, &(target, body)) in targets::TARGETS.iter().enumerate() {
        let seeds = seeds(target);
        let regs = regressions(target);
        for (name, b) in seeds.iter().chain(&regs) {
            run_one(target, body, name, b);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(0x22_0000 + k as u64);
        let base: Vec<&[u8]> = if seeds.is_empty() {
            vec![&b""[..]]
        } else {
            seeds.iter().map(|(_, b)| b.as_slice()).collect()
        };
        for m in 0..MUTATIONS {
            let input = mutate(&mut rng, base[m % base.len()]);
            run_one(target, body, &format!("mutation {m}"), &input);
        }
        summary.push(format!(
            "{target}: {} seeds, {} regressions, {MUTATIONS} mutations",
            seeds.len(),
            regs.len()
        ));
    }
    eprintln!("{}", summary.join("\n"));
    assert_eq!(targets::TARGETS.len(), 10);
}
