//! The key a trial's outputs are trusted by on resume: the SHA-256 of everything the analysis
//! reads and is told — the bytes of the trial, its ground reactions, static trial, model file
//! and IK setup, the settings (mass, height, model, filter, events, …), the exodyn version and
//! the study's output format. Paths enter relative to the manifest's folder, so a study folder
//! moved whole keeps its key; a changed byte or setting changes it.

use std::path::Path;

use anyhow::Context;
use exodyn_report::provenance::sha256_hex;

use crate::manifest::{TrialJob, relative};

/// Version of the per-trial outputs and the study table; part of every key.
pub const FORMAT: u32 = 1;

/// The trial's key (lower-case hex SHA-256). Errors when an input cannot be read (the message
/// names the file).
pub fn trial_key(job: &TrialJob, manifest_dir: &Path) -> anyhow::Result<String> {
    let o = &job.options;
    let mut text = format!(
        "exodyn-study {FORMAT}\nexodyn {}\nid {}\nsubject {}\ncondition {}\n",
        env!("CARGO_PKG_VERSION"),
        job.id,
        job.subject,
        job.condition
    );
    let mut input = |role: &str, p: &Path| -> anyhow::Result<()> {
        let bytes =
            std::fs::read(p).with_context(|| format!("reading {} ({role})", p.display()))?;
        text.push_str(&format!("{role} {} {}\n", relative(manifest_dir, p), sha256_hex(&bytes)));
        Ok(())
    };
    input("trial", &o.trial)?;
    if let Some(p) = &o.grf {
        input("grf", p)?;
    }
    if let Some(p) = &o.static_trial {
        input("static", p)?;
    }
    if let Some(p) = &o.ik_setup {
        input("ik_setup", p)?;
    }
    let model_path = Path::new(&o.model);
    let model = if model_path.is_file() {
        input("model", model_path)?;
        relative(manifest_dir, model_path)
    } else {
        o.model.clone()
    };
    // every setting, in a fixed order, floats by their exact bits
    text.push_str(&format!(
        "mass {:?}\nheight {:?}\nmodel {model}\ncardan {}\nfeet {:?}\nheel {:?}\ntoe {:?}\npelvis {:?}\nhip {}\nleg_length {:?}\nlowpass_hz {:?}\nevents {:?}\n",
        o.mass, o.height, o.cardan, o.feet, o.heel, o.toe, o.pelvis, o.hip, o.leg_length,
        o.lowpass_hz, o.events
    ));
    Ok(sha256_hex(text.as_bytes()))
}
