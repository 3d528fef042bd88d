//! Unit tests of `presets.rs` (private items).

use super::*;

#[test]
fn the_preset_and_only_it_has_the_lower_body_3d_topology() {
    let compiled = |s: ModelSpec| s.compile().unwrap();
    assert_eq!(lower_body_3d_topology(&compiled(lower_body_3d())), Ok(()));
    // Spherical knees (seed 004's model): rejected at the first knee.
    let e = lower_body_3d_topology(&compiled(bipedal_7_segment())).unwrap_err();
    assert!(e.contains("knee_l") && e.contains("hinge"), "{e}");
    // A knee hinged about +z: the flexion sign would flip.
    let mut s = lower_body_3d();
    for g in s.segments.iter_mut().filter(|g| g.name == "shank_r") {
        g.joint.kind = JointKind::Revolute { axis: Vec3::z() };
    }
    assert!(lower_body_3d_topology(&compiled(s)).unwrap_err().contains("shank_r"));
    // A renamed segment, and a model with fewer segments.
    let mut s = lower_body_3d();
    for g in s.segments.iter_mut().filter(|g| g.name == "foot_l") {
        g.name = "calcn_l".into();
    }
    for f in s.frames.iter_mut().filter(|f| f.segment == "foot_l") {
        f.segment = "calcn_l".into();
    }
    assert!(lower_body_3d_topology(&compiled(s)).unwrap_err().contains("foot_l"));
    // The sagittal seven-segment chain: 7 segments too, but no pelvis; a leg alone.
    let e = lower_body_3d_topology(&samples::seven_segment()).unwrap_err();
    assert!(e.contains("no segment pelvis"), "{e}");
    let mut s = lower_body_3d();
    s.segments.retain(|g| !g.name.ends_with("_l"));
    s.frames.retain(|f| !f.segment.ends_with("_l"));
    let e = lower_body_3d_topology(&compiled(s)).unwrap_err();
    assert!(e.contains("4 segments"), "{e}");
}
