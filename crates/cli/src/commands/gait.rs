//! `exodyn gait TRIAL`: gait events (force plates where given, kinematic otherwise), cycles and
//! spatio-temporal parameters, written as JSON (everything) or CSV (one row per cycle, with a
//! JSON provenance sidecar).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use exodyn_gait::kinematic_method::KinematicMethod;
use exodyn_gait::trial_analysis::{GaitOptions, GaitReport, PlateSignal, analyze_trial};
use exodyn_report::{Provenance, write_atomic};

use crate::exit::UsageError;

/// Arguments of `exodyn gait`.
#[derive(clap::Args)]
pub struct Args {
    /// Marker trial (.trc; .c3d once the C3D reader is in this build).
    pub trial: PathBuf,
    /// Ground reactions as an OpenSim .mot/.sto (columns `<prefix>vx..vz`, `<prefix>px..pz`,
    /// e.g. `ground_force_` and `1_ground_force_`), lab frame of the trial, N and m.
    #[arg(long)]
    pub grf: Option<PathBuf>,
    /// Heel markers: LEFT,RIGHT. Default: the first present of LHEE/RHEE, LCAL/RCAL, L.Heel/R.Heel.
    #[arg(long, value_delimiter = ',')]
    pub heel: Option<Vec<String>>,
    /// Toe markers: LEFT,RIGHT. Default: the first present of LTOE/RTOE, L.TO/R.TO, L.Toe.Tip/R.Toe.Tip.
    #[arg(long, value_delimiter = ',')]
    pub toe: Option<Vec<String>>,
    /// Pelvis markers (their mean is the reference). Default: SACR, VSAC, V.Sacral, LPSI+RPSI, LASI+RASI.
    #[arg(long, value_delimiter = ',')]
    pub pelvis: Option<Vec<String>>,
    /// Vertical lab axis: x, y or z. Default: found from the markers.
    #[arg(long)]
    pub vertical: Option<String>,
    /// Marker low-pass cut-off [Hz] (4th-order zero-lag Butterworth); 0 = no filtering.
    #[arg(long, default_value_t = 6.0)]
    pub lowpass_hz: f64,
    /// Force-plate contact threshold [N].
    #[arg(long, default_value_t = 20.0)]
    pub threshold_n: f64,
    /// Kinematic event detector: METHOD for both events, or STRIKE,OFF. Methods: zeni
    /// (Zeni 2008), foot-velocity (O'Connor 2007), hreljac-marshall (Hreljac & Marshall 2000),
    /// ghoussayni (Ghoussayni 2004, overground only). Default: foot-velocity,zeni (the closest to
    /// the force plates on the validation trials, docs/validation.md).
    #[arg(long, value_name = "METHOD[,METHOD]")]
    pub events: Option<String>,
    /// Plate-calibrated kinematic events: on = where the trial has assigned plate contacts,
    /// shift each kinematic event type by the trial's median plate − kinematic offset (per foot
    /// when both feet have contacts, else pooled), so strides off the plates get the plates'
    /// timing; off = kinematic events as detected. No effect without plates.
    #[arg(long, value_enum, default_value_t = OnOff::On)]
    pub calibrate_events: OnOff,
    /// Output file: .json (events, cycles, parameters, summary) or .csv (one row per cycle).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Replace existing output files.
    #[arg(long)]
    pub force: bool,
}

/// A switch given as `on` or `off`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OnOff {
    /// Enabled.
    On,
    /// Disabled.
    Off,
}

/// Plate signals from an OpenSim GRF table: one plate per prefix with `vx`…`pz` columns.
fn plates_from_table(path: &Path, vertical: usize) -> anyhow::Result<Vec<PlateSignal>> {
    let t = exodyn_mocap::io::read_table(path)
        .with_context(|| format!("reading ground reactions {}", path.display()))?;
    let n = t.n_rows();
    if n < 2 {
        bail!("{}: fewer than 2 rows of ground reactions", path.display());
    }
    let (t0, t1) = (t.time[0], t.time[n - 1]);
    let rate = (n - 1) as f64 / (t1 - t0);
    if !(rate.is_finite() && rate > 0.0) {
        bail!("{}: time column does not increase ({t0} to {t1} s)", path.display());
    }
    let axis = ["x", "y", "z"][vertical];
    let mut plates = Vec::new();
    for c in &t.columns {
        let Some(prefix) = c.strip_suffix("vx") else { continue };
        let get = |s: &str| t.column_by_name(&format!("{prefix}{s}"));
        let (Some(fv), Some(px), Some(py), Some(pz)) =
            (get(&format!("v{axis}")), get("px"), get("py"), get("pz"))
        else {
            continue;
        };
        plates.push(PlateSignal {
            number: plates.len() + 1,
            rate_hz: rate,
            fz: fv,
            cop: (0..n).map(|i| [px[i], py[i], pz[i]]).collect(),
        });
    }
    if plates.is_empty() {
        bail!(
            "{}: no force columns found (expected <prefix>vx, <prefix>v{axis}, <prefix>px, <prefix>py, <prefix>pz, as OpenSim writes them)",
            path.display()
        );
    }
    Ok(plates)
}

/// Reads a marker trial: C3D through the C3D reader, anything else through the text readers.
pub fn read_any_trial(path: &Path) -> anyhow::Result<exodyn_mocap::Trial> {
    let is_c3d = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("c3d"));
    if is_c3d {
        let f = exodyn_mocap::c3d::read_c3d(path)
            .with_context(|| format!("reading trial {}", path.display()))?;
        for w in &f.warnings {
            eprintln!("warning: {}: {w}", path.display());
        }
        Ok(f.trial)
    } else {
        exodyn_mocap::io::read_trial(path)
            .with_context(|| format!("reading trial {}", path.display()))
    }
}

fn axis_index(text: &str) -> anyhow::Result<usize> {
    match text.to_ascii_lowercase().as_str() {
        "x" | "0" => Ok(0),
        "y" | "1" => Ok(1),
        "z" | "2" => Ok(2),
        other => Err(UsageError(format!("--vertical {other}: give x, y or z")).into()),
    }
}

/// `--events METHOD` or `--events STRIKE,OFF` as (strike method, off method).
pub fn event_methods(text: Option<&str>) -> anyhow::Result<(KinematicMethod, KinematicMethod)> {
    let Some(text) = text else {
        return Ok((KinematicMethod::DEFAULT_STRIKE, KinematicMethod::DEFAULT_OFF));
    };
    let parse = |s: &str| {
        s.parse::<KinematicMethod>().map_err(|e| UsageError(format!("--events {text}: {e}")))
    };
    let parts: Vec<&str> = text.split(',').collect();
    match parts.as_slice() {
        [m] => {
            let m = parse(m)?;
            Ok((m, m))
        }
        [s, o] => Ok((parse(s)?, parse(o)?)),
        _ => Err(UsageError(format!("--events {text}: give METHOD or STRIKE,OFF")).into()),
    }
}

/// Runs the analysis; shared with `exodyn analyze`.
pub fn analyze(
    args: &Args,
) -> anyhow::Result<(GaitReport, GaitOptions, Provenance, exodyn_mocap::Trial)> {
    for (name, v) in [("--heel", &args.heel), ("--toe", &args.toe)] {
        if let Some(v) = v
            && v.len() != 2
        {
            return Err(
                UsageError(format!("{name} {}: give two labels, LEFT,RIGHT", v.join(","))).into()
            );
        }
    }
    let (strike_method, off_method) = event_methods(args.events.as_deref())?;
    let trial = read_any_trial(&args.trial)?;
    let mut opts = GaitOptions {
        strike_method,
        off_method,
        lowpass_hz: (args.lowpass_hz > 0.0).then_some(args.lowpass_hz),
        threshold_n: args.threshold_n,
        vertical: args.vertical.as_deref().map(axis_index).transpose()?,
        calibrate_events: args.calibrate_events == OnOff::On,
        ..GaitOptions::default()
    };
    if let Some(h) = &args.heel {
        opts.heel = [vec![h[0].clone()], vec![h[1].clone()]];
    }
    if let Some(t) = &args.toe {
        opts.toe = [vec![t[0].clone()], vec![t[1].clone()]];
    }
    if let Some(p) = &args.pelvis {
        opts.pelvis = vec![p.clone()];
    }
    // The vertical axis decides which GRF column is vertical: find it first without plates.
    let first = analyze_trial(&trial, &[], &opts)
        .with_context(|| format!("analysing {}", args.trial.display()))?;
    let mut report = first;
    if let Some(grf) = &args.grf {
        let plates = plates_from_table(grf, report.vertical_axis)?;
        let with = GaitOptions { vertical: Some(report.vertical_axis), ..opts.clone() };
        report = analyze_trial(&trial, &plates, &with).with_context(|| {
            format!("analysing {} with {}", args.trial.display(), grf.display())
        })?;
    } else if !trial.force_plates.is_empty() {
        match exodyn_gait::trial_analysis::plate_signals(&trial, args.threshold_n) {
            Ok((plates, warnings)) => {
                let with = GaitOptions { vertical: Some(report.vertical_axis), ..opts.clone() };
                report = analyze_trial(&trial, &plates, &with).with_context(|| {
                    format!("analysing {} with its force plates", args.trial.display())
                })?;
                report.warnings.extend(warnings.into_iter().map(|w| format!("force plates: {w}")));
            }
            Err(e) => {
                report.warnings.push(format!("force plates not used ({e}); events are kinematic"))
            }
        }
    }
    let mut prov = Provenance::for_this_run()
        .unit("time", "s")
        .unit("length", "m")
        .unit("speed", "m/s")
        .unit("cadence", "steps/min")
        .unit("phases", "% gait cycle")
        .setting(
            "marker_lowpass",
            opts.lowpass_hz
                .map_or("none".to_string(), |f| format!("4th-order zero-lag Butterworth {f} Hz")),
        )
        .setting("max_gap_frames", opts.max_gap_frames)
        .setting("plate_threshold_N", opts.threshold_n)
        .setting("kinematic_foot_strike", opts.strike_method.reference())
        .setting("kinematic_foot_off", opts.off_method.reference())
        .convention("times are the trial's own time [s] (frame i at (first_frame - 1 + i) / rate, a C3D's frame numbering), the time base of every STO file exodyn analyze writes; gait.first_frame_time_s is the first frame's time")
        .convention("gait cycle: foot strike to the next foot strike of the same foot");
    prov = prov.setting("calibrate_events", calibration_setting(&opts, &report));
    prov.add_input(&args.trial)?;
    if let Some(g) = &args.grf {
        prov.add_input(g)?;
    }
    Ok((report, opts, prov, trial))
}

/// The calibration setting and the offsets used, for the provenance.
fn calibration_setting(opts: &GaitOptions, report: &GaitReport) -> String {
    if !opts.calibrate_events {
        return "off".into();
    }
    let Some(cal) = &report.event_calibration else {
        return "on (no assigned plate contact: events as detected)".into();
    };
    let one = |name: &str, o: &Option<exodyn_gait::calibrated_events::EventOffset>| match o {
        Some(o) => format!(
            "{name} {:+.4} s left, {:+.4} s right ({:?}; {} left, {} right contacts)",
            o.left_s, o.right_s, o.scope, o.n_left, o.n_right
        ),
        None => format!("{name} uncalibrated (no plate event)"),
    };
    format!(
        "on: kinematic events + median(plate - kinematic) of the trial's contacts: {}; {}",
        one("foot strike", &cal.strike),
        one("foot off", &cal.off)
    )
}

fn csv_rows(report: &GaitReport) -> String {
    let mut s = String::from(
        "side,start_s,stride_time_s,cadence_steps_per_min,stride_length_m,step_length_m,speed_m_per_s,stance_pct,swing_pct,double_support_pct,single_support_pct,base_width_m,opposite_step_length_m,stance_s,swing_s\n",
    );
    let o = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.6}"));
    for p in &report.parameters {
        s.push_str(&format!(
            "{},{:.6},{:.6},{:.4},{},{},{},{},{},{},{},{},{},{},{}\n",
            p.side.name(),
            p.start_s,
            p.stride_time_s,
            p.cadence_steps_per_min,
            o(p.stride_length_m),
            o(p.step_length_m),
            o(p.speed_m_per_s),
            o(p.stance_pct),
            o(p.swing_pct),
            o(p.double_support_pct),
            o(p.single_support_pct),
            o(p.base_width_m),
            o(p.opposite_step_length_m),
            o(p.stance_s),
            o(p.swing_s)
        ));
    }
    s
}

/// Human-readable summary lines.
pub fn summary_text(report: &GaitReport) -> String {
    let mut s = format!(
        "kinematic events: foot strike {}, foot off {}\n",
        report.strike_method.name(),
        report.off_method.name()
    );
    s.push_str(&format!(
        "events: left {} strikes / {} offs, right {} strikes / {} offs; {} plate contact(s); {} cycle(s)\n",
        report.left.foot_strikes.len(),
        report.left.foot_offs.len(),
        report.right.foot_strikes.len(),
        report.right.foot_offs.len(),
        report.plate_contacts.len(),
        report.parameters.len()
    ));
    if let Some(cal) = &report.event_calibration {
        for (name, o) in [("foot strike", &cal.strike), ("foot off", &cal.off)] {
            if let Some(o) = o {
                s.push_str(&format!(
                    "calibrated {name}: {:+.1} ms left, {:+.1} ms right ({:?})\n",
                    1000.0 * o.left_s,
                    1000.0 * o.right_s,
                    o.scope
                ));
            }
        }
    }
    for r in report.summary.iter().filter(|r| r.side == "Both") {
        s.push_str(&format!(
            "  {:<15} {:>9.3} ± {:<7.3} {} (n = {})\n",
            r.quantity, r.mean, r.sd, r.unit, r.n
        ));
    }
    for w in &report.warnings {
        s.push_str(&format!("warning: {w}\n"));
    }
    s
}

/// Runs `exodyn gait`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let ext = args
        .output
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if ext != "json" && ext != "csv" {
        return Err(
            UsageError(format!("-o {}: give a .json or .csv file", args.output.display())).into()
        );
    }
    let (report, _opts, prov, trial) = analyze(&args)?;
    let report = report.in_trial_time(exodyn_mocap::io::frame_time(&trial, 0));
    if ext == "json" {
        let doc = serde_json::json!({ "provenance": prov, "gait": report });
        write_atomic(&args.output, serde_json::to_string_pretty(&doc)?.as_bytes(), args.force)?;
    } else {
        exodyn_report::write_with_sidecar(&args.output, csv_rows(&report), &prov, args.force)?;
    }
    print!("{}", summary_text(&report));
    println!("wrote {}", args.output.display());
    Ok(())
}
