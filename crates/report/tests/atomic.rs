//! Tests of `exodyn_report::atomic` (moved from the unit-test module of `src/atomic.rs`).

use exodyn_report::atomic::*;

#[test]
fn writes_refuses_overwrite_then_forces() {
    let dir = std::env::temp_dir().join(format!("exodyn-atomic-{}", std::process::id()));
    let p = dir.join("sub").join("out.txt");
    write_atomic(&p, b"one", false).unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), b"one");
    assert!(matches!(write_atomic(&p, b"two", false), Err(WriteError::Exists(_))));
    write_atomic(&p, b"two", true).unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), b"two");
    let leftovers: Vec<_> = std::fs::read_dir(p.parent().unwrap())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}
