//! The validation chain of `exodyn compare` on a synthetic measured-vs-simulated case with a
//! known answer: a "simulated" foot path (period 1.7 s, 200 Hz, first column `t_sim`) and a
//! "measured" one (period 1.2 s, 300 fps, 5 % of a cycle ahead, a constant bias and a third
//! harmonic added, Gaussian noise σ = 1 mm, seeded, knee angle in the §6.5 convention
//! 180° − θ_K). After cycle cutting, mean cycles, phase alignment and the `seed003` mapping, the
//! RMSE must be within 5 % of the exact value of the noise-free difference,
//! √(b² + c²/2) per axis.

use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;
use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let d =
        std::env::temp_dir().join(format!("exodyn-compare-chain-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn x_path(p: f64) -> f64 {
    125.0 * (TAU * p).cos() + 20.0 * (2.0 * TAU * p + 0.5).cos()
}
fn y_path(p: f64) -> f64 {
    65.0 * (TAU * p).sin() + 15.0 * (2.0 * TAU * p).sin()
}
fn knee(p: f64) -> f64 {
    25.0 - 25.0 * (TAU * p).cos()
}

const BX: f64 = 3.0;
const CX: f64 = 2.0;
const BY: f64 = -2.0;
const CY: f64 = 1.5;

fn write_files(d: &std::path::Path) -> (PathBuf, PathBuf) {
    let (ts, te) = (1.7, 1.2);
    let mut sim = String::from("t_sim,X_M,Y_M,knee_angle\n");
    for i in 0..=(3.0 * ts * 200.0_f64).round() as usize {
        let t = i as f64 / 200.0;
        let p = t / ts;
        sim.push_str(&format!("{t},{},{},{}\n", x_path(p), y_path(p), knee(p)));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    let mut gauss = move || {
        let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random::<f64>());
        (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
    };
    let mut exp = String::from("time,X_M,Y_M,knee_exp\n");
    for i in 0..=(3.0 * te * 300.0_f64).round() as usize {
        let t = i as f64 / 300.0;
        let p = t / te + 0.05;
        let e3 = (3.0 * TAU * p).sin();
        let x = x_path(p) + BX + CX * e3 + gauss();
        let y = y_path(p) + BY + CY * e3 + gauss();
        let k = 180.0 - (knee(p) + 2.0) + 0.5 * gauss();
        exp.push_str(&format!("{t},{x},{y},{k}\n"));
    }
    let (a, b) = (d.join("measured.csv"), d.join("simulated.csv"));
    std::fs::write(&a, exp).unwrap();
    std::fs::write(&b, sim).unwrap();
    (a, b)
}

fn compare(a: &PathBuf, b: &PathBuf, extra: &[&str]) -> serde_json::Value {
    let o = Command::new(env!("CARGO_BIN_EXE_exodyn"))
        .arg("compare")
        .arg(a)
        .arg(b)
        .args(["--columns", "X_M,Y_M,knee_angle", "--rmse-2d", "X_M,Y_M", "--map", "seed003"])
        .args(["--cycles", "period:1.2", "--cycles-b", "period:1.7", "--json"])
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn rmse(v: &serde_json::Value, col: &str) -> f64 {
    v["columns"].as_array().unwrap().iter().find(|c| c["column"] == col).unwrap()["rmse"]
        .as_f64()
        .unwrap()
}

#[test]
fn chain_recovers_phase_and_rmse_of_a_synthetic_case() {
    let d = tmp("synthetic");
    let (a, b) = write_files(&d);
    let v = compare(&a, &b, &["--align"]);
    let shift = v["phase_shift_percent"].as_f64().unwrap();
    assert!((shift - 5.0).abs() < 0.2, "phase shift {shift} % (exact 5 %)");
    assert_eq!(v["cycles"], serde_json::json!([3, 3]));
    let exact_x = (BX * BX + CX * CX / 2.0).sqrt();
    let exact_y = (BY * BY + CY * CY / 2.0).sqrt();
    let exact_2d = (exact_x * exact_x + exact_y * exact_y).sqrt();
    let (rx, ry) = (rmse(&v, "X_M"), rmse(&v, "Y_M"));
    let r2 = v["rmse_2d"]["rmse_2d"].as_f64().unwrap();
    assert!((rx - exact_x).abs() < 0.05 * exact_x, "RMSE_X {rx} vs exact {exact_x}");
    assert!((ry - exact_y).abs() < 0.05 * exact_y, "RMSE_Y {ry} vs exact {exact_y}");
    assert!((r2 - exact_2d).abs() < 0.05 * exact_2d, "RMSE_2D {r2} vs exact {exact_2d}");
    // the knee angle after the seed003 mapping: the 2° bias remains
    let rk = rmse(&v, "knee_angle");
    assert!((rk - 2.0).abs() < 0.1, "knee RMSE {rk} (exact 2)");
    // without the alignment the 5 % phase offset dominates
    let v0 = compare(&a, &b, &[]);
    assert!(rmse(&v0, "X_M") > 5.0 * exact_x, "unaligned RMSE_X {}", rmse(&v0, "X_M"));
}

#[test]
fn any_first_column_is_the_abscissa_and_bad_maps_are_usage_errors() {
    let d = tmp("abscissa");
    let (a, b) = write_files(&d);
    // the simulated file starts with t_sim: compared against itself it has zero error
    let o = Command::new(env!("CARGO_BIN_EXE_exodyn"))
        .arg("compare")
        .arg(&b)
        .arg(&b)
        .args(["--columns", "X_M", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(rmse(&v, "X_M"), 0.0);
    let o = Command::new(env!("CARGO_BIN_EXE_exodyn"))
        .arg("compare")
        .arg(&a)
        .arg(&b)
        .args(["--map", "knee=a+b", "--cycles", "period:1.2"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    let o = Command::new(env!("CARGO_BIN_EXE_exodyn"))
        .arg("compare")
        .arg(&a)
        .arg(&b)
        .args(["--x", "nope"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nope"));
}
