//! `exodyn analyze` writes the same bytes before and after its analysis moved out of the CLI
//! into `exodyn-pipeline` (issue 19), on the shared trials, over every model path: the sagittal
//! leg model (a C3D with plates and `--report`; a TRC with an OpenSim GRF file), the 3-D preset
//! scaled from a static trial, the scaled preset given back as a `.toml`, and an OpenSim `.osim`
//! with its IK setup.
//!
//! The fixture `tests/fixtures/analyze_identity.sha256` holds the SHA-256 of every output file
//! and of the run's stdout and stderr, captured with the CLI as it was before the move (commit
//! "cli: fixture of analyze's output hashes before the move"). Before hashing, a text is
//! normalised in exactly three ways, and nothing else is changed:
//! - lines holding the command line (`command_line` in STO headers and JSON, `command line` in
//!   report.html) are dropped: the binary's path is in it;
//! - the test's output folder is replaced by `<OUT>` (stdout and report.html name it);
//! - the shared data folder is replaced by `<DATA>` (provenance names the inputs).
//!
//! A deliberate change of analyze's outputs regenerates the fixture:
//! `EXODYN_WRITE_ANALYZE_HASHES=1 cargo test -p exodyn-cli --test analyze_identity`, and the
//! commit says why the bytes changed.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("exodyn-identity-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The text with the command-line lines dropped and each `(folder, name)` of `subs` replaced.
fn normalise(text: &str, subs: &[(String, &str)]) -> String {
    let mut s = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        if line.contains("command_line") || line.contains("command line") {
            continue;
        }
        let mut line = line.to_string();
        for (from, to) in subs {
            line = line.replace(from.as_str(), to);
        }
        s.push_str(&line);
    }
    s
}

/// Runs `exodyn analyze` with `args` into a fresh folder; the hashes of its files (sorted by
/// name), stdout and stderr, as `case/name sha256` lines. Also returns the folder.
/// `subs`: further `(folder, name)` replacements beside `<OUT>` and `<DATA>`.
fn run_case(
    case: &str,
    args: &[&std::ffi::OsStr],
    data: &Path,
    subs: &[(String, &str)],
) -> (String, PathBuf) {
    let out = tmp(case);
    let r = Command::new(env!("CARGO_BIN_EXE_exodyn"))
        .arg("analyze")
        .args(args)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(0), "{case}: {}", String::from_utf8_lossy(&r.stderr));
    let mut names: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut lines = String::new();
    let mut all_subs =
        vec![(out.display().to_string(), "<OUT>"), (data.display().to_string(), "<DATA>")];
    all_subs.extend(subs.iter().cloned());
    let hash = |bytes: &[u8]| {
        let text = String::from_utf8_lossy(bytes);
        exodyn_report::provenance::sha256_hex(normalise(&text, &all_subs).as_bytes())
    };
    for name in &names {
        let bytes = std::fs::read(out.join(name)).unwrap();
        writeln!(lines, "{case}/{name} {}", hash(&bytes)).unwrap();
    }
    writeln!(lines, "{case}/<stdout> {}", hash(&r.stdout)).unwrap();
    writeln!(lines, "{case}/<stderr> {}", hash(&r.stderr)).unwrap();
    (lines, out)
}

#[test]
fn analyze_output_is_byte_identical_to_before_the_move() {
    let Some(data) = exodyn_testdata::data_dir() else {
        eprintln!("skipped: shared data not found");
        return;
    };
    let need = [
        "c3d-org-samples/sample_00/Motion Analysis Corporation/Walk1.c3d",
        "opensim-gait2354/subject01_walk1.trc",
        "btkdata/Input/C3DSamples/PiG/PiG_Motion3_FF.c3d",
    ];
    if need.iter().any(|n| exodyn_testdata::require(n).is_none()) {
        return;
    }
    let p = |rel: &str| data.join(rel).into_os_string();
    let os = |s: &str| std::ffi::OsString::from(s);
    let mut all = String::new();
    let cases: Vec<(&str, Vec<std::ffi::OsString>)> = vec![
        (
            "sagittal_c3d",
            vec![
                p(need[0]),
                os("--mass"),
                os("70"),
                os("--height"),
                os("1.75"),
                os("--report"),
            ],
        ),
        (
            "sagittal_trc_grf",
            vec![
                p(need[1]),
                os("--grf"),
                p("opensim-gait2354/subject01_walk1_grf.mot"),
                os("--mass"),
                os("72.6"),
                os("--height"),
                os("1.8"),
                os("--heel"),
                os("L.Heel,R.Heel"),
                os("--toe"),
                os("L.Toe.Tip,R.Toe.Tip"),
                os("--pelvis"),
                os("V.Sacral"),
            ],
        ),
        (
            "osim",
            vec![
                p(need[1]),
                os("--grf"),
                p("opensim-gait2354/subject01_walk1_grf.mot"),
                os("--model"),
                p("opensim-gait2354/OutputReference/subject01_simbody.osim"),
                os("--ik-setup"),
                p("opensim-gait2354/subject01_Setup_IK.xml"),
                os("--mass"),
                os("72.6"),
                os("--height"),
                os("1.8"),
                os("--heel"),
                os("L.Heel,R.Heel"),
                os("--toe"),
                os("L.Toe.Tip,R.Toe.Tip"),
                os("--pelvis"),
                os("V.Sacral"),
            ],
        ),
        (
            "lower_body_3d_static",
            vec![
                p(need[2]),
                os("--model"),
                os("lower_body_3d"),
                os("--mass"),
                os("74"),
                os("--height"),
                os("1.76"),
                os("--static"),
                p("btkdata/Input/C3DSamples/PiG/PiG_Calibration3_FF.c3d"),
            ],
        ),
    ];
    let mut scaled = None;
    for (case, args) in &cases {
        let args: Vec<&std::ffi::OsStr> = args.iter().map(|a| a.as_os_str()).collect();
        let (lines, out) = run_case(case, &args, &data, &[]);
        all.push_str(&lines);
        if *case == "lower_body_3d_static" {
            scaled = Some(out.join("lower_body_3d_scaled.toml"));
        }
    }
    // The scaled preset given back as a model file: the 3-D path with the model as given (its
    // folder, which differs per run, normalised to `<MODEL>`).
    let model_dir = tmp("given_model");
    let model = model_dir.join("subject.toml");
    std::fs::copy(scaled.unwrap(), &model).unwrap();
    let (lines, _) = run_case(
        "lower_body_3d_given_toml",
        &[
            p(need[2]).as_os_str(),
            os("--model").as_os_str(),
            model.as_os_str(),
            os("--mass").as_os_str(),
            os("74").as_os_str(),
            os("--height").as_os_str(),
            os("1.76").as_os_str(),
        ],
        &data,
        &[(model_dir.display().to_string(), "<MODEL>")],
    );
    all.push_str(&lines);
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/analyze_identity.sha256");
    if std::env::var_os("EXODYN_WRITE_ANALYZE_HASHES").is_some() {
        std::fs::create_dir_all(fixture.parent().unwrap()).unwrap();
        std::fs::write(&fixture, &all).unwrap();
        eprintln!("wrote {}", fixture.display());
        return;
    }
    let want = std::fs::read_to_string(&fixture).unwrap();
    let (want, got): (Vec<&str>, Vec<&str>) = (want.lines().collect(), all.lines().collect());
    let differ: Vec<String> = want
        .iter()
        .zip(&got)
        .filter(|(a, b)| a != b)
        .map(|(a, b)| format!("before: {a}\n after: {b}"))
        .collect();
    assert!(
        differ.is_empty() && want.len() == got.len(),
        "analyze outputs changed ({} vs {} entries):\n{}",
        want.len(),
        got.len(),
        differ.join("\n")
    );
}
