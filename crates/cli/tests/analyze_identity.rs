//! `exodyn analyze` writes the same bytes before and after its analysis moved out of the CLI
//! into `exodyn-pipeline` (issue 19), on the shared trials, over every model path: the sagittal
//! leg model (a C3D with plates and `--report`; a TRC with an OpenSim GRF file), the 3-D preset
//! scaled from a static trial, the scaled preset given back as a `.toml`, and an OpenSim `.osim`
//! with its IK setup.
//!
//! The fixture `tests/fixtures/analyze_identity.sha256` holds the SHA-256 of every output file
//! and of each run's stdout and stderr, as the CLI binary built before the move (at commit
//! 256d070, the parent of the move) wrote them when run by this test
//! (`EXODYN_IDENTITY_BIN=/path/to/that/exodyn EXODYN_WRITE_ANALYZE_HASHES=1 cargo test -p
//! exodyn-cli --test analyze_identity`). Nothing is normalised or left out: every run's command
//! line is made the same bytes wherever the repository and the data are, so that the outputs
//! (whose provenance holds the command line, input paths and digests of files that hold them)
//! are too. The binary is copied into a fixed working folder and run there as `./exodyn`, the
//! shared data are reached through a symbolic link `data` in that folder, outputs go to
//! `out/CASE`, and every path on the command line is relative.
//!
//! A deliberate change of analyze's outputs regenerates the fixture with
//! `EXODYN_WRITE_ANALYZE_HASHES=1 cargo test -p exodyn-cli --test analyze_identity`, and the
//! commit says why the bytes changed.
#![cfg(unix)]

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The working folder: `exodyn` (the binary under test), `data` (→ the shared data), `out/`.
fn workdir(data: &Path) -> PathBuf {
    let w = Path::new(env!("CARGO_TARGET_TMPDIR")).join("analyze-identity");
    let _ = std::fs::remove_dir_all(&w);
    std::fs::create_dir_all(w.join("out")).unwrap();
    let bin = std::env::var_os("EXODYN_IDENTITY_BIN")
        .map_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_exodyn")), PathBuf::from);
    std::fs::copy(&bin, w.join("exodyn")).unwrap();
    std::os::unix::fs::symlink(data, w.join("data")).unwrap();
    w
}

/// Runs `./exodyn analyze ARGS -o out/CASE` in `w`: `case/name sha256` lines of its files
/// (sorted by name), stdout and stderr.
fn run_case(w: &Path, case: &str, args: &[&str]) -> String {
    let out = format!("out/{case}");
    let r = Command::new("./exodyn")
        .current_dir(w)
        .arg("analyze")
        .args(args)
        .args(["-o", &out])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(0), "{case}: {}", String::from_utf8_lossy(&r.stderr));
    let mut names: Vec<_> = std::fs::read_dir(w.join(&out))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let hash = exodyn_report::provenance::sha256_hex;
    let mut lines = String::new();
    for name in &names {
        let bytes = std::fs::read(w.join(&out).join(name)).unwrap();
        writeln!(lines, "{case}/{name} {}", hash(&bytes)).unwrap();
    }
    writeln!(lines, "{case}/<stdout> {}", hash(&r.stdout)).unwrap();
    writeln!(lines, "{case}/<stderr> {}", hash(&r.stderr)).unwrap();
    lines
}

#[test]
fn analyze_output_is_byte_identical_to_before_the_move() {
    let need = [
        "c3d-org-samples/sample_00/Motion Analysis Corporation/Walk1.c3d",
        "opensim-gait2354/subject01_walk1.trc",
        "btkdata/Input/C3DSamples/PiG/PiG_Motion3_FF.c3d",
    ];
    if need.iter().any(|n| exodyn_testdata::require(n).is_none()) {
        return;
    }
    let data = exodyn_testdata::data_dir().unwrap();
    let w = workdir(&data);
    const GAIT2354: &[&str] = &[
        "data/opensim-gait2354/subject01_walk1.trc",
        "--grf",
        "data/opensim-gait2354/subject01_walk1_grf.mot",
        "--mass",
        "72.6",
        "--height",
        "1.8",
        "--heel",
        "L.Heel,R.Heel",
        "--toe",
        "L.Toe.Tip,R.Toe.Tip",
        "--pelvis",
        "V.Sacral",
    ];
    const PIG: &str = "data/btkdata/Input/C3DSamples/PiG/PiG_Motion3_FF.c3d";
    let walk1 = "data/c3d-org-samples/sample_00/Motion Analysis Corporation/Walk1.c3d";
    let osim = [
        GAIT2354,
        &[
            "--model",
            "data/opensim-gait2354/OutputReference/subject01_simbody.osim",
            "--ik-setup",
            "data/opensim-gait2354/subject01_Setup_IK.xml",
        ],
    ]
    .concat();
    let cases: Vec<(&str, Vec<&str>)> = vec![
        ("sagittal_c3d", vec![walk1, "--mass", "70", "--height", "1.75", "--report"]),
        ("sagittal_trc_grf", GAIT2354.to_vec()),
        ("osim", osim),
        (
            "lower_body_3d_static",
            vec![
                PIG,
                "--model",
                "lower_body_3d",
                "--mass",
                "74",
                "--height",
                "1.76",
                "--static",
                "data/btkdata/Input/C3DSamples/PiG/PiG_Calibration3_FF.c3d",
            ],
        ),
        // The scaled preset of the previous run given back as a model file: the 3-D path with
        // the model as given.
        (
            "lower_body_3d_given_toml",
            vec![
                PIG,
                "--model",
                "out/lower_body_3d_static/lower_body_3d_scaled.toml",
                "--mass",
                "74",
                "--height",
                "1.76",
            ],
        ),
    ];
    let mut all = String::new();
    for (case, args) in &cases {
        all.push_str(&run_case(&w, case, args));
    }
    let fixture =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/analyze_identity.sha256");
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
