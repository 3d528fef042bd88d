//! `segment_angles` as a library call: a triad turning about the lab's vertical by a known
//! angle per frame gives exactly that angle (XYZ: (0, 0, θ)); the Plug-in Gait trial's angles
//! equal scipy's (`crates/cli/tests/data/angles_pig_scipy.csv`, the fixture of the CLI test).

use exodyn_pipeline::segment_angles::{AnglesOptions, angle_definitions, segment_angles};

fn sto_rows(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let body = text.split("endheader").nth(1).unwrap();
    let mut lines = body.lines().filter(|l| !l.trim().is_empty());
    let cols = lines.next().unwrap().split('\t').map(String::from).collect();
    (
        cols,
        lines
            .map(|l| l.split('\t').map(|v| v.trim().parse().unwrap_or(f64::NAN)).collect())
            .collect(),
    )
}

#[test]
fn a_triad_turning_about_the_vertical_gives_its_angle() {
    let d = std::env::temp_dir().join(format!("exodyn-pipeline-angles-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let trc = d.join("turn.trc");
    let th = |f: usize| -0.5 + 0.3 * f as f64;
    let mut t = String::from(
        "PathFileType\t4\t(X/Y/Z)\tturn.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n100\t100\t5\t3\tmm\t100\t1\t5\nFrame#\tTime\tO\t\t\tA\t\t\tP\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\n",
    );
    for f in 0..5 {
        let (c, s) = (th(f).cos(), th(f).sin());
        // all coordinates off zero (a TRC's 0,0,0 is a missing marker)
        let (o, a, p) = (
            [500.0, 400.0, 300.0],
            [500.0, 400.0, 400.0],
            [500.0 + 100.0 * c, 400.0 + 100.0 * s, 300.0],
        );
        t.push_str(&format!(
            "{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\n",
            f + 1,
            f as f64 / 100.0,
            o[0],
            o[1],
            o[2],
            a[0],
            a[1],
            a[2],
            p[0],
            p[1],
            p[2]
        ));
    }
    std::fs::write(&trc, t).unwrap();
    let defs = d.join("defs.toml");
    std::fs::write(
        &defs,
        "[[segment]]\nname = \"shank\"\norigin = [\"O\"]\naxis = [\"A\"]\nplane = [\"P\"]\nprimary = \"z\"\nsecondary = \"x\"\n\n[[angle]]\nname = \"turn\"\nsegment = \"shank\"\nreference = \"lab\"\n",
    )
    .unwrap();
    let set = angle_definitions(defs.to_str().unwrap(), Some("XYZ")).unwrap();
    let (trial, _) = exodyn_pipeline::gait_step::read_any_trial(&trc).unwrap();
    let r = segment_angles(
        set,
        &trial,
        &AnglesOptions {
            trial: trc.clone(),
            segments: defs.to_str().unwrap().into(),
            vertical: Some("z".into()),
            fill_gaps: 0,
            filter_hz: None,
        },
    )
    .unwrap();
    assert_eq!(r.frames, 5);
    let (cols, rows) = sto_rows(&r.sto);
    assert_eq!(cols, ["time", "turn_1_x", "turn_2_y", "turn_3_z"]);
    for (f, row) in rows.iter().enumerate() {
        assert!(row[1].abs() < 1e-9 && row[2].abs() < 1e-9, "{row:?}");
        assert!((row[3] - th(f).to_degrees()).abs() < 1e-9, "{} vs {}", row[3], th(f).to_degrees());
    }
}

#[test]
fn plug_in_gait_angles_equal_scipy() {
    let Some(c3d) = exodyn_testdata::require("btkdata/Input/C3DSamples/PiG/PiG_Motion3_FF.c3d")
    else {
        return;
    };
    let fixture = format!("{}/../cli/tests/data/angles_pig_scipy.csv", env!("CARGO_MANIFEST_DIR"));
    let reference = std::fs::read_to_string(fixture).unwrap();
    let (trial, _) = exodyn_pipeline::gait_step::read_any_trial(&c3d).unwrap();
    let r = segment_angles(
        angle_definitions("pig", Some("ZXY")).unwrap(),
        &trial,
        &AnglesOptions {
            trial: c3d.clone(),
            segments: "pig".into(),
            vertical: None,
            fill_gaps: 0,
            filter_hz: None,
        },
    )
    .unwrap();
    let (cols, rows) = sto_rows(&r.sto);
    let (mut compared, mut worst) = (0, 0.0f64);
    for line in reference.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f[3] != "ZXY" {
            continue;
        }
        let frame: usize = f[0].parse().unwrap();
        for (k, axis) in ["z", "x", "y"].iter().enumerate() {
            let name = format!("{}_{}_{axis}", f[2], k + 1);
            let c = cols.iter().position(|x| *x == name).unwrap_or_else(|| panic!("{name}"));
            let want: f64 = f[4 + k].parse().unwrap();
            let mut d = (rows[frame][c].to_radians() - want).abs();
            d = d.min((d - std::f64::consts::TAU).abs());
            worst = worst.max(d);
            compared += 1;
        }
    }
    assert!(compared > 50, "{compared}");
    assert!(worst < 1e-9, "{worst} rad");
}
