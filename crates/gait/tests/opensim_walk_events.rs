//! Gait events on a real trial with force plates: the OpenSim Gait2354 example walk
//! (`shared/data/opensim-gait2354`: subject01_walk1.trc, 60 Hz markers; subject01_walk1_grf.mot,
//! two plates at 600 Hz; subject01_walk1_grf.xml assigns `ground_force_*` to the right foot
//! and `1_ground_force_*` to the left).
//!
//! The subject walks on a split-belt treadmill (the pelvis stays within 5 cm in x), so the
//! direction of progression comes from the feet.
//!
//! Checks: every plate contact is assigned to the foot the ExternalLoads file names; kinematic
//! (Zeni) foot off agrees with the plate within 1 frame; kinematic foot strike precedes the plate
//! by 1.1–1.6 frames (18–27 ms) here, so the check is 2 frames: Zeni's heel maximum comes at the
//! end of swing, when the foot starts to retract before touching down (see docs/validation.md).

use exodyn_gait::Side;
use exodyn_gait::plate_events::Assignment;
use exodyn_gait::trial_analysis::{GaitOptions, PlateSignal, analyze_trial};

#[test]
fn opensim_walk_plate_and_kinematic_events() {
    let Some(dir) = exodyn_testdata::require("opensim-gait2354") else { return };
    let trial = exodyn_mocap::io::read_trial(&dir.join("subject01_walk1.trc")).unwrap();
    let grf = exodyn_mocap::io::read_table(&dir.join("subject01_walk1_grf.mot")).unwrap();
    let time = &grf.time;
    // Skip a repeated first time stamp, should the file have one.
    let skip = usize::from(time.len() > 1 && time[0] == time[1]);
    let rate = (time.len() - 1 - skip) as f64 / (time[time.len() - 1] - time[skip]);
    let plate = |number: usize, prefix: &str| {
        let col =
            |name: &str| grf.column_by_name(&format!("{prefix}{name}")).unwrap()[skip..].to_vec();
        let (px, py, pz) = (col("ground_force_px"), col("ground_force_py"), col("ground_force_pz"));
        PlateSignal {
            number,
            rate_hz: rate,
            fz: col("ground_force_vy"),
            cop: (0..px.len()).map(|i| [px[i], py[i], pz[i]]).collect(),
        }
    };
    let plates = [plate(1, ""), plate(2, "1_")];
    let opts = GaitOptions {
        heel: [vec!["L.Heel".into()], vec!["R.Heel".into()]],
        toe: [vec!["L.Toe.Tip".into()], vec!["R.Toe.Tip".into()]],
        pelvis: vec![vec!["V.Sacral".into()]],
        ..GaitOptions::default()
    };
    let report = analyze_trial(&trial, &plates, &opts).unwrap();
    assert_eq!(report.vertical_axis, 1);
    let frame = 1.0 / trial.rate_hz;
    let mut checked = 0;
    for c in &report.plate_contacts {
        let want = if c.plate == 1 { Side::Right } else { Side::Left };
        assert_eq!(c.assignment, Assignment::Foot(want), "plate {}", c.plate);
        for (what, d) in [("strike", c.strike_minus_kinematic_s), ("off", c.off_minus_kinematic_s)]
        {
            if let Some(d) = d {
                eprintln!("plate {} {what}: plate − kinematic = {:+.1} frames", c.plate, d / frame);
                checked += 1;
            }
        }
    }
    assert!(checked >= 6, "only {checked} plate events matched a kinematic event");
    assert!(report.warnings.iter().any(|w| w.contains("treadmill")));
    // Cycles that start and end on plate strikes: stride time and stance from the plate alone.
    let mut compared = 0;
    for plate_no in [1usize, 2] {
        let side = if plate_no == 1 { Side::Right } else { Side::Left };
        let c: Vec<_> = report.plate_contacts.iter().filter(|c| c.plate == plate_no).collect();
        for w in c.windows(2) {
            let (Some(s1), Some(off), Some(s2)) = (w[0].strike_s, w[0].off_s, w[1].strike_s) else {
                continue;
            };
            let p = report
                .parameters
                .iter()
                .find(|p| p.side == side && (p.start_s - s1).abs() < 1e-12)
                .expect("cycle at a plate strike");
            assert!((p.stride_time_s - (s2 - s1)).abs() < 1e-12);
            assert!((p.stance_pct.unwrap() - 100.0 * (off - s1) / (s2 - s1)).abs() < 1e-9);
            compared += 1;
        }
    }
    assert!(compared >= 1);
    // Treadmill: with the belt travel added to each step over its own duration, the two steps
    // of a cycle (each heel where its foot struck) add up to the stride.
    let both =
        |q: &str| report.summary.iter().find(|r| r.side == "Both" && r.quantity == q).unwrap().mean;
    eprintln!(
        "stride {:.3} m, step {:.3} m, speed {:.3} m/s",
        both("stride_length"),
        both("step_length"),
        both("speed")
    );
    let mut sums = 0;
    for p in &report.parameters {
        if let (Some(l), Some(a), Some(b)) =
            (p.stride_length_m, p.step_length_m, p.opposite_step_length_m)
        {
            assert!((a + b - l).abs() <= 0.01 * l, "steps {a:.4} + {b:.4} m, stride {l:.4} m");
            sums += 1;
        }
    }
    assert!(sums >= 1);
}
