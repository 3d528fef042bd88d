//! The mechanism an analysis of a planar linkage takes (`exodyn linkage solve|loads|simulate`):
//! a mechanism file or a built-in preset, assembled.

use std::path::Path;

use anyhow::Context;
use exodyn_linkage::presets::{LegGeometry, LegMasses, four_bar, seed003_leg, slider_crank};
use exodyn_linkage::{Branch, Mechanism, MechanismSpec};
use exodyn_report::Provenance;

use crate::UsageError;

/// Refuses a torque-driven mechanism for the analyses that need the crank speed law (`solve`,
/// `loads`).
pub fn speed_driven(mech: &Mechanism) -> anyhow::Result<()> {
    if mech.driver.torque.is_some() {
        anyhow::bail!(
            "{}: the driver is torque-driven (driver.torque is set); solve and loads need the \
             crank speed law: remove driver.torque, or use `exodyn linkage simulate`",
            mech.name
        );
    }
    Ok(())
}

/// Assembles the mechanism; an error names the mechanism file it came from.
pub fn build(file: Option<&Path>, spec: &MechanismSpec) -> anyhow::Result<Mechanism> {
    let m = spec.build();
    match file {
        Some(path) => m.with_context(|| format!("mechanism file {}", path.display())),
        None => Ok(m?),
    }
}

/// The mechanism of a file (TOML, docs/linkage-format.md) or of a built-in `preset`
/// (seed003-leg, four-bar, slider-crank, bars of `density` [kg/m]), its input recorded in
/// `prov`; `steps` crank positions are checked (3 to 1 000 000). Exactly one of `file` and
/// `preset` is given.
pub fn mechanism_spec(
    file: Option<&Path>,
    preset: Option<&str>,
    density: f64,
    steps: usize,
    prov: &mut Provenance,
) -> anyhow::Result<MechanismSpec> {
    Ok(mechanism_spec_with_lengths(file, preset, density, steps, &[], prov)?.0)
}

/// [`mechanism_spec`], then link lengths set as `l_PQ=METRES` (`linkage solve --set`) and the
/// pose assembled from the file's and the set lengths ([`exodyn_linkage::lengths::assemble`]);
/// returns the spec and the warnings of the assembly (a drawn point that disagrees with a
/// stated length).
pub fn mechanism_spec_with_lengths(
    file: Option<&Path>,
    preset: Option<&str>,
    density: f64,
    steps: usize,
    set: &[String],
    prov: &mut Provenance,
) -> anyhow::Result<(MechanismSpec, Vec<String>)> {
    let spec = match (file, preset) {
        (Some(_), Some(_)) => {
            return Err(
                UsageError("give either a mechanism file or --preset, not both".into()).into()
            );
        }
        (None, None) => {
            return Err(UsageError("give a mechanism file or --preset seed003-leg".into()).into());
        }
        (Some(path), None) => {
            prov.add_input(path).with_context(|| format!("cannot read {}", path.display()))?;
            MechanismSpec::read(path)?
        }
        (None, Some(name)) => {
            if !(density.is_finite() && density >= 0.0) {
                return Err(
                    UsageError("--density must be a finite number ≥ 0 [kg/m]".into()).into()
                );
            }
            let masses = LegMasses { linear_density: density };
            let spec = match name {
                "seed003-leg" => seed003_leg(&LegGeometry::seed003(), masses),
                "four-bar" => four_bar(0.04, 0.12, 0.09, 0.10, 0.0, Branch::Left, density),
                "slider-crank" => slider_crank(0.05, 0.20, 0.01, 0.0, density),
                other => {
                    return Err(UsageError(format!(
                        "unknown preset \"{other}\"; presets: seed003-leg, four-bar, slider-crank"
                    ))
                    .into());
                }
            };
            let spec = spec.context("the preset does not assemble")?;
            prov.add_input_bytes(&format!("preset:{name}"), spec.to_toml().as_bytes());
            spec
        }
    };
    let mut spec = spec;
    for kv in set {
        let Some((k, v)) = kv.split_once('=') else {
            return Err(
                UsageError(format!("--set {kv}: expected l_PQ=METRES, e.g. l_FH=0.40")).into()
            );
        };
        let v: f64 = v
            .trim()
            .parse()
            .map_err(|_| UsageError(format!("--set {kv}: \"{v}\" is not a length in metres")))?;
        exodyn_linkage::lengths::resolve(&spec, k.trim())
            .map_err(|e| UsageError(format!("--set {kv}: {e}")))?;
        spec.lengths.insert(k.trim().to_string(), v);
    }
    let shown = file.map(|p| p.display().to_string());
    let (spec, warnings) =
        exodyn_linkage::lengths::assemble(&spec).with_context(|| match &shown {
            Some(f) => format!("mechanism file {f}"),
            None => "the preset with --set".to_string(),
        })?;
    if !(3..=1_000_000).contains(&steps) {
        return Err(UsageError("--steps must be between 3 and 1000000".into()).into());
    }
    Ok((spec, warnings))
}
