//! `exodyn analyze TRIAL --mass KG --height M -o DIR`: the end-to-end gait analysis of
//! `exodyn_pipeline::analyze` (events, spatio-temporal parameters, joint angles, moments and
//! powers over the sagittal, 3-D preset or model-file path, per-cycle curves, a JSON summary).
//! This file parses the command line, calls the pipeline, writes its files (and, with
//! `--report`, the HTML report of `exodyn report`) and prints the summary.

use std::path::PathBuf;

use anyhow::Context;
use exodyn_gait::trial_analysis::GaitReport;
use exodyn_pipeline::analyze::{AnalyzeOptions, analyze};

use crate::commands::gait;

/// Arguments of `exodyn analyze`.
#[derive(clap::Args)]
pub struct Args {
    /// Trial with markers (and force plates): .c3d, or .trc with --grf.
    pub trial: PathBuf,
    /// Body mass [kg].
    #[arg(long)]
    pub mass: f64,
    /// Body height [m].
    #[arg(long)]
    pub height: f64,
    /// Model: `sagittal` (the Winter-like sagittal leg model: angles, moments, powers and
    /// reactions from the markers alone), `lower_body_3d` (IK and inverse dynamics over the 3-D
    /// multibody preset with its Plug-in-Gait-like markers, scaled to the subject from --mass,
    /// --height and the markers of --static or of the trial itself), or a
    /// model file, `.osim` or `.toml` (as `exodyn scale` writes): IK over its markers and
    /// inverse dynamics over its coordinates. A `.toml` with the lower_body_3d segments and
    /// joints (e.g. the lower_body_3d_scaled.toml an earlier run wrote) takes the 3-D path with
    /// that model as given, not rescaled.
    /// `bipedal_7`: seed 004's 7-segment model, the lower_body_3d preset with spherical hips,
    /// knees and ankles (angles by --cardan, moments in its JCS).
    #[arg(long, default_value = "sagittal")]
    pub model: String,
    /// `--model bipedal_7` only: the Cardan sequence of the joint angles and the JCS of the
    /// moments, over the preset's axes (z flexion, x ad/abduction or inversion, y rotation).
    #[arg(long, default_value = "zxy")]
    pub cardan: String,
    /// Model file only: OpenSim IK setup (InverseKinematicsTool XML) for the marker weights and
    /// coordinate tasks. Default: every model marker found in the trial at weight 1.
    #[arg(long)]
    pub ik_setup: Option<PathBuf>,
    /// Model file only: the foot segments LEFT,RIGHT that the plates' loads go to. Default: the
    /// first pair the model has of calcn_l,calcn_r and foot_l,foot_r.
    #[arg(long, value_delimiter = ',')]
    pub feet: Option<Vec<String>>,
    /// Heel markers for the gait events, LEFT,RIGHT (as `exodyn gait --heel`).
    #[arg(long, value_delimiter = ',')]
    pub heel: Option<Vec<String>>,
    /// Toe markers for the gait events, LEFT,RIGHT (as `exodyn gait --toe`).
    #[arg(long, value_delimiter = ',')]
    pub toe: Option<Vec<String>>,
    /// Pelvis markers for the gait events (as `exodyn gait --pelvis`).
    #[arg(long, value_delimiter = ',')]
    pub pelvis: Option<Vec<String>>,
    /// `--model lower_body_3d` only: a static calibration trial (.c3d or .trc, the same lab as
    /// the trial) on which segment lengths and marker placement are measured. Default: the
    /// walking trial itself.
    #[arg(long = "static", value_name = "STATIC")]
    pub static_trial: Option<PathBuf>,
    /// Ground reactions as an OpenSim .mot (instead of the trial's own plates).
    #[arg(long)]
    pub grf: Option<PathBuf>,
    /// Hip joint centre regression: harrington (needs SACR or PSIS), bell, or davis (needs
    /// --leg-length).
    #[arg(long, default_value = "harrington")]
    pub hip: String,
    /// Leg length ASIS to medial malleolus [m], for --hip davis.
    #[arg(long)]
    pub leg_length: Option<f64>,
    /// Low-pass cut-off for markers and plates [Hz] (4th-order zero-lag Butterworth, the same
    /// for both, CONVENTIONS.md).
    #[arg(long, default_value_t = 6.0)]
    pub lowpass_hz: f64,
    /// Kinematic event detector, as `exodyn gait --events` (default foot-velocity,zeni).
    #[arg(long, value_name = "METHOD[,METHOD]")]
    pub events: Option<String>,
    /// Output folder.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Replace existing output files.
    #[arg(long)]
    pub force: bool,
    /// Also write report.html (as `exodyn report DIR` does).
    #[arg(long)]
    pub report: bool,
}

impl Args {
    /// The pipeline's options.
    fn options(&self) -> AnalyzeOptions {
        AnalyzeOptions {
            trial: self.trial.clone(),
            mass: self.mass,
            height: self.height,
            model: self.model.clone(),
            cardan: self.cardan.clone(),
            ik_setup: self.ik_setup.clone(),
            feet: self.feet.clone(),
            heel: self.heel.clone(),
            toe: self.toe.clone(),
            pelvis: self.pelvis.clone(),
            static_trial: self.static_trial.clone(),
            grf: self.grf.clone(),
            hip: self.hip.clone(),
            leg_length: self.leg_length,
            lowpass_hz: self.lowpass_hz,
            events: self.events.clone(),
        }
    }
}

/// Runs `exodyn analyze`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let a = analyze(&args.options())?;
    for w in &a.read_warnings {
        eprintln!("warning: {w}");
    }
    // the folder itself is made at the end, in one step with all its files (`OutputSet::folder`)
    if args.output.exists() && !args.output.is_dir() {
        anyhow::bail!("{} exists and is not a folder: give -o a folder", args.output.display());
    }
    if let Some(parent) = args.output.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("creating {}", parent.display()))?;
    }
    let mut out = a.output_set(&args.output, args.force)?;
    let mut written = a.listed.clone();
    if args.report {
        let text = |name: &str| a.file(name).map(|f| f.text.as_str());
        let summary = text("summary.json").context("the analysis made no summary.json")?;
        let cycles = text("cycles.csv");
        let mut inputs =
            vec![(args.output.join("summary.json").display().to_string(), summary.as_bytes())];
        inputs.extend(
            cycles.map(|c| (args.output.join("cycles.csv").display().to_string(), c.as_bytes())),
        );
        let html = super::report::page(&args.output, cycles, summary, None, &inputs)?;
        out.add(args.output.join("report.html"), html)?;
        written.push("report.html".into());
    }
    out.commit()?;

    print!("{}", gait::summary_text(&GaitReport { warnings: Vec::new(), ..a.report.clone() }));
    println!(
        "kinematics: {}; kinetics: {}",
        if a.kinematics { "yes" } else { "no" },
        if a.kinetics { "yes" } else { "no" }
    );
    for m in &a.messages {
        println!("note: {m}");
    }
    println!("wrote {} in {}", written.join(", "), args.output.display());
    Ok(())
}
