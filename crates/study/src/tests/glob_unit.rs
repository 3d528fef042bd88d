//! Unit tests of `glob`.

use super::*;

#[test]
fn wildcards() {
    assert!(matches("walk_*.trc", "walk_001.trc"));
    assert!(matches("*", "a"));
    assert!(matches("a*b*c", "aXXbYYc"));
    assert!(!matches("a*b*c", "aXXbYY"));
    assert!(matches("w?lk.c3d", "walk.c3d"));
    assert!(!matches("w?lk.c3d", "wlk.c3d"));
    assert!(!matches("*.trc", "walk_grf.mot"));
    assert!(matches("*_grf.mot", "walk_grf.mot"));
}

#[test]
fn expands_sorted_with_double_star() {
    let d = std::env::temp_dir().join(format!("exodyn-glob-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("S1/x")).unwrap();
    std::fs::create_dir_all(d.join("S2")).unwrap();
    for f in ["S1/b.trc", "S1/a.trc", "S1/x/c.trc", "S2/d.trc", "S2/d.mot", "S1/.h.trc"] {
        std::fs::write(d.join(f), "").unwrap();
    }
    let names = |v: Vec<PathBuf>| -> Vec<String> {
        v.iter().map(|p| p.strip_prefix(&d).unwrap().display().to_string()).collect()
    };
    assert_eq!(names(expand(&d, "S1/*.trc").unwrap()), ["S1/a.trc", "S1/b.trc"]);
    assert_eq!(
        names(expand(&d, "**/*.trc").unwrap()),
        ["S1/a.trc", "S1/b.trc", "S1/x/c.trc", "S2/d.trc"]
    );
    assert_eq!(names(expand(&d, "S?/d.*").unwrap()), ["S2/d.mot", "S2/d.trc"]);
    assert!(expand(&d, "S3/*.trc").unwrap().is_empty());
    let _ = std::fs::remove_dir_all(&d);
}
