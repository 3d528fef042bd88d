//! `exodyn id` on the project's synthetic trial: coordinates of the closed-form walk at 100 Hz
//! and a ground reaction made consistent by the engine, both written as OpenSim .mot files;
//! the command's joint moments must match the library's inverse dynamics at the exact rates
//! within 0.5 % RMS, and the floating-base residuals must stay small.

use std::process::Command;

use exodyn_kinetics::configuration_rates::configuration_rates;
use exodyn_kinetics::model_dynamics::{ModelInverseDynamics, consistent_load};
use exodyn_kinetics::presets::lower_body_3d;
use exodyn_kinetics::synthetic::walk_configuration;
use nalgebra::Vector3;

#[test]
#[allow(clippy::needless_range_loop)] // d indexes the output table columns and the reference
fn id_command_on_the_synthetic_trial() {
    let model = lower_body_3d().compile().unwrap();
    let nv = model.nv();
    let foot = model.segment_id("foot_r").unwrap();
    let mut id = ModelInverseDynamics::new(&model);
    let dir = std::env::temp_dir().join(format!("exodyn-id-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let n = 60;
    let dt = 0.01;
    let mut coords = exodyn_mocap::Table::new("Coordinates", model.q_names().to_vec(), false);
    let grf_cols: Vec<String> = ["vx", "vy", "vz", "px", "py", "pz"]
        .iter()
        .map(|c| format!("ground_force_{c}"))
        .chain(["x", "y", "z"].iter().map(|c| format!("ground_torque_{c}")))
        .collect();
    let mut grf = exodyn_mocap::Table::new("GRF", grf_cols, false);
    let mut reference = Vec::new();
    let (mut v, mut a) = (vec![0.0; nv], vec![0.0; nv]);
    for k in 0..n {
        let t = k as f64 * dt;
        let q = walk_configuration(&model, t).unwrap();
        coords.push_row(t, &q).unwrap();
        let h = 1e-4;
        configuration_rates(
            &model,
            &walk_configuration(&model, t - h).unwrap(),
            &q,
            &walk_configuration(&model, t + h).unwrap(),
            h,
            &mut v,
            &mut a,
        )
        .unwrap();
        let load = consistent_load(
            &model,
            &mut id,
            &q,
            &v,
            &a,
            foot,
            Vector3::new(1.2 * t + 0.05, 0.0, 0.09),
        )
        .unwrap();
        let f = load.force;
        let p = load.point;
        let m = load.moment;
        grf.push_row(t, &[f.x, f.y, f.z, p.x, p.y, p.z, m.x, m.y, m.z]).unwrap();
        reference.push(id.solve(&model, &q, &v, &a, &[load]).unwrap().to_vec());
    }
    let (cpath, gpath, out) = (dir.join("coords.mot"), dir.join("grf.mot"), dir.join("id.sto"));
    std::fs::write(&cpath, exodyn_mocap::write_sto(&coords, &[]).unwrap()).unwrap();
    std::fs::write(&gpath, exodyn_mocap::write_sto(&grf, &[]).unwrap()).unwrap();
    let r = Command::new(env!("CARGO_BIN_EXE_exodyn"))
        .args(["id", "--model", "lower_body_3d", "--coordinates"])
        .arg(&cpath)
        .arg("--grf")
        .arg(&gpath)
        .args(["--apply", "foot_r=ground_force_", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stderr));
    let table = exodyn_mocap::read_sto(&out).unwrap();
    assert_eq!(table.n_rows(), n - 2);
    assert!(
        table.columns.iter().any(|c| c.ends_with("_force"))
            && table.columns.iter().any(|c| c.starts_with("knee_r") && c.ends_with("_moment"))
    );
    let mut worst = 0.0f64;
    for d in 6..nv {
        let (mut se, mut sr) = (0.0, 0.0);
        for row in 0..table.n_rows() {
            let k = row + 1;
            let got = table.get(row, d).unwrap();
            se += (got - reference[k][d]).powi(2);
            sr += reference[k][d].powi(2);
        }
        worst = worst.max((se / sr).sqrt());
    }
    let residual = (0..table.n_rows())
        .flat_map(|r| (0..6).map(move |d| (r, d)))
        .map(|(r, d)| table.get(r, d).unwrap().abs())
        .fold(0.0f64, f64::max);
    eprintln!(
        "exodyn id on the synthetic trial: worst joint RMS error {:.4} %, worst residual {residual:.3}",
        100.0 * worst
    );
    assert!(worst < 0.005);
    assert!(residual < 0.01 * model.total_mass() * 9.81);
    // Refusals: --grf without --apply (usage), a segment the model lacks (data: the model's
    // content, exit 1), missing columns (data).
    let base = || {
        let mut c = Command::new(env!("CARGO_BIN_EXE_exodyn"));
        c.args(["id", "--model", "lower_body_3d", "--coordinates"]).arg(&cpath).arg("--force");
        c
    };
    assert_eq!(
        base().arg("--grf").arg(&gpath).arg("-o").arg(&out).status().unwrap().code(),
        Some(2)
    );
    assert_eq!(
        base()
            .arg("--grf")
            .arg(&gpath)
            .args(["--apply", "tail=ground_force_", "-o"])
            .arg(&out)
            .status()
            .unwrap()
            .code(),
        Some(1)
    );
    assert_eq!(
        base()
            .arg("--grf")
            .arg(&gpath)
            .args(["--apply", "foot_l=1_ground_force_", "-o"])
            .arg(&out)
            .status()
            .unwrap()
            .code(),
        Some(1)
    );
    let r = Command::new(env!("CARGO_BIN_EXE_exodyn"))
        .args(["id", "--model", "lower_body_3d", "--coordinates"])
        .arg(&gpath)
        .arg("-o")
        .arg(&out)
        .arg("--force")
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(1));
}
