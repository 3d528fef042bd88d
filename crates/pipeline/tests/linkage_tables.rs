//! The linkage tables as library calls on the seed 003 leg: the reported velocities are the
//! derivatives of the reported positions (central differences over the crank angle), the crank
//! point stays on its circle, the drive does no net work over a turn of the conservative
//! mechanism (mean drive power 0), a torque-driven run's clock; and the synthesis on the
//! nominal leg's own foot path: the nominal leg scores 0 on it, the fit stays in its bounds.

use exodyn_pipeline::linkage_synth::{SynthOptions, synth};
use exodyn_pipeline::linkage_tables::{loads, simulate_torque, solve};
use exodyn_report::Provenance;

fn leg(prov: &mut Provenance) -> exodyn_linkage::Mechanism {
    let spec =
        exodyn_pipeline::linkage_input::mechanism_spec(None, Some("seed003-leg"), 1.2, 360, prov)
            .unwrap();
    exodyn_pipeline::linkage_input::build(None, &spec).unwrap()
}

fn table(csv: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut l = csv.lines();
    let h = l.next().unwrap().split(',').map(String::from).collect();
    (h, l.map(|r| r.split(',').map(|v| v.parse().unwrap()).collect()).collect())
}

#[test]
fn solve_velocities_are_the_derivatives_of_the_positions() {
    let mut prov = Provenance::for_this_run();
    let mech = leg(&mut prov);
    let n = 720;
    let t = solve(&mech, n, true, &prov).unwrap();
    let (h, rows) = table(&t.csv);
    assert_eq!(rows.len(), n);
    let c = |name: &str| h.iter().position(|x| x == name).unwrap();
    let omega = mech.driver.omega;
    let dphi = std::f64::consts::TAU / n as f64;
    for p in ["M", "H"] {
        let (x, vx, y, vy) = (
            c(&format!("{p}_x")),
            c(&format!("{p}_vx")),
            c(&format!("{p}_y")),
            c(&format!("{p}_vy")),
        );
        let mut worst = 0.0f64;
        let scale = rows.iter().fold(0.0f64, |m, r| m.max(r[vx].abs()).max(r[vy].abs()));
        for k in 0..n {
            let (a, b) = (&rows[(k + n - 1) % n], &rows[(k + 1) % n]);
            let fx = (b[x] - a[x]) / (2.0 * dphi) * omega;
            let fy = (b[y] - a[y]) / (2.0 * dphi) * omega;
            worst = worst.max((fx - rows[k][vx]).abs()).max((fy - rows[k][vy]).abs());
        }
        assert!(worst < 1e-3 * scale, "{p}: {worst} of {scale} m/s");
    }
    // the crank's moving point keeps its distance from the pivot
    let j = &mech.joints[mech.driver.joint];
    let pivot = mech.points[j.point].name.clone();
    let (px, py) = (c(&format!("{pivot}_x")), c(&format!("{pivot}_y")));
    let r: Vec<f64> =
        rows.iter().map(|row| (row[c("B_x")] - row[px]).hypot(row[c("B_y")] - row[py])).collect();
    assert!(r.iter().all(|x| (x - r[0]).abs() < 1e-9), "crank radius varies");
}

#[test]
fn the_drive_does_no_net_work_over_a_turn() {
    let mut prov = Provenance::for_this_run();
    let mech = leg(&mut prov);
    let (t, pk) = loads(&mech, 720, 1.2, "", &prov).unwrap();
    let (h, rows) = table(&t.csv);
    let p = h.iter().position(|x| x == "drive_power").unwrap();
    let mean = rows.iter().map(|r| r[p]).sum::<f64>() / rows.len() as f64;
    assert!(mean.abs() < 1e-3 * pk.peak_power_w, "mean {mean} W of peak {} W", pk.peak_power_w);
    assert!(pk.worst_power_residual < 1e-6);
    let links: f64 = mech.links.iter().map(|l| l.mass).sum();
    assert!((pk.total_mass_kg - links).abs() < 1e-12);
    assert_eq!(pk.joint_peaks.len(), mech.joints.len());
}

#[test]
fn a_torque_driven_run_has_its_clock() {
    let mut prov = Provenance::for_this_run();
    let mech = leg(&mut prov);
    let s = simulate_torque(&mech, Some(2.0), 1e-3, 0.25, &prov).unwrap();
    assert_eq!(s.steps, 250);
    assert_eq!(s.states.len(), 251);
    assert!((s.states.last().unwrap().t - 0.25).abs() < 1e-12);
    assert_eq!(s.csv.lines().count(), 252);
    let e = simulate_torque(&mech, None, 0.0, 1.0, &prov).err().unwrap();
    assert!(e.downcast_ref::<exodyn_pipeline::UsageError>().is_some());
}

#[test]
fn synthesis_to_the_nominal_path_finds_it() {
    let mut prov = Provenance::for_this_run();
    let mech = leg(&mut prov);
    let t = solve(&mech, 72, false, &prov).unwrap();
    let (h, rows) = table(&t.csv);
    let c = |n: &str| h.iter().position(|x| x == n).unwrap();
    let mut target = String::from("x,y\n");
    for r in &rows {
        target.push_str(&format!("{},{}\n", r[c("M_x")] - r[c("F_x")], r[c("M_y")] - r[c("F_y")]));
    }
    let d = std::env::temp_dir().join(format!("exodyn-pipeline-synth-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("target.csv");
    std::fs::write(&p, target).unwrap();
    let s = synth(&SynthOptions {
        target: p,
        scale: None,
        leg_length: None,
        hip_range: "-9.2,27.5".into(),
        knee_range: "-1.1,52.1".into(),
        bounds: 0.1,
        steps: 72,
        population: 24,
        generations: 10,
        seed: 1,
        save_mechanism: true,
    })
    .unwrap();
    assert_eq!(s.target_points, 72);
    let nominal = s.result.nominal.unwrap();
    assert!(nominal.path_rmse < 1e-6, "nominal on its own path: {} m", nominal.path_rmse);
    // a small search budget (24 x 10) gets within a centimetre, inside the bounds
    assert!(s.result.fitted.path_rmse < 1e-2, "fitted {} m", s.result.fitted.path_rmse);
    for (n, f) in s.nominal_lengths.iter().zip(&s.fitted_lengths) {
        assert!(*f >= n * 0.9 - 1e-12 && *f <= n * 1.1 + 1e-12, "{f} outside {n} x (1 +- 0.1)");
    }
    assert!(s.mechanism_toml.unwrap().contains("femur"));
}
