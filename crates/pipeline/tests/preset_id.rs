//! `preset_id` (inverse dynamics on an exodyn model) as a library call, against the closed
//! forms of the sample pendulum: τ = (I + m l²) q̈ + m g l sin q along a swing, plus the
//! moment 2 l F sin q of a constant downward force F at the tip frame, and the hinge reaction
//! of a pendulum held still.

use std::path::{Path, PathBuf};

use exodyn_kinetics::joint_reactions::ReactionFrame;
use exodyn_model::Vec3;
use exodyn_model::samples::{G, PENDULUM_IZZ, PENDULUM_LC, PENDULUM_MASS};
use exodyn_pipeline::UsageError;
use exodyn_pipeline::body_load::UpperBodyOptions;
use exodyn_pipeline::id::{PresetIdOptions, preset_id};

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("pipeline-preset-id").join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// q(t) of the hinge at 1 kHz over 1 s, written as a coordinates .sto (rad).
fn coordinates(d: &Path, q: impl Fn(f64) -> f64) -> PathBuf {
    let mut t = exodyn_mocap::Table::new("q", vec!["hinge".into()], false);
    for i in 0..=1000 {
        let s = i as f64 / 1000.0;
        t.push_row(s, &[q(s)]).unwrap();
    }
    let p = d.join("q.sto");
    std::fs::write(&p, exodyn_mocap::write_sto(&t, &[]).unwrap()).unwrap();
    p
}

#[test]
fn the_pendulum_swing_matches_its_equation_of_motion() {
    let d = dir("swing");
    let (amp, w) = (0.5, 2.0 * std::f64::consts::PI);
    let q = |t: f64| amp * (w * t).sin();
    let opts = PresetIdOptions {
        model: "sample:pendulum".into(),
        coordinates: coordinates(&d, q),
        ..PresetIdOptions::default()
    };
    let r = preset_id(&opts).unwrap();
    assert_eq!(r.table.columns, vec!["hinge_moment".to_string()]);
    assert_eq!(r.table.n_rows(), 999, "rows 2..n-1");
    let (m, l, i) = (PENDULUM_MASS, PENDULUM_LC, PENDULUM_IZZ);
    let tau = r.table.column_by_name("hinge_moment").unwrap();
    let mut worst = 0.0f64;
    for (t, got) in r.table.time.iter().zip(&tau) {
        let qdd = -amp * w * w * (w * t).sin();
        let want = (i + m * l * l) * qdd + m * G * l * q(*t).sin();
        worst = worst.max((got - want).abs());
    }
    // central differences at h = 1 ms: q̈ error ≈ h² ω⁴ A / 12 ≈ 6e-5 rad/s²
    assert!(worst < 1e-3, "max |τ − closed form| = {worst} N m");
    assert!(r.sto.contains("hinge_moment") && r.header_lines.iter().any(|l| l.contains("N m")));

    // a constant 30 N downward at the tip (2 l below the hinge) adds 2 l F sin q
    let f = 30.0;
    let loaded = preset_id(&PresetIdOptions {
        upper_body: UpperBodyOptions {
            upper_body_force: Some(Vec3::new(0.0, -f, 0.0)),
            upper_body_at: Some("tip".into()),
            ..UpperBodyOptions::default()
        },
        ..opts.clone()
    })
    .unwrap();
    let tau2 = loaded.table.column_by_name("hinge_moment").unwrap();
    for ((t, a), b) in r.table.time.iter().zip(&tau).zip(&tau2) {
        let want = 2.0 * l * f * q(*t).sin();
        assert!((b - a - want).abs() < 1e-9, "t = {t}: {} vs {want}", b - a);
    }
}

#[test]
fn the_hinge_of_a_pendulum_held_still_carries_its_weight() {
    let d = dir("still");
    let q0 = 0.3;
    let f = 12.0;
    let r = preset_id(&PresetIdOptions {
        model: "sample:pendulum".into(),
        coordinates: coordinates(&d, |_| q0),
        reactions: Some(ReactionFrame::World),
        upper_body: UpperBodyOptions {
            upper_body_force: Some(Vec3::new(0.0, -f, 0.0)),
            upper_body_at: Some("tip".into()),
            ..UpperBodyOptions::default()
        },
        ..PresetIdOptions::default()
    })
    .unwrap();
    let (m, l) = (PENDULUM_MASS, PENDULUM_LC);
    // static: τ = m g l sin q0 + 2 l F sin q0; the hinge pushes up with m g + F
    for tau in r.table.column_by_name("hinge_moment").unwrap() {
        assert!((tau - (m * G * l + 2.0 * l * f) * q0.sin()).abs() < 1e-9, "{tau}");
    }
    let rt = r.reactions.unwrap().to_table().unwrap();
    for (fx, fy) in rt
        .column_by_name("hinge_reaction_fx")
        .unwrap()
        .iter()
        .zip(rt.column_by_name("hinge_reaction_fy").unwrap())
    {
        assert!(fx.abs() < 1e-9 && (fy - (m * G + f)).abs() < 1e-9, "({fx}, {fy})");
    }
    assert_eq!(r.n_joints, 1);
}

#[test]
fn refused_options_are_usage_errors() {
    let d = dir("refused");
    let coords = coordinates(&d, |t| t);
    let base = PresetIdOptions {
        model: "sample:pendulum".into(),
        coordinates: coords.clone(),
        ..PresetIdOptions::default()
    };
    for (o, says) in [
        (PresetIdOptions { model: "nope".into(), ..base.clone() }, "lower_body_3d"),
        (PresetIdOptions { grf: Some(coords.clone()), ..base.clone() }, "--apply"),
        (PresetIdOptions { lowpass_hz: Some(0.0), ..base.clone() }, "--lowpass-hz"),
        (
            PresetIdOptions {
                upper_body: UpperBodyOptions {
                    upper_body_mass: Some(3.0),
                    ..UpperBodyOptions::default()
                },
                ..base.clone()
            },
            "where does the load act",
        ),
    ] {
        let e = preset_id(&o).unwrap_err();
        assert!(e.downcast_ref::<UsageError>().is_some(), "{e}");
        assert!(e.to_string().contains(says), "{e}");
    }
    // a model without the file's coordinate is rejected data, naming the column
    let e =
        preset_id(&PresetIdOptions { model: "sample:double_pendulum".into(), ..base }).unwrap_err();
    assert!(e.downcast_ref::<UsageError>().is_none() && e.to_string().contains("no column"), "{e}");
}
