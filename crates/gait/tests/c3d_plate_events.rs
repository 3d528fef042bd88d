//! Gait events on the c3d.org sample trials that have force plates and heel/toe markers:
//! plate events (20 N, plates processed by exodyn-mocap) against kinematic (Zeni) events.
//!
//! Asserted: every plate contact with a foot strike is assigned to a foot; where the file
//! carries its own "Foot Strike" events (Vicon), the assigned side matches the file's event
//! nearest to the plate strike; kinematic foot off within 1.5 frames of the plate; kinematic foot
//! strike within 4.5 frames. The 1-frame criterion holds for foot off on 3 of 7 contacts
//! and for foot strike on 2 of 7 (docs/validation.md, "Gait events"): Zeni's heel maximum
//! precedes contact by up to 4 frames.

use exodyn_gait::Side;
use exodyn_gait::plate_events::Assignment;
use exodyn_gait::trial_analysis::{GaitOptions, analyze_trial, plate_signals};

#[test]
fn c3d_sample_trials_plate_versus_kinematic_events() {
    let trials = [
        "c3d-org-samples/sample_00/Vicon Motion Systems/pyCGM2 lower limb CGM24 Walking01.c3d",
        "c3d-org-samples/sample_00/Motion Analysis Corporation/Walk1.c3d",
        "c3d-org-samples/sample_06/newwalk.c3d",
        "c3d-org-samples/sample_00/Innovative Sports Training/Gait with EMG.c3d",
    ];
    let mut n_strike = 0;
    let mut n_off = 0;
    for rel in trials {
        let Some(path) = exodyn_testdata::require(rel) else { return };
        let file = exodyn_mocap::c3d::read_c3d(&path).unwrap();
        let trial = &file.trial;
        let (plates, _) = plate_signals(trial, 20.0).unwrap();
        let report = analyze_trial(trial, &plates, &GaitOptions::default()).unwrap();
        let frame = 1.0 / trial.rate_hz;
        let t0 = exodyn_mocap::io::frame_time(trial, 0);
        for c in &report.plate_contacts {
            let Some(strike) = c.strike_s else { continue };
            let Assignment::Foot(side) = &c.assignment else {
                panic!("{rel}: plate {} unassigned: {:?}", c.plate, c.assignment)
            };
            // The file's own foot-strike events (times from the start of the recording).
            let own: Vec<_> = trial
                .events
                .iter()
                .filter(|e| e.label.eq_ignore_ascii_case("Foot Strike"))
                .collect();
            if let Some(e) = own.iter().min_by(|a, b| {
                ((a.time_s - t0) - strike).abs().total_cmp(&((b.time_s - t0) - strike).abs())
            }) && ((e.time_s - t0) - strike).abs() < 0.1
            {
                {
                    let want = if e.context.eq_ignore_ascii_case("Left") {
                        Side::Left
                    } else {
                        Side::Right
                    };
                    assert_eq!(
                        *side, want,
                        "{rel}: plate {} vs the file's event at {} s",
                        c.plate, e.time_s
                    );
                }
            }
            let s = c.strike_minus_kinematic_s.map(|d| d / frame);
            let o = c.off_minus_kinematic_s.map(|d| d / frame);
            eprintln!(
                "{rel}: plate {} {:?}: strike plate−Zeni {s:+.1?} frames, off {o:+.1?} frames ({} Hz)",
                c.plate, side, trial.rate_hz
            );
            if let Some(s) = s {
                assert!(s.abs() <= 4.5, "{rel} plate {}: strike {s:.2} frames", c.plate);
                n_strike += 1;
            }
            if let Some(o) = o {
                assert!(o.abs() <= 1.5, "{rel} plate {}: off {o:.2} frames", c.plate);
                n_off += 1;
            }
        }
    }
    assert!(n_strike >= 6 && n_off >= 6, "{n_strike} strikes, {n_off} offs compared");
}
