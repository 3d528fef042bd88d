//! The command line as a user meets it (docs/cli.md): `--version` with the build's commit,
//! shell completions, deprecated spellings that still work with a warning, plausibility of
//! `--mass`, help texts, `id --setup` refusals. The clap-definition walk itself is the unit
//! test `convention::tests::every_subcommand_follows_the_convention`.

use std::process::{Command, Output};

fn exodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_exodyn")).args(args).output().unwrap()
}

fn text(o: &[u8]) -> String {
    String::from_utf8_lossy(o).into_owned()
}

#[test]
fn version_names_the_commit_and_the_profile() {
    let o = exodyn(&["--version"]);
    assert_eq!(o.status.code(), Some(0));
    let v = text(&o.stdout);
    assert!(v.starts_with(&format!("exodyn {} (commit ", env!("CARGO_PKG_VERSION"))), "{v}");
    // tests build the dev profile, which cargo calls "debug"
    assert!(v.trim_end().ends_with(", debug)"), "{v}");
    let head = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| text(&o.stdout).trim().to_string());
    match head {
        Some(h) => assert!(v.contains(&format!("(commit {h},")), "{v} is not HEAD {h}"),
        None => assert!(v.contains("(commit unknown,"), "{v}"),
    }
}

#[test]
fn completions_for_each_shell() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let o = exodyn(&["completions", shell]);
        assert_eq!(o.status.code(), Some(0), "{shell}: {}", text(&o.stderr));
        let s = text(&o.stdout);
        assert!(s.contains("exodyn") && s.contains("lowpass-hz") && s.contains("grf"), "{shell}");
    }
    assert_eq!(exodyn(&["completions", "tcsh"]).status.code(), Some(2));
}

#[test]
fn deprecated_spellings_warn_and_still_parse() {
    // the input does not exist: exit 1 after parsing, with the warning first
    let o = exodyn(&["convert", "/nonexistent/in.trc", "/tmp/out.trc", "--filter-hz", "6"]);
    assert_eq!(o.status.code(), Some(1));
    let e = text(&o.stderr);
    assert!(
        e.contains("`exodyn convert --filter-hz` is deprecated") && e.contains("--lowpass-hz"),
        "{e}"
    );
    let o = exodyn(&["convert", "/nonexistent/in.trc", "/tmp/out.trc", "--lowpass-hz", "6"]);
    assert!(!text(&o.stderr).contains("deprecated"));
    // the help lists the new spelling only
    let h = text(&exodyn(&["convert", "--help"]).stdout);
    assert!(h.contains("--lowpass-hz") && !h.contains("filter-hz"), "{h}");
}

/// `--mass 7400` (a missing decimal point) was accepted.
#[test]
fn implausible_body_mass_is_a_usage_error() {
    let o = exodyn(&["scale", "--setup", "x.xml", "-o", "/tmp/x.osim", "--mass", "7400"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("7400 kg is not a body mass"));
    // analyze checks in the pipeline (the Python module gives the same message)
    let o = exodyn(&["analyze", "t.c3d", "--mass", "7400", "--height", "1.8", "-o", "/tmp/a"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("--mass 7400: give the body mass in kg (0–500)"),
        "{}",
        text(&o.stderr)
    );
    let o = exodyn(&["analyze", "t.c3d", "--mass", "74", "--height", "180", "-o", "/tmp/a"]);
    assert_eq!(o.status.code(), Some(2));
    let o = exodyn(&[
        "exo",
        "--coordinates",
        "c.mot",
        "--mass",
        "7400",
        "--height",
        "1.8",
        "-o",
        "/tmp/e",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("7400 kg is not a body mass"), "{}", text(&o.stderr));
}

/// `gait --help` said ".c3d once the C3D reader is in this build" (it reads C3D).
#[test]
fn help_texts_are_current() {
    let h = text(&exodyn(&["gait", "--help"]).stdout);
    assert!(!h.contains("once the C3D reader"), "{h}");
    assert!(h.contains(".c3d"));
}

/// A missing file is named once: "caused by: No such file or directory" was printed twice.
#[test]
fn a_missing_file_is_reported_once() {
    let o = exodyn(&["model", "show", "/nonexistent/m.osim"]);
    assert_eq!(o.status.code(), Some(1));
    let e = text(&o.stderr);
    let n = e.matches("No such file or directory").count();
    assert_eq!(n, 1, "{e}");
}

#[test]
fn id_setup_refusals() {
    let o = exodyn(&["id", "-o", "/tmp/x.sto"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("--model MODEL is required (or give --setup"),
        "{}",
        text(&o.stderr)
    );
    let d = std::env::temp_dir().join(format!("exodyn-idsetup-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let setup = d.join("setup.xml");
    std::fs::write(&setup, "<OpenSimDocument><InverseDynamicsTool name=\"x\"><coordinates_file>ik.mot</coordinates_file></InverseDynamicsTool></OpenSimDocument>").unwrap();
    let o = exodyn(&["id", "--setup", setup.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let e = text(&o.stderr);
    assert!(e.contains("names no model_file") && e.contains("--model"), "{e}");
    std::fs::write(&setup, "<OpenSimDocument><ScaleTool/></OpenSimDocument>").unwrap();
    let e = text(&exodyn(&["id", "--setup", setup.to_str().unwrap()]).stderr);
    assert!(e.contains("InverseDynamicsTool"), "{e}");
}

/// `--quiet` on any subcommand: nothing on stdout, the exit code and stderr as without it.
#[test]
fn quiet_silences_stdout_only() {
    let loud = exodyn(&["completions", "bash"]);
    assert!(!loud.stdout.is_empty());
    let quiet = exodyn(&["completions", "bash", "--quiet"]);
    assert_eq!(quiet.status.code(), Some(0));
    assert!(quiet.stdout.is_empty());
    let q = exodyn(&["model", "show", "/nonexistent/m.osim", "-q"]);
    assert_eq!(q.status.code(), Some(1));
    assert!(q.stdout.is_empty() && text(&q.stderr).contains("m.osim"));
}

/// Marker names of another protocol are renamed by a map; required markers that are missing
/// are an error naming them (exit 1) unless --allow-partial.
#[test]
fn marker_map_and_required_markers() {
    let Some(trc) = exodyn_testdata::require("opensim-gait2354/subject01_walk1.trc") else {
        return;
    };
    let d = std::env::temp_dir().join(format!("exodyn-markermap-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let out = d.join("pig.trc");
    let out_s = out.to_str().unwrap();
    let trc_s = trc.to_str().unwrap();
    let o = exodyn(&["convert", trc_s, out_s, "--force", "--require", "RASI,LASI,SACR"]);
    assert_eq!(o.status.code(), Some(1));
    let e = text(&o.stderr);
    assert!(
        e.contains("required markers missing: RASI, LASI, SACR") && e.contains("--marker-map"),
        "{e}"
    );
    let o = exodyn(&[
        "convert",
        trc_s,
        out_s,
        "--force",
        "--marker-map",
        "builtin:opensim",
        "--require",
        "RASI,LASI,SACR,RHEE,LTOE",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let head = std::fs::read_to_string(&out).unwrap();
    assert!(head.lines().nth(3).unwrap().contains("RASI\t"), "{}", head.lines().nth(3).unwrap());
    let map = d.join("map.txt");
    std::fs::write(&map, "R.ASIS RASI\n").unwrap();
    let o = exodyn(&[
        "convert",
        trc_s,
        out_s,
        "--force",
        "--marker-map",
        map.to_str().unwrap(),
        "--require",
        "RASI,LASI",
        "--allow-partial",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(text(&o.stdout).contains("missing (--allow-partial): LASI"), "{}", text(&o.stdout));
}

/// On a terminal, long work shows a spinner with the command's name and the elapsed time on
/// stderr; not when stderr is captured (every other test), nor with --quiet.
#[test]
fn progress_on_a_terminal_only() {
    let Ok(script) = which("script") else { return };
    let bin = env!("CARGO_BIN_EXE_exodyn");
    let run = |extra: &str| {
        let o = Command::new(&script)
            .args(["-qec", &format!("{bin} bench --batches 5 --calls 200 {extra}"), "/dev/null"])
            .env("EXODYN_PROGRESS_DELAY_MS", "0")
            .output()
            .unwrap();
        text(&o.stdout)
    };
    let shown = run("");
    assert!(shown.contains("exodyn bench …"), "{shown}");
    assert!(!run("--quiet").contains("exodyn bench …"));
    // captured stderr: nothing
    let o = Command::new(bin)
        .args(["bench", "--batches", "5", "--calls", "200"])
        .env("EXODYN_PROGRESS_DELAY_MS", "0")
        .output()
        .unwrap();
    assert!(!text(&o.stderr).contains('…'), "{}", text(&o.stderr));
}

fn which(name: &str) -> Result<std::path::PathBuf, ()> {
    std::env::var_os("PATH")
        .and_then(|p| std::env::split_paths(&p).map(|d| d.join(name)).find(|f| f.is_file()))
        .ok_or(())
}
