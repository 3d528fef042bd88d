//! Step lengths from each foot's strike position add up to the stride, on every shared trial
//! with both feet's strikes; Perry's phases on her normal cycle; the mean cycle against a
//! closed form; the trial time base of a report.

use exodyn_gait::Side;
use exodyn_gait::cycle_window::{cycle_complete, cycle_samples, mean_cycle, nearest_sample};
use exodyn_gait::cycles::Cycle;
use exodyn_gait::phases::{Phase, perry_phases};
use exodyn_gait::trial_analysis::{GaitOptions, analyze_trial, plate_signals};

/// The shared C3D walking trials with heel markers of the default labels (those of the
/// kinematic-event comparison, c3d_kinematic_events.rs).
const TRIALS: [&str; 11] = [
    "c3d-org-samples/sample_00/Vicon Motion Systems/pyCGM2 lower limb CGM24 Walking01.c3d",
    "c3d-org-samples/sample_00/Motion Analysis Corporation/Walk1.c3d",
    "c3d-org-samples/sample_06/newwalk.c3d",
    "c3d-org-samples/sample_00/Innovative Sports Training/Gait with EMG.c3d",
    "btkdata/Input/C3DSamples/PiG/PiG_Motion3_FF.c3d",
    "btkdata/Input/C3DSamples/others/Gait.c3d",
    "c3d-org-samples/sample_00/Codamotion/codamotion_gaitwands_19970212.c3d",
    "c3d-org-samples/sample_10/TYPE-3.c3d",
    "c3d-org-samples/sample_25/analogfpscale03.c3d",
    "c3d-org-samples/sample_26/Capture0002.c3d",
    "c3d-org-samples/sample_26/Walking_Hybrid_1_1.c3d",
];

#[test]
fn steps_add_up_to_the_stride_on_every_shared_trial() {
    let mut trials_with_both = 0;
    for rel in TRIALS {
        let Some(path) = exodyn_testdata::require(rel) else { return };
        let file = exodyn_mocap::c3d::read_c3d(&path).unwrap();
        let (plates, _) = plate_signals(&file.trial, 20.0).unwrap();
        let r = analyze_trial(&file.trial, &plates, &GaitOptions::default()).unwrap();
        let mut n = 0;
        let mut worst = 0.0f64;
        let mut pct = Vec::new();
        for p in &r.parameters {
            let (Some(l), Some(a), Some(b)) =
                (p.stride_length_m, p.step_length_m, p.opposite_step_length_m)
            else {
                continue;
            };
            let rel_err = (a + b - l).abs() / l;
            worst = worst.max(rel_err);
            assert!(rel_err <= 0.01, "{rel}: steps {a:.4} + {b:.4} m vs stride {l:.4} m");
            pct.push(100.0 * a / l);
            n += 1;
            // stance and swing in s are the % of the cycle times its duration
            if let (Some(st), Some(sp)) = (p.stance_s, p.stance_pct) {
                assert!((st - sp / 100.0 * p.stride_time_s).abs() < 1e-9);
                assert!((st + p.swing_s.unwrap() - p.stride_time_s).abs() < 1e-12);
            }
        }
        if n > 0 {
            trials_with_both += 1;
        }
        eprintln!(
            "{rel}: {n} cycles with both steps, worst |steps - stride| {:.2e} of the stride, step {:?} % of stride",
            worst,
            pct.iter().map(|p| format!("{p:.1}")).collect::<Vec<_>>()
        );
    }
    assert!(trials_with_both >= 3, "only {trials_with_both} trials with both feet's strikes");
}

fn cycle(start: f64, end: f64, ofo: f64, ofs: f64, fo: f64) -> Cycle {
    Cycle {
        side: Side::Right,
        start,
        end,
        foot_off: Some(fo),
        opposite_foot_off: Some(ofo),
        opposite_foot_strike: Some(ofs),
    }
}

#[test]
fn perry_phases_of_her_normal_cycle() {
    // Perry's normal cycle of 1 s: opposite off 10 %, opposite strike 50 %, foot off 60 %
    let c = perry_phases(&cycle(2.0, 3.0, 2.1, 2.5, 2.6)).unwrap();
    let bounds: Vec<(f64, f64)> = c.phases.iter().map(|p| (p.start_pct, p.end_pct)).collect();
    let want = [
        (0.0, 0.0),
        (0.0, 10.0),
        (10.0, 30.0),
        (30.0, 50.0),
        (50.0, 60.0),
        (60.0, 60.0 + 40.0 / 3.0),
        (60.0 + 40.0 / 3.0, 60.0 + 80.0 / 3.0),
        (60.0 + 80.0 / 3.0, 100.0),
    ];
    for ((p, got), w) in c.phases.iter().zip(&bounds).zip(want) {
        assert!((got.0 - w.0).abs() < 1e-9 && (got.1 - w.1).abs() < 1e-9, "{:?}", p.phase);
        assert!((p.start_s - (2.0 + w.0 / 100.0)).abs() < 1e-12);
    }
    assert_eq!(c.phases.iter().map(|p| p.phase).collect::<Vec<_>>(), Phase::ALL.to_vec());
    // contiguous
    assert!(c.phases.windows(2).all(|w| w[0].end_s == w[1].start_s));
    // an event missing or out of order: no phases
    assert!(perry_phases(&Cycle { foot_off: None, ..cycle(0.0, 1.0, 0.1, 0.5, 0.6) }).is_none());
    assert!(perry_phases(&cycle(0.0, 1.0, 0.5, 0.1, 0.6)).is_none());
}

#[test]
fn mean_cycle_of_a_sine_and_unknown_samples() {
    // 100 Hz, cycles of 1.0 s and 1.2 s of sin(2π u), u the fraction of the cycle
    let time: Vec<f64> = (0..=300).map(|k| 5.0 + k as f64 / 100.0).collect();
    let cycles = [(5.0, 6.0), (6.0, 7.2)];
    let x: Vec<f64> = time
        .iter()
        .map(|&t| {
            let (a, b) = if t <= 6.0 { cycles[0] } else { cycles[1] };
            (std::f64::consts::TAU * (t - a) / (b - a)).sin()
        })
        .collect();
    let m = mean_cycle(&time, &[&x], &cycles, 101).unwrap();
    assert_eq!(m.cycles, 2);
    assert!((m.duration_s - 1.1).abs() < 1e-9);
    for (i, p) in m.percent.iter().enumerate() {
        let want = (std::f64::consts::TAU * p / 100.0).sin();
        assert!((m.mean[0][i] - want).abs() < 1e-4, "{p}: {} vs {want}", m.mean[0][i]);
        assert!(m.sd[0][i] < 1e-4);
    }
    assert_eq!(nearest_sample(&time, 6.004), 100);
    assert_eq!(nearest_sample(&time, 6.006), 101);
    assert_eq!(cycle_samples(&time, 5.0, 6.0), Some(0..=100));
    assert_eq!(cycle_samples(&time, 4.0, 6.0), None);
    // a NaN inside a cycle: that cycle is incomplete, and averaging it is an error
    let mut y = x.clone();
    y[150] = f64::NAN;
    assert!(cycle_complete(&time, &[&y], 5.0, 6.0));
    assert!(!cycle_complete(&time, &[&y], 6.0, 7.2));
    let e = mean_cycle(&time, &[&y], &cycles, 101).unwrap_err().to_string();
    assert!(e.contains("cycle 2"), "{e}");
}

#[test]
fn report_in_trial_time_moves_every_time() {
    let Some(path) = exodyn_testdata::require("btkdata/Input/C3DSamples/PiG/PiG_Motion3_FF.c3d")
    else {
        return;
    };
    let file = exodyn_mocap::c3d::read_c3d(&path).unwrap();
    let (plates, _) = plate_signals(&file.trial, 20.0).unwrap();
    let r = analyze_trial(&file.trial, &plates, &GaitOptions::default()).unwrap();
    let t0 = exodyn_mocap::io::frame_time(&file.trial, 0);
    assert!(t0 > 1.0, "the trial should not start at frame 1 ({t0} s)");
    let s = r.in_trial_time(t0);
    assert_eq!(s.first_frame_time_s, t0);
    for (a, b) in r.left.foot_strikes.iter().zip(&s.left.foot_strikes) {
        assert!((b - a - t0).abs() < 1e-12);
    }
    for (a, b) in r.cycles.iter().zip(&s.cycles) {
        assert!((b.start - a.start - t0).abs() < 1e-12 && (b.end - a.end - t0).abs() < 1e-12);
    }
    for (a, b) in r.phases.iter().zip(&s.phases) {
        assert!((b.phases[3].end_s - a.phases[3].end_s - t0).abs() < 1e-12);
        assert_eq!(a.phases[3].end_pct, b.phases[3].end_pct);
    }
    assert_eq!(r.parameters.len(), s.parameters.len());
    assert!(!r.phases.is_empty(), "PiG_Motion3_FF has cycles with all four events");
    // back again
    let back = s.in_trial_time(0.0);
    assert!((back.cycles[0].start - r.cycles[0].start).abs() < 1e-12);
}

#[test]
fn pelvis_excursions_are_those_of_normal_walking_on_the_shared_trials() {
    // Seed 001 Table 2 gives 0.05 m lateral and vertical hip displacement in normal gait; the
    // pelvis centre of normal walkers moves a few centimetres in both directions.
    let mut seen = 0;
    for rel in TRIALS {
        let Some(path) = exodyn_testdata::require(rel) else { return };
        let file = exodyn_mocap::c3d::read_c3d(&path).unwrap();
        let (plates, _) = plate_signals(&file.trial, 20.0).unwrap();
        let r = analyze_trial(&file.trial, &plates, &GaitOptions::default()).unwrap();
        for p in &r.parameters {
            let (Some(lat), Some(vert)) = (p.pelvis_lateral_m, p.pelvis_vertical_m) else {
                continue;
            };
            eprintln!("{rel}: pelvis lateral {lat:.3} m, vertical {vert:.3} m");
            assert!((0.005..0.15).contains(&lat), "{rel}: lateral {lat}");
            assert!((0.005..0.12).contains(&vert), "{rel}: vertical {vert}");
            seen += 1;
        }
        let row = |q: &str| r.summary.iter().any(|s| s.quantity == q && s.side == "Both");
        if !r.parameters.is_empty() {
            assert!(row("pelvis_lateral") && row("pelvis_vertical"), "{rel}");
        }
    }
    assert!(seen >= 20, "only {seen} cycles with a pelvis excursion");
}
