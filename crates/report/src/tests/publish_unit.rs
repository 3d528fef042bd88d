//! Unit tests of `publish` (private items).

use super::*;

#[test]
fn temporary_names_parse_back_to_their_pid() {
    let t = temporary_name(Path::new("/x/out.csv"), "tmp");
    let n = t.file_name().unwrap().to_string_lossy().into_owned();
    assert_eq!(temporary_pid(&n, "out.csv"), Some((std::process::id(), false)));
    assert_eq!(temporary_pid(".out.csv.old-17-3", "out.csv"), Some((17, true)));
    assert_eq!(temporary_pid(".out.csv.tmp-17", "out.csv"), Some((17, false)));
    assert_eq!(temporary_pid(".out.csvx.tmp-17", "out.csv"), None);
    assert_eq!(temporary_pid("out.csv", "out.csv"), None);
    assert!(process_alive(std::process::id()));
}
