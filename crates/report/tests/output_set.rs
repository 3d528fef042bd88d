//! Tests of `exodyn_report::OutputSet`: all files or none, refusals before any write.

use exodyn_report::{OutputSet, WriteError};

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("exodyn-output-set-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn leftovers(dir: &std::path::Path) -> usize {
    std::fs::read_dir(dir)
        .map(|r| {
            r.filter_map(|e| e.ok())
                .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
                .count()
        })
        .unwrap_or(0)
}

#[test]
fn writes_every_file_with_its_bytes() {
    let dir = scratch("all");
    let mut set = OutputSet::new(false);
    for k in 0..9 {
        set.add(dir.join(format!("out{k}.txt")), format!("file {k}\n").repeat(1000)).unwrap();
    }
    assert_eq!(set.len(), 9);
    let written = set.commit().unwrap();
    assert_eq!(written.len(), 9);
    for (k, p) in written.iter().enumerate() {
        assert_eq!(p, &dir.join(format!("out{k}.txt")));
        assert_eq!(std::fs::read_to_string(p).unwrap(), format!("file {k}\n").repeat(1000));
    }
    assert_eq!(leftovers(&dir), 0);
    // existing files: refused without --force, replaced with it
    let mut again = OutputSet::new(false);
    assert!(matches!(again.add(dir.join("out3.txt"), "x"), Err(WriteError::Exists(_))));
    let mut forced = OutputSet::new(true);
    forced.add(dir.join("out3.txt"), "new").unwrap();
    forced.commit().unwrap();
    assert_eq!(std::fs::read_to_string(dir.join("out3.txt")).unwrap(), "new");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn refuses_a_file_twice() {
    let dir = scratch("twice");
    let mut set = OutputSet::new(true);
    set.add(dir.join("a.txt"), "1").unwrap();
    assert!(matches!(set.add(dir.join("a.txt"), "2"), Err(WriteError::Duplicate(_))));
}

#[test]
fn one_unwritable_file_leaves_every_file_as_it_was() {
    let dir = scratch("none");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("kept.txt"), "previous").unwrap();
    // a path below a regular file cannot be created
    std::fs::write(dir.join("blocker"), "").unwrap();
    let mut set = OutputSet::new(true);
    set.add(dir.join("kept.txt"), "replaced").unwrap();
    set.add(dir.join("new.txt"), "new").unwrap();
    set.add(dir.join("blocker").join("x.txt"), "cannot").unwrap();
    let err = set.commit().unwrap_err();
    assert!(matches!(err, WriteError::Io { .. }), "{err}");
    assert!(err.to_string().contains("x.txt"), "{err}");
    assert_eq!(std::fs::read_to_string(dir.join("kept.txt")).unwrap(), "previous");
    assert!(!dir.join("new.txt").exists());
    assert_eq!(leftovers(&dir), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_file_and_its_sidecar_are_written_together() {
    let dir = scratch("sidecar");
    let path = dir.join("table.csv");
    let prov = exodyn_report::Provenance::for_this_run().unit("force", "N");
    let side = exodyn_report::write_with_sidecar(&path, "a,b\n1,2\n", &prov, false).unwrap();
    assert_eq!(side, dir.join("table.csv.json"));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b\n1,2\n");
    assert_eq!(std::fs::read_to_string(&side).unwrap(), prov.to_json());
    // an existing sidecar alone refuses the pair, before either is written
    std::fs::remove_file(&path).unwrap();
    let err = exodyn_report::write_with_sidecar(&path, "new", &prov, false).unwrap_err();
    assert!(matches!(err, WriteError::Exists(ref p) if p == &side), "{err}");
    assert!(!path.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
