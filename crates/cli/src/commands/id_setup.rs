//! `exodyn id --setup Setup_InverseDynamics.xml`: the options an OpenSim Inverse Dynamics tool
//! setup gives ([`exodyn_kinetics::id_setup::IdSetup`]), with the command line's own options
//! taking precedence.

use super::id::Args;
use crate::exit::UsageError;
use anyhow::Context;
use exodyn_kinetics::id_setup::IdSetup;
use std::path::PathBuf;

/// Fills the options `--setup` gives and checks that `--model`, `--coordinates` and `-o` are
/// known (from the command line or the setup).
pub fn resolve(mut args: Args) -> anyhow::Result<Args> {
    if let Some(path) = args.setup.clone() {
        let s = IdSetup::read(&path).with_context(|| format!("setup {}", path.display()))?;
        let missing = |what: &str, opt: &str| {
            anyhow::anyhow!(
                "{}: the setup names no {what} (hint: set it there or pass {opt})",
                path.display()
            )
        };
        if args.model.is_empty() {
            args.model = s
                .model_file
                .clone()
                .ok_or_else(|| missing("model_file", "--model"))?
                .display()
                .to_string();
        }
        if args.coordinates.as_os_str().is_empty() {
            args.coordinates = s
                .coordinates_file
                .clone()
                .ok_or_else(|| missing("coordinates_file", "--coordinates"))?;
        }
        if args.external_loads.is_none() {
            args.external_loads = s.external_loads_file.clone();
        }
        if args.lowpass_hz.is_none() {
            args.lowpass_hz = s.lowpass_hz;
        }
        if let Some([a, b]) = s.time_range {
            args.start = args.start.or(Some(a));
            args.end = args.end.or(Some(b));
        }
        if args.output.as_os_str().is_empty() {
            args.output = s.output_file.clone();
            if let Some(dir) = args.output.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir)
                    .with_context(|| format!("creating the results directory {}", dir.display()))?;
            }
        }
    }
    let need = |empty: bool, opt: &str| -> anyhow::Result<()> {
        if empty {
            return Err(UsageError(format!(
                "{opt} is required (or give --setup Setup_InverseDynamics.xml)"
            ))
            .into());
        }
        Ok(())
    };
    need(args.model.is_empty(), "--model MODEL")?;
    need(args.coordinates.as_os_str().is_empty(), "--coordinates FILE")?;
    need(args.output == PathBuf::new(), "-o/--output FILE")?;
    Ok(args)
}
