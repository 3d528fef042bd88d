//! Every C3D file of the shared data, read by exodyn and compared with an independent reader
//! (ezc3d 1.7.2; the pure-Python `c3d` 0.6.0 package for the SGI/MIPS files ezc3d refuses).
//! Fixtures: `tests/data/c3d_reference/` (how they were made: its README.md).

#![allow(clippy::collapsible_if, clippy::collapsible_match)]

use exodyn_mocap::c3d::{C3dFile, read_c3d};
use exodyn_mocap::forceplate::{PlateOptions, all_plate_loads};
use serde_json::Value;
use std::path::PathBuf;

fn fixture_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/c3d_reference")
}

fn load(name: &str) -> Value {
    let text = std::fs::read_to_string(fixture_dir().join(name)).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn close(a: f64, b: f64, rel: f64, abs: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(a.abs()) + abs
}

/// Compares `ours` (file units) with a reference triple/row, `null` = gap.
fn check_row(what: &str, ours: &[f64], reference: &Value, rel: f64, abs: f64) -> usize {
    let r = reference.as_array().unwrap();
    assert_eq!(ours.len(), r.len(), "{what}: length");
    let mut bad = 0;
    for (i, (o, rv)) in ours.iter().zip(r).enumerate() {
        match rv.as_f64() {
            None => {
                if !o.is_nan() {
                    eprintln!("{what}[{i}]: reference gap, ours {o}");
                    bad += 1;
                }
            }
            Some(v) => {
                if !close(*o, v, rel, abs) {
                    eprintln!("{what}[{i}]: ours {o}, reference {v}");
                    bad += 1;
                }
            }
        }
    }
    bad
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array().unwrap().iter().map(|s| s.as_str().unwrap().trim().to_string()).collect()
}

/// Markers and residuals at the reference's frames (`skip_frames`: frame indices not compared).
fn check_markers(file: &str, f: &C3dFile, r: &Value, skip_frames: &[usize]) -> usize {
    let m = &f.trial.markers;
    let n = m.n_markers();
    let mut bad = 0;
    for (k, fr) in r["marker_frames"].as_array().unwrap().iter().enumerate() {
        let fi = fr.as_u64().unwrap() as usize;
        if skip_frames.contains(&fi) {
            continue;
        }
        for mk in 0..n {
            let p = m.get(fi, mk);
            // 7 significant digits in the fixture.
            bad += check_row(
                &format!("{file} frame {fi} marker {}", m.labels[mk]),
                &p,
                &r["markers"][k][mk],
                2e-6,
                1e-5,
            );
        }
        // Residuals: the c3d package's (low byte of the fourth word × |POINT:SCALE|), where
        // it reads the file; the fixture's own otherwise.
        let res_ref = match r["c3dpkg"]["residuals_at"].as_array() {
            Some(v) if !v.is_empty() => &v[k],
            _ => &r["residuals"][k],
        };
        for mk in 0..n {
            let ours = m.residuals[fi * n + mk];
            if r["markers"][k][mk][0].is_null() {
                // A gap in the reference: ours must be a gap too (checked above), residual −1.
                bad += usize::from(ours >= 0.0);
                continue;
            }
            match res_ref[mk].as_f64() {
                // admarche2.c3d stores 1.7e38 as the fourth real: the c3d package's int32 cast
                // overflows to a negative (invalid) word; ezc3d and exodyn keep the point with
                // residual 0.
                Some(v)
                    if v < 0.0 && ours == 0.0 && r["residuals"][k][mk].as_f64() == Some(0.0) => {}
                Some(v) if v < 0.0 => {
                    if ours >= 0.0 {
                        eprintln!(
                            "{file} frame {fi} marker {mk}: residual ours {ours}, reference invalid {v}"
                        );
                        bad += 1;
                    }
                }
                Some(v) => {
                    if !close(ours, v, 2e-6, 1e-5) {
                        eprintln!("{file} frame {fi} marker {mk}: residual ours {ours} ref {v}");
                        bad += 1;
                    }
                }
                None => {}
            }
            // ezc3d reads the two bytes the other way round: its "residual" is the camera
            // mask × |scale|. One set bit (one camera) cannot make a 3-D point, which is how the
            // low byte is known to be the residual (c3d.org manual; the c3d package; BTK).
            if r["reader"].as_str().is_some_and(|x| x.starts_with("ezc3d")) {
                if let Some(v) = r["residuals"][k][mk].as_f64().filter(|v| *v >= 0.0) {
                    let mask = f64::from(f.camera_masks[fi * n + mk]);
                    let scale = f
                        .parameters
                        .get("POINT", "SCALE")
                        .and_then(|q| q.float())
                        .unwrap_or(1.0)
                        .abs();
                    if !close(mask * scale, v, 2e-6, 1e-5) {
                        eprintln!(
                            "{file} frame {fi} marker {mk}: ezc3d residual {v}, our mask×scale {}",
                            mask * scale
                        );
                        bad += 1;
                    }
                }
            }
        }
    }
    bad
}

fn check_analogs(file: &str, f: &C3dFile, r: &Value) -> usize {
    let Some(samples) = r["analog_samples"].as_array() else { return 0 };
    if samples.is_empty() || r["analogs"][0].as_array().is_some_and(|x| x.is_empty()) {
        assert!(f.trial.analogs.as_ref().is_none_or(|a| a.n_samples == 0), "{file}: analogs");
        return 0;
    }
    let a = f.trial.analogs.as_ref().unwrap_or_else(|| panic!("{file}: no analogs"));
    let nch = a.labels.len();
    let mut bad = 0;
    for (k, s) in samples.iter().enumerate() {
        let s = s.as_u64().unwrap() as usize;
        let row = &a.values[s * nch..(s + 1) * nch];
        bad += check_row(&format!("{file} analog sample {s}"), row, &r["analogs"][k], 2e-6, 1e-6);
    }
    bad
}

/// Plate force, moment, COP and free moment against ezc3d (its conventions: no ZERO
/// subtraction, file units, moments about the surface centre).
fn check_plates(file: &str, f: &C3dFile, r: &Value) -> usize {
    let plates = r["plates"].as_array().unwrap();
    if plates.is_empty() {
        return 0;
    }
    let opts = PlateOptions { threshold_n: 20.0, subtract_zero: false };
    let (loads, _w) = all_plate_loads(&f.trial, &opts).unwrap();
    let lf = f.trial.to_metres();
    let mut bad = 0;
    for p in plates {
        let k = p["plate"].as_u64().unwrap() as usize;
        let l = &loads[k];
        let units = strings(&p["units"]);
        // ezc3d assumes moment channels in N·(point unit); where the file says otherwise,
        // its moments mix units and only forces are comparable.
        let moment_ok = f.trial.analogs.as_ref().is_some_and(|a| {
            let u = &a.units[f.trial.force_plates[k].channels[3]];
            l.plate_type == 3
                || exodyn_mocap::forceplate::moment_unit_to_nm(u)
                    .is_none_or(|x| (x - lf).abs() < 1e-12)
        });
        assert_eq!(units[2], f.trial.point_units.symbol(), "{file}: position unit");
        for (j, s) in p["samples"].as_array().unwrap().iter().enumerate() {
            let s = s.as_u64().unwrap() as usize;
            let what = format!("{file} plate {} sample {s}", k + 1);
            bad += check_row(&format!("{what} force"), &l.force_n[s], &p["force"][j], 1e-5, 1e-3);
            // Type 3 with a positive az0: ezc3d negates the whole ORIGIN, a and b included,
            // which mirrors the COP through the plate centre; exodyn keeps a, b (Kistler's
            // sensor offsets are positive) and only makes az0 negative. The foot markers
            // decide: see `type3_cop_lies_under_the_foot`.
            let mirrored = l.plate_type == 3 && f.trial.force_plates[k].origin[2] > 0.0;
            if !moment_ok || mirrored {
                continue;
            }
            let m: Vec<f64> = l.moment_nm[s].iter().map(|v| v / lf).collect();
            let fmag = l.force_n[s].iter().map(|v| v * v).sum::<f64>().sqrt();
            // Moments: 7 digits in the fixture, relative to the force × a plate size.
            bad += check_row(
                &format!("{what} moment"),
                &m,
                &p["moment"][j],
                1e-5,
                1e-4 * fmag.max(1.0) / lf * 1e-3,
            );
            if l.cop_m[s][0].is_nan() {
                continue; // below the 20 N threshold: exodyn leaves COP undefined
            }
            let cop: Vec<f64> = l.cop_m[s].iter().map(|v| v / lf).collect();
            bad += check_row(&format!("{what} cop"), &cop, &p["cop"][j], 1e-5, 1e-3 * 1e-3 / lf);
            let tz: Vec<f64> = l.free_moment_nm[s].iter().map(|v| v / lf).collect();
            bad += check_row(&format!("{what} tz"), &tz, &p["tz"][j], 1e-4, 1e-2 * 1e-3 / lf);
        }
    }
    bad
}

/// Frame count, rates, labels, markers, residuals, analogs and plates of every file.
#[test]
fn every_shared_c3d_file_matches_the_independent_reader() {
    let index = load("index.json");
    let entries = index.as_array().unwrap();
    assert_eq!(entries.len(), 38, "the shared data hold 38 C3D files");
    let mut total_bad = 0;
    let mut read = 0;
    for e in entries {
        let file = e["file"].as_str().unwrap();
        let Some(path) = exodyn_testdata::require(file) else { return };
        let r = load(e["fixture"].as_str().unwrap());
        let f = read_c3d(&path).unwrap_or_else(|err| panic!("{file}: {err}"));
        read += 1;
        let t = &f.trial;
        let mut bad = 0;
        match file {
            // Disputed files: see the tests below for which reading is right and why.
            "c3d-org-samples/sample_27/kyowadengyo.c3d" => continue,
            "btkdata/Input/C3DSamples/others/Analysis.c3d" => {
                // Analogs disputed (see `analysis_c3d_analog_offset`): compare them with the c3d
                // package; everything else with ezc3d.
                assert_eq!(t.markers.n_frames, r["frames"].as_u64().unwrap() as usize);
                assert_eq!(t.markers.labels, strings(&r["labels"]));
                bad += check_markers(file, &f, &r, &[]);
                bad += check_analogs(file, &f, &r["c3dpkg"]);
            }
            "c3d-org-samples/sample_28/type1.C3D" => {
                // ezc3d ignores the 6 analog values per frame of this file; compare with the
                // c3d package instead (all frames it gives).
                let c = &r["c3dpkg"];
                assert_eq!(t.markers.n_frames, c["frames"].as_u64().unwrap() as usize);
                assert_eq!(t.markers.labels, strings(&c["labels"]));
                bad += check_markers(file, &f, c, &[]);
                bad += check_analogs(file, &f, c);
                // ezc3d's first frame is still right.
                bad += check_markers(file, &f, &r, &[148, 295]);
            }
            _ => {
                assert_eq!(
                    t.markers.n_frames,
                    r["frames"].as_u64().unwrap() as usize,
                    "{file}: frames"
                );
                assert_eq!(
                    t.first_frame,
                    r["first_frame"].as_u64().unwrap() as usize,
                    "{file}: first frame"
                );
                assert!(
                    close(t.rate_hz, r["rate_hz"].as_f64().unwrap(), 1e-6, 0.0),
                    "{file}: rate"
                );
                // The c3d package lists every label stored, also beyond POINT:USED.
                let mut rl = strings(&r["labels"]);
                rl.truncate(t.markers.n_markers());
                assert_eq!(t.markers.labels, rl, "{file}: labels");
                let alabels = t.analogs.as_ref().map(|a| a.labels.clone()).unwrap_or_default();
                let mut ral = strings(&r["analog_labels"]);
                ral.truncate(alabels.len());
                assert_eq!(alabels, ral, "{file}: analog labels");
                if let (Some(a), Some(rate)) = (&t.analogs, r["analog_rate_hz"].as_f64()) {
                    assert!(
                        close(a.rate_hz, rate, 1e-6, 0.0),
                        "{file}: analog rate {} vs {rate}",
                        a.rate_hz
                    );
                }
                bad += check_markers(file, &f, &r, &[]);
                bad += check_analogs(file, &f, &r);
                bad += check_plates(file, &f, &r);
            }
        }
        if bad > 0 {
            eprintln!("{file}: {bad} values differ");
        }
        total_bad += bad;
    }
    assert_eq!(read, 38);
    assert_eq!(total_bad, 0, "values differ from the reference (see stderr)");
}

/// Centre of pressure at the plate's peak vertical force, against the foot markers at that
/// frame: with exodyn's type-3 ORIGIN convention the COP lies under a foot (within 10 cm of
/// its heel or toe marker); ezc3d's mirrored COP (fixture) lies farther from every foot
/// marker. Files: the two c3d.org type-3 files whose az0 is positive.
#[test]
fn type3_cop_lies_under_the_foot() {
    let cases = [
        ("c3d-org-samples/sample_26/Capture0002.c3d", ["r_heel", "r_toe", "l_heel", "l_toe"]),
        (
            "c3d-org-samples/sample_26/Walking_Hybrid_1_1.c3d",
            ["R_HEEL", "R_MT_1", "L_HEEL", "L_MT_1"],
        ),
    ];
    for (file, feet) in cases {
        let Some(path) = exodyn_testdata::require(file) else { return };
        let f = read_c3d(&path).unwrap();
        let t = &f.trial;
        let r = load(&format!("{}.json", file.replace('/', "__").replace(' ', "_")));
        let opts = PlateOptions { threshold_n: 20.0, subtract_zero: false };
        let (loads, _) = all_plate_loads(t, &opts).unwrap();
        let lf = t.to_metres();
        let spf = t.analogs.as_ref().unwrap().n_samples / t.markers.n_frames;
        for (k, l) in loads.iter().enumerate() {
            assert!(t.force_plates[k].origin[2] > 0.0);
            let (peak, _) = l
                .force_n
                .iter()
                .enumerate()
                .fold((0, 0.0), |b, (i, f)| if f[2].abs() > b.1 { (i, f[2].abs()) } else { b });
            let frame = peak / spf;
            let dist = |c: [f64; 3]| {
                feet.iter()
                    .map(|n| {
                        let p = t.markers.get(frame, t.markers.index_of(n).unwrap());
                        ((p[0] * lf - c[0]).powi(2) + (p[1] * lf - c[1]).powi(2)).sqrt()
                    })
                    .fold(f64::INFINITY, f64::min)
            };
            let ours = dist(l.cop_m[peak]);
            // ezc3d's COP at the same sample (the fixture stores the peak-Fz sample).
            let p = &r["plates"][k];
            let j = p["samples"]
                .as_array()
                .unwrap()
                .iter()
                .position(|s| s.as_u64() == Some(peak as u64))
                .unwrap();
            let ez: Vec<f64> = (0..3).map(|i| p["cop"][j][i].as_f64().unwrap() * lf).collect();
            let theirs = dist([ez[0], ez[1], ez[2]]);
            eprintln!(
                "{file} plate {}: nearest foot marker {ours:.3} m (exodyn), {theirs:.3} m (ezc3d)",
                k + 1
            );
            assert!(
                ours < 0.10,
                "{file} plate {}: COP {ours} m from the nearest foot marker",
                k + 1
            );
            assert!(theirs > ours + 0.05);
        }
    }
}
