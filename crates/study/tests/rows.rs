//! The study table's per-cycle rows against the analysis's own per-cycle means (`cycles.csv`,
//! computed by the pipeline independently of the table): for every curve, the mean over the
//! table's cycles at each point equals the analysis's mean (to the table's 6 decimals), the
//! cycle count equals its `n_cycles`, and the rows' labels are the job's.

use exodyn_pipeline::analyze::{AnalyzeOptions, analyze};
use exodyn_study::TrialJob;
use exodyn_study::trial_run::table_rows;

/// Checks `job`'s rows; whether a side had more than one cycle.
fn check(job: &TrialJob) -> bool {
    let a = analyze(&job.options).unwrap();
    assert!(!a.cycles.is_empty());
    let (rows, cycles) = table_rows(job, &a).unwrap();
    assert!(cycles > 0);
    let mut multi = false;
    for c in &a.cycles {
        let side = c.side.name();
        let mut sums = vec![0.0; 101];
        let mut n = 0usize;
        for line in rows.lines() {
            let f: Vec<&str> = line.split(',').collect();
            assert_eq!(
                (f[0], f[1], f[2]),
                (job.id.as_str(), job.subject.as_str(), job.condition.as_str())
            );
            if f[3] == side && f[5] == c.variable {
                assert_eq!(f[6], c.unit);
                let p: usize = f[7].parse().unwrap();
                sums[p] += f[8].parse::<f64>().unwrap();
                if p == 0 {
                    n += 1;
                }
            }
        }
        assert_eq!(n, c.n_cycles, "{} {side}", c.variable);
        multi |= n > 1;
        for (i, s) in sums.iter().enumerate() {
            let m = s / n as f64;
            let scale = c.mean.iter().fold(1.0f64, |a, v| a.max(v.abs()));
            assert!(
                (m - c.mean[i]).abs() <= 1e-6 * (1.0 + scale),
                "{} {side} at {i} %: table mean {m}, analysis {}",
                c.variable,
                c.mean[i]
            );
        }
    }
    multi
}

#[test]
fn rows_average_to_the_analysis_curves_sagittal_walking01() {
    let Some(trial) = exodyn_testdata::require(
        "c3d-org-samples/sample_00/Vicon Motion Systems/pyCGM2 lower limb CGM24 Walking01.c3d",
    ) else {
        return;
    };
    let job = TrialJob {
        id: "S/walking01".into(),
        subject: "S".into(),
        condition: "c".into(),
        file: "walking01.c3d".into(),
        options: AnalyzeOptions::new(trial, 77.6, 1.70),
    };
    assert!(check(&job), "Walking01 has a side with more than one cycle");
}

#[test]
fn rows_average_to_the_analysis_curves_synthetic_3d() {
    let dir = std::env::temp_dir().join(format!("exodyn-study-rows-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // the example study's first trial, through its manifest
    let manifest = exodyn_study::example::make_example_study(&dir, 1, None).unwrap();
    let jobs = exodyn_study::Study::load(&manifest).unwrap().jobs().unwrap();
    assert_eq!(jobs.len(), 1);
    assert_eq!(
        (jobs[0].id.as_str(), jobs[0].file.as_str()),
        ("SYN1/walk_000", "SYN1/low_noise/walk_000.trc")
    );
    assert_eq!(jobs[0].options.model, "lower_body_3d");
    assert_eq!(jobs[0].options.lowpass_hz, 15.0);
    check(&jobs[0]);
    let _ = std::fs::remove_dir_all(&dir);
}
