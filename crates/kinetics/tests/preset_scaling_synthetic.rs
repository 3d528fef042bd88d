//! Building the `lower_body_3d` preset for a subject from markers (crate::preset_scaling),
//! against a synthetic subject whose geometry is known: the preset scaled by known length
//! factors (thigh 1.10, shank 0.95, foot 1.05) with its hip centres placed where Harrington's
//! regression puts them for its pelvic markers, walked through the project's synthetic motion
//! by forward kinematics. The scaling must give back the segment lengths (to 1 µm), the
//! masses and inertias of de Leva's table (to 1e-9 relative, computed here from the published
//! fractions), masses summing to the body mass, and a model whose IK fits the trial (marker RMS
//! below 0.5 mm, against centimetres for the unscaled preset).

use exodyn_kinetics::ik::{IkOptions, MarkerIk};
use exodyn_kinetics::joint_centres::{HipRegression, Pelvis, hip_centre_local};
use exodyn_kinetics::preset_scaling::{
    NamedTrajectory, PresetScalingError, PresetScalingOptions, scale_lower_body_3d,
};
use exodyn_kinetics::presets::{lower_body_3d, lower_body_3d_markers};
use exodyn_kinetics::synthetic::walk_configuration;
use exodyn_model::scale::{ScaleOptions, SegmentScale, scale_model};
use exodyn_model::{Model, ModelSpec, Vec3};
use nalgebra::Vector3;

const FACTORS: [(&str, f64); 3] = [("thigh", 1.10), ("shank", 0.95), ("foot", 1.05)];
const MASS: f64 = 82.0;
const HEIGHT: f64 = 1.83;

fn frame(spec: &ModelSpec, name: &str) -> Vec3 {
    spec.frames.iter().find(|f| f.name == name).unwrap().pose.trans
}

/// The synthetic subject: the preset scaled by FACTORS, hips at Harrington's centres.
fn subject() -> ModelSpec {
    let preset = lower_body_3d();
    let mut scales = Vec::new();
    for (seg, f) in FACTORS {
        for s in ["l", "r"] {
            scales.push(SegmentScale { segment: format!("{seg}_{s}"), factors: Vec3::repeat(f) });
        }
    }
    let mut spec = scale_model(&preset, &scales, &ScaleOptions::default()).unwrap();
    let pelvis = Pelvis {
        right_asis: frame(&spec, "RASI"),
        left_asis: frame(&spec, "LASI"),
        posterior: 0.5 * (frame(&spec, "RPSI") + frame(&spec, "LPSI")),
    };
    let h = hip_centre_local(HipRegression::Harrington, pelvis.width(), pelvis.depth()).unwrap();
    let isb = pelvis.frame().unwrap();
    for (s, m) in [("l", -1.0), ("r", 1.0)] {
        let hip = isb.to_lab(&Vector3::new(h.x, h.y, m * h.z));
        let seg = spec.segments.iter_mut().find(|g| g.name == format!("thigh_{s}")).unwrap();
        seg.joint.parent_to_joint.trans = hip;
    }
    spec
}

/// [`subject`] with its tracking markers placed 1–3 cm away from the preset's placement (a
/// subject's own wand and foot marker positions).
fn subject_with_own_placement() -> ModelSpec {
    let mut spec = subject();
    for (name, d) in [
        ("THI", Vec3::new(0.02, 0.03, 0.01)),
        ("TIB", Vec3::new(-0.015, -0.02, 0.02)),
        ("HEE", Vec3::new(-0.01, 0.01, 0.0)),
        ("TOE", Vec3::new(0.02, 0.005, 0.01)),
        ("MT5", Vec3::new(-0.01, 0.0, 0.015)),
    ] {
        for (s, m) in [("L", -1.0), ("R", 1.0)] {
            let f = spec.frames.iter_mut().find(|f| f.name == format!("{s}{name}")).unwrap();
            f.pose.trans += Vec3::new(d.x, d.y, m * d.z);
        }
    }
    spec
}

/// Marker trajectories of `model` walking for `n` frames at 100 Hz.
fn walk(model: &Model, n: usize) -> Vec<NamedTrajectory> {
    let names = lower_body_3d_markers();
    let mut ik = MarkerIk::new(model, &names, &vec![1.0; names.len()]).unwrap();
    let mut out: Vec<NamedTrajectory> = names.iter().map(|n| (n.clone(), Vec::new())).collect();
    let mut pos = vec![Vector3::zeros(); names.len()];
    for k in 0..n {
        let q = walk_configuration(model, k as f64 / 100.0).unwrap();
        ik.marker_positions(model, &q, &mut pos).unwrap();
        for (o, p) in out.iter_mut().zip(&pos) {
            o.1.push(*p);
        }
    }
    out
}

/// Mean marker RMS of IK of `model` over the trajectories, warm-started.
fn ik_rms(model: &Model, tracks: &[NamedTrajectory], start: &[f64]) -> f64 {
    let names = lower_body_3d_markers();
    let mut ik = MarkerIk::new(model, &names, &vec![1.0; names.len()]).unwrap();
    let mut q = start.to_vec();
    let n = tracks[0].1.len();
    let mut targets = vec![Vector3::zeros(); names.len()];
    let mut sum = 0.0;
    for f in 0..n {
        for (t, tr) in targets.iter_mut().zip(tracks) {
            *t = tr.1[f];
        }
        sum += ik.solve(model, &mut q, &targets, &IkOptions::default()).unwrap().rms;
    }
    sum / n as f64
}

fn options() -> PresetScalingOptions {
    // Joint widths that make the rule's offsets the subject's: KNE 0.05·1.10, ANK 0.04·0.95
    // lateral of the joint centres, with 14 mm markers.
    PresetScalingOptions {
        knee_width: Some(2.0 * 0.05 * 1.10 - 0.014),
        ankle_width: Some(2.0 * 0.04 * 0.95 - 0.014),
        ..PresetScalingOptions::default()
    }
}

#[test]
fn lengths_masses_and_inertias_are_recovered_from_a_walk() {
    let truth = subject();
    let model = truth.compile().unwrap();
    let tracks = walk(&model, 120);
    let scaled = scale_lower_body_3d(&tracks, "walking", MASS, HEIGHT, &options()).unwrap();
    let g = &scaled.geometry;
    let (l_t, l_s) = (0.432 * 1.10, 0.435 * 0.95);
    let l_f = (frame(&truth, "RHEE") - frame(&truth, "RTOE")).norm();
    let mut worst = 0.0f64;
    for k in 0..2 {
        for (got, want) in [(g.thigh[k], l_t), (g.shank[k], l_s), (g.foot[k], l_f)] {
            worst = worst.max((got - want).abs());
        }
    }
    let hip_truth = 2.0
        * truth
            .segments
            .iter()
            .find(|s| s.name == "thigh_r")
            .unwrap()
            .joint
            .parent_to_joint
            .trans
            .z;
    eprintln!(
        "synthetic recovery: worst length error {worst:.2e} m; pelvis width {:.4} depth {:.4} hip width {:.4} (truth {:.4})",
        g.pelvis_width, g.pelvis_depth, g.hip_width, hip_truth
    );
    assert!(worst < 1e-6, "length error {worst} m");
    assert!((g.hip_width - hip_truth).abs() < 1e-9);
    assert!((g.pelvis_width - 0.24).abs() < 1e-9);

    // Masses and inertias from de Leva 1996 Table 4 (male), written out here.
    let spec = &scaled.spec;
    let seg = |n: &str| spec.segments.iter().find(|s| s.name == n).unwrap();
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    let mut worst_rel = 0.0f64;
    for s in ["l", "r"] {
        for (name, p_m, p_c, r_sag, r_trans, r_long, len) in [
            ("thigh", 0.1416, 0.4095, 0.329, 0.329, 0.149, l_t),
            ("shank", 0.0433, 0.4395, 0.251, 0.246, 0.102, l_s),
        ] {
            let g = seg(&format!("{name}_{s}"));
            let m = p_m * MASS;
            worst_rel = worst_rel.max(rel(g.mass, m));
            worst_rel = worst_rel.max(rel(-g.com.y, p_c * len));
            // diag(x: antero-posterior, y: longitudinal, z: flexion axis)
            worst_rel = worst_rel.max(rel(g.inertia[(2, 2)], m * (r_sag * len).powi(2)));
            worst_rel = worst_rel.max(rel(g.inertia[(0, 0)], m * (r_trans * len).powi(2)));
            worst_rel = worst_rel.max(rel(g.inertia[(1, 1)], m * (r_long * len).powi(2)));
        }
        let f = seg(&format!("foot_{s}"));
        let m = 0.0137 * MASS;
        worst_rel = worst_rel.max(rel(f.mass, m));
        worst_rel = worst_rel.max(rel(f.inertia[(2, 2)], m * (0.257 * l_f).powi(2)));
        worst_rel = worst_rel.max(rel(f.inertia[(0, 0)], m * (0.124 * l_f).powi(2)));
    }
    let total: f64 = scaled.masses.iter().map(|m| m.1).sum();
    let hat = seg("pelvis");
    eprintln!(
        "synthetic recovery: worst relative mass/inertia error {worst_rel:.2e}; masses sum to {total:.9} kg; pelvis (HAT) {:.3} kg",
        hat.mass
    );
    assert!(worst_rel < 1e-9);
    assert!((total - MASS).abs() < 1e-9);
    // HAT = body − legs = M (1 − 2 (0.1416 + 0.0433 + 0.0137)) and Winter's COM 0.626·0.288 H.
    assert!(rel(hat.mass, MASS * (1.0 - 2.0 * (0.1416 + 0.0433 + 0.0137))) < 1e-12);
    assert!(rel(hat.com.y, 0.626 * 0.288 * HEIGHT) < 1e-12);
}

#[test]
fn the_scaled_model_fits_the_subjects_markers() {
    let truth = subject_with_own_placement();
    let model = truth.compile().unwrap();
    let tracks = walk(&model, 120);
    let scaled = scale_lower_body_3d(&tracks, "walking", MASS, HEIGHT, &options()).unwrap();
    let fitted = scaled.spec.compile().unwrap();
    let start = walk_configuration(&fitted, 0.0).unwrap();
    let preset = lower_body_3d().compile().unwrap();
    let after = ik_rms(&fitted, &tracks, &start);
    let before = ik_rms(&preset, &tracks, &walk_configuration(&preset, 0.0).unwrap());
    eprintln!(
        "synthetic IK marker RMS: unscaled preset {:.2} mm, scaled {:.4} mm; placement passes {:?}",
        1e3 * before,
        1e3 * after,
        scaled.placement_rms
    );
    assert!(after < 5e-4, "scaled RMS {after}");
    // The thigh and shank tracking markers are where the subject has them, in the segments'
    // frames. The foot's are not pinned down by the markers alone: turning the three foot
    // markers about the ankle's flexion axis is taken up by the ankle angle, nearly exactly
    // when inversion is small, so only their fit (the RMS above) is asserted.
    let (mut worst_leg, mut worst_foot) = (0.0f64, 0.0f64);
    for f in truth.frames.iter().filter(|f| f.kind == exodyn_model::FrameKind::Marker) {
        let e = (frame(&scaled.spec, &f.name) - f.pose.trans).norm();
        if f.name.ends_with("THI") || f.name.ends_with("TIB") {
            worst_leg = worst_leg.max(e);
        } else if ["HEE", "TOE", "MT5"].iter().any(|t| f.name.ends_with(t)) {
            worst_foot = worst_foot.max(e);
        }
    }
    eprintln!(
        "synthetic placement: worst THI/TIB position error {:.3} mm, foot markers {:.1} mm",
        1e3 * worst_leg,
        1e3 * worst_foot
    );
    assert!(worst_leg < 5e-4);
    assert!(before > 10.0 * after.max(1e-4));
}

#[test]
fn a_missing_marker_is_named() {
    let model = subject().compile().unwrap();
    let tracks: Vec<NamedTrajectory> =
        walk(&model, 10).into_iter().filter(|t| t.0 != "LKNE").collect();
    let err = scale_lower_body_3d(&tracks, "static", MASS, HEIGHT, &options()).unwrap_err();
    assert!(matches!(&err, PresetScalingError::MissingMarker { marker, .. } if marker == "LKNE"));
    let text = err.to_string();
    assert!(text.contains("LKNE") && text.contains("static"), "{text}");
}

/// The synthetic trial of the unscaled preset (what `exodyn demo` walked before the demo used
/// the preset built for itself) scaled back: the pelvis and foot come back exactly, the shank
/// within 0.2 mm (the default knee offset 0.055·H/2 + 7 mm = 55.1 mm against the preset's
/// 50 mm), and the thigh is longer by what Harrington's hip centre for the preset's pelvic
/// markers lies above the preset's own (13.7 mm): `√(|HJC − KNE|² − d_k²)` from that centre at
/// the neutral pose, within 1.5 mm (that distance is not rigid when the centre is not the
/// model's, so its median over the walk differs from the neutral pose's).
#[test]
fn the_unscaled_presets_walk_gives_back_the_preset() {
    let preset = lower_body_3d();
    let model = preset.compile().unwrap();
    let tracks = walk(&model, 120);
    let options = PresetScalingOptions::default();
    let scaled = scale_lower_body_3d(&tracks, "walking", 70.0, 1.75, &options).unwrap();
    let g = &scaled.geometry;
    let pelvis = Pelvis {
        right_asis: frame(&preset, "RASI"),
        left_asis: frame(&preset, "LASI"),
        posterior: 0.5 * (frame(&preset, "RPSI") + frame(&preset, "LPSI")),
    };
    let h = hip_centre_local(HipRegression::Harrington, pelvis.width(), pelvis.depth()).unwrap();
    let hjc = pelvis.frame().unwrap().to_lab(&h);
    let kne = Vector3::new(0.0, -0.432, 0.085 + 0.05); // RKNE in the pelvis at the neutral pose
    let dk = 0.5 * (0.055 * 1.75 + 0.014);
    let thigh = ((hjc - kne).norm_squared() - dk * dk).sqrt();
    let hip_offset = (hjc - Vector3::new(0.0, 0.0, 0.085)).norm();
    eprintln!(
        "unscaled preset's walk: thigh {:.2} mm (preset 432, neutral-pose value {:.2}, Harrington centre {:.1} mm from the preset's), shank {:.2} mm (435), foot {:.2} mm, pelvis width {:.2} mm",
        1e3 * g.thigh[1],
        1e3 * thigh,
        1e3 * hip_offset,
        1e3 * g.shank[1],
        1e3 * g.foot[1],
        1e3 * g.pelvis_width
    );
    for k in 0..2 {
        assert!((g.thigh[k] - thigh).abs() < 1.5e-3);
        assert!((g.shank[k] - 0.435).abs() < 2e-4);
        assert!(
            (g.foot[k] - (frame(&preset, "RHEE") - frame(&preset, "RTOE")).norm()).abs() < 1e-9
        );
    }
    assert!((g.pelvis_width - 0.24).abs() < 1e-9);
    assert!((hip_offset - 0.0137).abs() < 5e-4);
}

/// Medial knee and ankle markers (RMKNE/LMKNE on the thigh, RMMA/LMMA on the shank, opposite
/// the lateral ones) set the joint offsets: the lengths come back exactly even with the
/// default (here wrong) joint widths from stature.
#[test]
fn medial_markers_replace_the_width_rule() {
    let mut truth = subject();
    for (s, side, m) in [("L", "l", -1.0), ("R", "r", 1.0)] {
        let kne = frame(&truth, &format!("{s}KNE"));
        let ank = frame(&truth, &format!("{s}ANK"));
        truth.frame(
            format!("{s}MKNE"),
            &format!("thigh_{side}"),
            Vec3::new(kne.x, kne.y, -kne.z),
            exodyn_model::FrameKind::Marker,
        );
        truth.frame(
            format!("{s}MMA"),
            &format!("shank_{side}"),
            Vec3::new(ank.x, ank.y, -ank.z),
            exodyn_model::FrameKind::Marker,
        );
        assert!(m * kne.z > 0.0);
    }
    let model = truth.compile().unwrap();
    let mut tracks = walk(&model, 60);
    let extra: Vec<String> = ["LMKNE", "RMKNE", "LMMA", "RMMA"].map(String::from).to_vec();
    let mut ik = MarkerIk::new(&model, &extra, &[1.0; 4]).unwrap();
    let mut medial: Vec<NamedTrajectory> = extra.iter().map(|n| (n.clone(), Vec::new())).collect();
    let mut pos = vec![Vector3::zeros(); 4];
    for k in 0..60 {
        let q = walk_configuration(&model, k as f64 / 100.0).unwrap();
        ik.marker_positions(&model, &q, &mut pos).unwrap();
        for (o, p) in medial.iter_mut().zip(&pos) {
            o.1.push(*p);
        }
    }
    let n_preset = tracks.len();
    tracks.extend(medial);
    let defaults = PresetScalingOptions::default();
    let with = scale_lower_body_3d(&tracks, "walking", MASS, HEIGHT, &defaults).unwrap();
    let without =
        scale_lower_body_3d(&tracks[..n_preset], "walking", MASS, HEIGHT, &defaults).unwrap();
    let (l_t, l_s) = (0.432 * 1.10, 0.435 * 0.95);
    eprintln!(
        "medial markers: thigh {:.3} mm, shank {:.3} mm (truth {:.3}, {:.3}); width rule alone {:.3}, {:.3}",
        1e3 * with.geometry.thigh[1],
        1e3 * with.geometry.shank[1],
        1e3 * l_t,
        1e3 * l_s,
        1e3 * without.geometry.thigh[1],
        1e3 * without.geometry.shank[1]
    );
    for k in 0..2 {
        assert!((with.geometry.thigh[k] - l_t).abs() < 1e-9);
        assert!((with.geometry.shank[k] - l_s).abs() < 1e-9);
        assert!((with.geometry.knee_offset[k] - 0.055).abs() < 1e-12);
        assert!((with.geometry.ankle_offset[k] - 0.038).abs() < 1e-12);
    }
    // The default widths (0.055 H, 0.040 H at 1.83 m) give other offsets, hence other lengths.
    assert!((without.geometry.knee_offset[1] - 0.055).abs() > 1e-3);
}

/// The Dempster/Winter table: masses still sum to the body mass, the pelvis carries Winter's
/// HAT fraction (1 − 2 (0.100 + 0.0465 + 0.0145) = 0.678), the shank is Winter's "Leg", and
/// the missing longitudinal radius of gyration is borrowed from de Leva with a note.
#[test]
fn the_dempster_table_is_selectable() {
    use exodyn_model::anthropometry::BspTable;
    let model = subject().compile().unwrap();
    let tracks = walk(&model, 30);
    let options = PresetScalingOptions { table: BspTable::DempsterWinter, ..options() };
    let scaled = scale_lower_body_3d(&tracks, "walking", MASS, HEIGHT, &options).unwrap();
    let total: f64 = scaled.masses.iter().map(|m| m.1).sum();
    let mass = |n: &str| scaled.masses.iter().find(|m| m.0 == n).unwrap().1;
    assert!((total - MASS).abs() < 1e-9);
    assert!((mass("pelvis") - 0.678 * MASS).abs() < 1e-9);
    assert!((mass("thigh_r") - 0.100 * MASS).abs() < 1e-12);
    assert!((mass("shank_l") - 0.0465 * MASS).abs() < 1e-12);
    let shank = scaled.spec.segments.iter().find(|s| s.name == "shank_r").unwrap();
    // Winter's leg: centre of mass 0.433 L from the knee, radius of gyration 0.302 L.
    let l_s = 0.435 * 0.95;
    assert!((-shank.com.y - 0.433 * l_s).abs() < 1e-12);
    assert!((shank.inertia[(2, 2)] - 0.0465 * MASS * (0.302 * l_s).powi(2)).abs() < 1e-12);
    assert!(scaled.notes.iter().any(|n| n.contains("longitudinal")), "{:?}", scaled.notes);
}

/// Bad subject values are errors naming the quantity.
#[test]
fn bad_subject_values_are_rejected() {
    let model = subject().compile().unwrap();
    let tracks = walk(&model, 5);
    for (m, h) in [(0.0, 1.8), (80.0, f64::NAN), (-1.0, 1.8)] {
        let e = scale_lower_body_3d(&tracks, "walking", m, h, &options()).unwrap_err();
        assert!(matches!(e, PresetScalingError::InvalidValue { .. }), "{e}");
    }
}
