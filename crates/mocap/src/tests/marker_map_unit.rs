//! Unit tests of `marker_map`.

use super::*;

#[test]
fn files_builtins_and_refusals() {
    let m = MarkerMap::parse(
        "# OpenSim names\nR.ASIS RASI\nL.ASIS=LASI\nV.Sacral, SACR # sacrum\n",
        "m.txt",
    )
    .unwrap();
    assert_eq!(m.rename("L.ASIS").as_deref(), Some("LASI"));
    assert_eq!(m.rename("RASI"), None);
    let e = MarkerMap::parse("A B\nC\n", "m.txt").unwrap_err();
    assert!(e.starts_with("m.txt:2:"), "{e}");
    assert!(MarkerMap::parse("A B\nA C\n", "m").unwrap_err().contains("twice"));
    let u = MarkerMap::load("builtin:underscore").unwrap();
    assert_eq!(u.rename("R_ASIS").as_deref(), Some("RASI"));
    assert_eq!(u.rename("L_HEEL").as_deref(), Some("LHEE"));
    assert_eq!(u.rename("R_TOE").as_deref(), Some("RTOE"));
    assert_eq!(u.rename("SACR"), None);
    let o = MarkerMap::load("builtin:opensim").unwrap();
    assert_eq!(o.rename("R.Heel").as_deref(), Some("RHEE"));
    assert!(MarkerMap::load("builtin:vicon").is_err());
    assert!(MarkerMap::load("/nonexistent/map.txt").unwrap_err().contains("/nonexistent/map.txt"));
}
