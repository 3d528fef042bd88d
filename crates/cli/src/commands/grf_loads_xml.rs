//! What `exodyn grf` adds for OpenSim: the plates' loads rotated to OpenSim's ground
//! (`--frame opensim`) and the ExternalLoads XML (`--external-loads`, `--apply BODY=PLATE`).

use crate::exit::UsageError;
use exodyn_mocap::external_loads_xml::{ExternalForceSpec, write_external_loads};
use exodyn_report::Provenance;
use std::path::Path;

/// `--apply BODY=PLATE` pairs as (body, plate number from 1); refused without `--external-loads`
/// or with it but none given.
pub fn bindings(apply: &[String], xml: bool) -> anyhow::Result<Vec<(String, usize)>> {
    if !xml && !apply.is_empty() {
        return Err(UsageError("--apply binds plates to bodies in the --external-loads XML; add --external-loads FILE.xml".into()).into());
    }
    if xml && apply.is_empty() {
        return Err(UsageError("--external-loads needs at least one --apply BODY=PLATE, e.g. --apply calcn_r=plate1 --apply calcn_l=plate2".into()).into());
    }
    let mut out = Vec::new();
    for a in apply {
        let bad = || {
            UsageError(format!("--apply {a:?}: give BODY=PLATE, e.g. calcn_r=plate1 or calcn_r=1"))
        };
        let (body, plate) = a.split_once('=').ok_or_else(bad)?;
        let n: usize = plate.trim().trim_start_matches("plate").parse().map_err(|_| bad())?;
        if body.trim().is_empty() || n == 0 {
            return Err(bad().into());
        }
        if out.iter().any(|(_, p)| *p == n) {
            return Err(UsageError(format!("--apply: plate {n} is bound twice")).into());
        }
        out.push((body.trim().to_string(), n));
    }
    Ok(out)
}

/// The ExternalLoads XML for the bound plates, its datafile the MOT `mot` (by file name when
/// both files share a folder, else by absolute path).
pub fn external_loads(
    xml: &Path,
    mot: &Path,
    bindings: &[(String, usize)],
    n_plates: usize,
    prov: &Provenance,
) -> anyhow::Result<String> {
    let mut forces = Vec::new();
    for (body, n) in bindings {
        if *n > n_plates {
            anyhow::bail!("--apply {body}=plate{n}: the trial has {n_plates} plate(s)");
        }
        forces.push(ExternalForceSpec {
            name: format!("plate{n}"),
            body: body.clone(),
            prefix: format!("plate{n}_"),
        });
    }
    let dir = |p: &Path| p.parent().map(|d| d.to_path_buf()).unwrap_or_default();
    let datafile = if dir(xml) == dir(mot) {
        mot.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
    } else {
        std::path::absolute(mot).unwrap_or_else(|_| mot.to_path_buf()).display().to_string()
    };
    Ok(write_external_loads(&forces, &datafile, &prov.sto_lines()))
}
