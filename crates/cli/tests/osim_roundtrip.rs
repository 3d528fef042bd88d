//! OpenSim round trips, checked against OpenSim 4.6 fixtures made outside the repository by
//! `tests/data/make_osim_roundtrip_fixture.py` (the scaled model) and
//! `tests/data/make_opensim_id_roundtrip_fixture.py` (IK and ID of the converted trial); the
//! scripts say how they were run. Set `EXODYN_ROUNDTRIP_OUT=DIR` to keep the files these tests
//! write (the fixture scripts read them).
//!
//! 1. `exodyn scale -o subject.osim` writes OpenSim XML: OpenSim 4.6 opens it and its marker
//!    positions in the default pose equal exodyn's within 1e-9 m, its bodies' mass properties
//!    exodyn's within 1e-12 (relative).
//! 2. OpenSim's gait2354 walking trial (y up, markers and two plates) is turned into a z-up
//!    Vicon-style C3D walking along −y (on a treadmill: `--forward -y`); `convert --frame
//!    opensim` gives back the TRC, and
//!    `grf --frame opensim --external-loads` the plates' loads and the ExternalLoads XML.
//!    OpenSim's IK on that TRC and OpenSim's ID on its XML (fixture) agree with `exodyn id
//!    --setup` (OpenSim's own setup file of that run) within 0.01 N·m.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use exodyn_mocap::c3d::write_c3d_bytes;
use exodyn_mocap::{Analogs, ForcePlate, LengthUnit, Markers, Trial, read_sto, read_trc};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");
const KINETICS_DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../kinetics/tests/data");

fn exodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_exodyn")).args(args).output().unwrap()
}

fn ok(o: &Output) -> String {
    assert_eq!(
        o.status.code(),
        Some(0),
        "stdout: {}\nstderr: {}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn dir(tag: &str) -> PathBuf {
    let d = match std::env::var_os("EXODYN_ROUNDTRIP_OUT") {
        Some(base) => PathBuf::from(base).join(tag),
        None => std::env::temp_dir().join(format!("exodyn-roundtrip-{tag}-{}", std::process::id())),
    };
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn json(path: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn v3(v: &serde_json::Value) -> [f64; 3] {
    [v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap()]
}

#[test]
fn scaled_osim_opens_in_opensim_with_exodyns_marker_positions() {
    let Some(setup) = exodyn_testdata::require("opensim-gait2354/subject01_Setup_Scale.xml") else {
        return;
    };
    let model = exodyn_testdata::require("opensim-gait2354/Models/gait2354_simbody.osim").unwrap();
    let d = dir("scale");
    let out = d.join("s1.osim");
    let markers = format!("{KINETICS_DATA}/gait2354_scale_markers.xml");
    ok(&exodyn(&[
        "scale",
        "--setup",
        s(&setup),
        "--model",
        s(&model),
        "--markers",
        &markers,
        "-o",
        s(&out),
    ]));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("<OpenSimDocument Version=\"40000\">"), "not OpenSim XML");
    let fixture = json(&format!("{DATA}/osim_scaled_opensim46.json"));
    let sha = exodyn_report::provenance::sha256_hex(
        text.split_once("-->").map_or(text.as_bytes(), |(_, b)| b.as_bytes()),
    );
    if fixture["model_body_sha256"].as_str() != Some(sha.as_str()) {
        eprintln!(
            "note: the written model differs from the one OpenSim read for the fixture (regenerate with make_osim_roundtrip_fixture.py if the writer changed on purpose)"
        );
    }
    // exodyn's own positions: the written file read back, in the default pose
    let back = exodyn_model::osim::read(&out).unwrap();
    let pose: Vec<(String, f64)> =
        back.coordinates.iter().map(|c| (c.name.clone(), c.default_value)).collect();
    let posed = exodyn_kinetics::scale_factors::PosedModel::new(&back.spec, &pose).unwrap();
    let want = fixture["markers"].as_object().unwrap();
    assert_eq!(want.len(), back.spec.frames.len());
    let mut worst = 0.0f64;
    for (name, p) in want {
        let got =
            posed.position(name).unwrap_or_else(|| panic!("marker {name} not in exodyn's model"));
        let p = v3(p);
        for i in 0..3 {
            worst = worst.max((got[i] - p[i]).abs());
        }
    }
    eprintln!(
        "markers: {} in the default pose, worst |exodyn − OpenSim 4.6| = {worst:.2e} m",
        want.len()
    );
    assert!(worst <= 1e-9, "marker positions differ by {worst:e} m");
    // a pose that moves every coordinate (custom-joint functions, offset-frame rotations)
    let moved: Vec<(String, f64)> = fixture["pose"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(k, v)| (k.clone(), v.as_f64().unwrap()))
        .collect();
    assert_eq!(moved.len(), back.coordinates.len());
    let posed_moved = exodyn_kinetics::scale_factors::PosedModel::new(&back.spec, &moved).unwrap();
    let mut worst_moved = 0.0f64;
    for (name, p) in fixture["posed_markers"].as_object().unwrap() {
        let got = posed_moved.position(name).unwrap();
        let p = v3(p);
        for i in 0..3 {
            worst_moved = worst_moved.max((got[i] - p[i]).abs());
        }
    }
    eprintln!(
        "markers in a pose moving all {} coordinates: worst {worst_moved:.2e} m",
        moved.len()
    );
    assert!(worst_moved <= 1e-9, "posed marker positions differ by {worst_moved:e} m");
    // the TOML output of the same run: the same positions
    let toml = d.join("s1_toml.toml");
    ok(&exodyn(&[
        "scale",
        "--setup",
        s(&setup),
        "--model",
        s(&model),
        "--markers",
        &markers,
        "-o",
        s(&toml),
    ]));
    let spec = exodyn_model::format::toml::parse(&std::fs::read_to_string(&toml).unwrap(), &toml)
        .unwrap()
        .spec;
    let posed_toml = exodyn_kinetics::scale_factors::PosedModel::new(&spec, &pose).unwrap();
    for name in want.keys() {
        let (a, b) = (posed.position(name).unwrap(), posed_toml.position(name).unwrap());
        assert!((a - b).norm() <= 1e-12, "{name}: .osim and .toml outputs differ");
    }
    // mass properties
    let bodies = fixture["bodies"].as_object().unwrap();
    assert_eq!(bodies.len(), back.spec.segments.len());
    let mut worst_rel = 0.0f64;
    for seg in &back.spec.segments {
        let b = &bodies[&seg.name];
        let i = &seg.inertia;
        let ours = [
            seg.mass,
            seg.com.x,
            seg.com.y,
            seg.com.z,
            i[(0, 0)],
            i[(1, 1)],
            i[(2, 2)],
            i[(0, 1)],
            i[(0, 2)],
            i[(1, 2)],
        ];
        let mut theirs = vec![b["mass"].as_f64().unwrap()];
        theirs.extend(v3(&b["com"]));
        theirs.extend(b["inertia"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()));
        for (x, y) in ours.iter().zip(&theirs) {
            worst_rel = worst_rel.max((x - y).abs() / y.abs().max(1e-3));
        }
    }
    let total: f64 = back.spec.segments.iter().map(|s| s.mass).sum();
    assert!((total - fixture["total_mass"].as_f64().unwrap()).abs() < 1e-12);
    eprintln!(
        "bodies: {} , worst relative mass-property difference {worst_rel:.1e}; total {total} kg",
        bodies.len()
    );
    assert!(worst_rel <= 1e-12, "mass properties differ by {worst_rel:e}");
    let coords: Vec<&str> =
        fixture["coordinates"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
    let ours: Vec<&str> = back.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(coords, ours, "OpenSim's coordinate order");
}

/// OpenSim lab (x forward, y up, z right) → a Vicon-style lab, z up, walking along −y:
/// `p_v = (−z, −x, y)`.
fn to_vicon(p: [f64; 3]) -> [f64; 3] {
    [-p[2], -p[0], p[1]]
}

/// OpenSim's walking trial (TRC + GRF .mot, y up) as a z-up C3D with two type-2 plates whose
/// analog channels reproduce the .mot's forces, centres of pressure and vertical free moments.
fn zup_c3d(d: &Path) -> Option<PathBuf> {
    let trc = exodyn_testdata::require("opensim-gait2354/subject01_walk1.trc")?;
    let mot = exodyn_testdata::require("opensim-gait2354/subject01_walk1_grf.mot")?;
    let (t, _) = read_trc(&trc).unwrap();
    assert_eq!(t.point_units, LengthUnit::Millimetre);
    let mut markers = t.markers.clone();
    for p in markers.xyz.chunks_exact_mut(3) {
        p.copy_from_slice(&to_vicon([p[0], p[1], p[2]]));
    }
    let g = read_sto(&mot).unwrap();
    let spf = 10; // 600 Hz analogs for 60 Hz frames
    let n = markers.n_frames * spf;
    let col = |name: &str| g.column_by_name(name).unwrap_or_else(|| panic!("{name}"));
    let mut plates = Vec::new();
    let mut values = vec![0.0; n * 12];
    for (k, prefix) in ["", "1_"].iter().enumerate() {
        let f: Vec<[f64; 3]> = (0..g.n_rows())
            .map(|r| ["x", "y", "z"].map(|a| col(&format!("{prefix}ground_force_v{a}"))[r]))
            .collect();
        let cop: Vec<[f64; 3]> = (0..g.n_rows())
            .map(|r| ["x", "y", "z"].map(|a| col(&format!("{prefix}ground_force_p{a}"))[r]))
            .collect();
        let ty = col(&format!("{prefix}ground_torque_y"));
        // plate centre under the loaded COPs, surface at the COP height, 400 × 600 mm
        let loaded: Vec<usize> = (0..f.len()).filter(|&r| f[r][1] > 20.0).collect();
        let mut c = [0.0; 3];
        for &r in &loaded {
            let p = to_vicon(cop[r]);
            for i in 0..3 {
                c[i] += p[i] * 1e3 / loaded.len() as f64;
            }
        }
        let (a, b) = (200.0, 300.0);
        let corners = [
            [c[0] + a, c[1] - b, c[2]],
            [c[0] - a, c[1] - b, c[2]],
            [c[0] - a, c[1] + b, c[2]],
            [c[0] + a, c[1] + b, c[2]],
        ];
        // plate axes: x̂ = +X, ŷ = −Y, ẑ = −Z (lab); transducer at the surface centre
        for smp in 0..n {
            let r = smp.min(f.len() - 1);
            let fv = to_vicon(f[r]);
            let fp = [fv[0], -fv[1], -fv[2]];
            let pv = to_vicon(cop[r]);
            let rp = [pv[0] - c[0] * 1e-3, -(pv[1] - c[1] * 1e-3), 0.0];
            let tz = -ty[r]; // free moment along ẑ = −Z
            let m = [
                rp[1] * fp[2] - rp[2] * fp[1],
                rp[2] * fp[0] - rp[0] * fp[2],
                rp[0] * fp[1] - rp[1] * fp[0] + tz,
            ];
            let row = &mut values[smp * 12 + k * 6..smp * 12 + k * 6 + 6];
            row.copy_from_slice(&[fp[0], fp[1], fp[2], m[0] * 1e3, m[1] * 1e3, m[2] * 1e3]);
        }
        plates.push(ForcePlate {
            plate_type: 2,
            corners,
            origin: [0.0, 0.0, 0.0],
            channels: (k * 6..k * 6 + 6).collect(),
            cal_matrix: vec![],
            zero: None,
        });
    }
    let labels: Vec<String> = (1..=2)
        .flat_map(|k| ["Fx", "Fy", "Fz", "Mx", "My", "Mz"].map(|c| format!("{c}{k}")))
        .collect();
    let units =
        (0..2).flat_map(|_| ["N", "N", "N", "Nmm", "Nmm", "Nmm"].map(String::from)).collect();
    let trial = Trial {
        rate_hz: t.rate_hz,
        first_frame: 1,
        point_units: LengthUnit::Millimetre,
        markers: Markers { residuals: Vec::new(), ..markers },
        analogs: Some(Analogs {
            labels,
            units,
            rate_hz: t.rate_hz * spf as f64,
            values,
            n_samples: n,
        }),
        force_plates: plates,
        events: vec![],
        subject: vec![],
    };
    let path = d.join("walk_zup.c3d");
    std::fs::write(&path, write_c3d_bytes(&trial, None).unwrap()).unwrap();
    Some(path)
}

#[test]
fn zup_trial_round_trips_through_opensim_id() {
    let d = dir("id");
    let Some(c3d) = zup_c3d(&d) else { return };
    // markers: back in OpenSim's frame, as the original TRC
    let trc = d.join("walk.trc");
    // the subject walks on a treadmill (the pelvis stays within 0.03 m): detection refuses,
    // naming --forward
    let refused = exodyn(&["convert", s(&c3d), s(&trc), "--frame", "opensim"]);
    assert_eq!(refused.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--forward"));
    let say = ok(&exodyn(&["convert", s(&c3d), s(&trc), "--frame", "opensim", "--forward=-y"]));
    assert!(
        say.contains("x = lab -y") && say.contains("y = lab +z") && say.contains("z = lab -x"),
        "{say}"
    );
    let (back, meta) = read_trc(&trc).unwrap();
    let orig = exodyn_testdata::require("opensim-gait2354/subject01_walk1.trc").unwrap();
    let (orig, _) = read_trc(&orig).unwrap();
    assert_eq!(back.markers.labels, orig.markers.labels);
    assert_eq!(meta.start_time_s, 0.0);
    let mut worst = 0.0f64;
    for (a, b) in back.markers.xyz.iter().zip(&orig.markers.xyz) {
        if a.is_finite() || b.is_finite() {
            worst = worst.max((a - b).abs());
        }
    }
    eprintln!("converted TRC vs OpenSim's original: worst {worst:.2e} mm");
    assert!(worst < 1e-3, "{worst} mm"); // C3D stores float32 coordinates
    // `convert X.c3d out.csv --markers …` wrote the analogs: now the markers asked for
    let csv = d.join("asis.csv");
    ok(&exodyn(&["convert", s(&c3d), s(&csv), "--markers", "R.ASIS,L.ASIS"]));
    let head = std::fs::read_to_string(&csv).unwrap();
    let head = head.lines().next().unwrap();
    assert!(
        head.contains("R.ASIS_x") && head.contains("L.ASIS_z") && !head.contains("Fx1"),
        "{head}"
    );
    // plates: OpenSim frame, ExternalLoads XML
    let grf = d.join("walk_grf.mot");
    let xml = d.join("walk_grf.xml");
    let say = ok(&exodyn(&[
        "grf",
        s(&c3d),
        "-o",
        s(&grf),
        "--frame",
        "opensim",
        "--external-loads",
        s(&xml),
        "--apply",
        "calcn_r=plate1",
        "--apply",
        "calcn_l=plate2",
        "--forward=-y",
    ]));
    assert!(say.contains("x = lab -y"), "{say}");
    let ours = read_sto(&grf).unwrap();
    let g =
        read_sto(&exodyn_testdata::require("opensim-gait2354/subject01_walk1_grf.mot").unwrap())
            .unwrap();
    let mut worst_f = 0.0f64;
    let mut worst_p = 0.0f64;
    for (k, prefix) in ["", "1_"].iter().enumerate() {
        for r in 0..g.n_rows() {
            let fy = g.column_by_name(&format!("{prefix}ground_force_vy")).unwrap()[r];
            if fy < 25.0 {
                continue;
            }
            for a in ["x", "y", "z"] {
                let want = g.column_by_name(&format!("{prefix}ground_force_v{a}")).unwrap()[r];
                let got = ours.column_by_name(&format!("plate{}_force_v{a}", k + 1)).unwrap()[r];
                worst_f = worst_f.max((got - want).abs());
                let want = g.column_by_name(&format!("{prefix}ground_force_p{a}")).unwrap()[r];
                let got = ours.column_by_name(&format!("plate{}_force_p{a}", k + 1)).unwrap()[r];
                worst_p = worst_p.max((got - want).abs());
            }
        }
    }
    eprintln!(
        "grf --frame opensim vs OpenSim's .mot (loaded rows): force {worst_f:.1e} N, COP {worst_p:.1e} m"
    );
    assert!(worst_f < 1e-2 && worst_p < 1e-5, "force {worst_f} N, COP {worst_p} m");
    let text = std::fs::read_to_string(&xml).unwrap();
    assert!(text.contains("<datafile>walk_grf.mot</datafile>"), "{text}");
    // OpenSim's IK of walk.trc and OpenSim's ID on walk_grf.xml (fixture) against exodyn id
    // run from the very setup file OpenSim's ID tool printed for that run
    let model = exodyn_testdata::require("opensim-gait2354/OutputReference/subject01_simbody.osim")
        .unwrap();
    std::fs::copy(&model, d.join("subject01_simbody.osim")).unwrap();
    std::fs::copy(format!("{DATA}/roundtrip_walk_ik_opensim46.mot"), d.join("walk_ik.mot"))
        .unwrap();
    std::fs::copy(format!("{DATA}/roundtrip_setup_id_opensim46.xml"), d.join("setup_id.xml"))
        .unwrap();
    let out = d.join("exodyn_id.sto");
    ok(&exodyn(&["id", "--setup", s(&d.join("setup_id.xml")), "--opensim-compat", "-o", s(&out)]));
    let ours = read_sto(&out).unwrap();
    let theirs = read_sto(Path::new(&format!("{DATA}/roundtrip_id_opensim46.sto"))).unwrap();
    // OpenSim 4.6 lists the columns in its multibody order, exodyn (as the OpenSim 4.0
    // reference of the shared data) in coordinate order: compare by name
    let (mut a, mut b) = (ours.columns.clone(), theirs.columns.clone());
    a.sort();
    b.sort();
    assert_eq!(a, b);
    assert_eq!(ours.n_rows(), theirs.n_rows());
    for (x, y) in ours.time.iter().zip(&theirs.time) {
        assert!((x - y).abs() < 1e-6, "times {x} and {y}");
    }
    let mut worst = (0.0f64, String::new());
    for name in &theirs.columns {
        let a = ours.column_by_name(name).unwrap();
        let b = theirs.column_by_name(name).unwrap();
        for (x, y) in a.iter().zip(&b) {
            if (x - y).abs() > worst.0 {
                worst = ((x - y).abs(), name.clone());
            }
        }
    }
    eprintln!(
        "exodyn id --setup vs OpenSim 4.6 ID on the round-tripped files: {} rows × {} columns, worst {:.2e} ({})",
        ours.n_rows(),
        ours.columns.len(),
        worst.0,
        worst.1
    );
    assert!(worst.0 <= 0.01, "{} differs by {}", worst.1, worst.0);
}
