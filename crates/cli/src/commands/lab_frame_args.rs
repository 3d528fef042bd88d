//! `--frame lab|opensim`, `--vertical AXIS` and `--forward AXIS` of `convert` and `grf`: the
//! frame of the written coordinates ([`exodyn_mocap::lab_frame`]).

use crate::exit::UsageError;
use exodyn_mocap::lab_frame::Axis;
use exodyn_pipeline::lab_frame::FrameRequest;

/// The frame of the written coordinates.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FrameArg {
    /// The lab frame of the input file, unchanged.
    #[default]
    Lab,
    /// OpenSim's ground: y up, x forward (the detected progression direction), z right.
    Opensim,
}

/// The request for OpenSim's ground, or `None` for `--frame lab` (where `--vertical` and
/// `--forward` are refused: they would do nothing). Axis spellings are usage errors (exit 2).
pub fn request(
    frame: FrameArg,
    vertical: Option<&str>,
    forward: Option<&str>,
) -> anyhow::Result<Option<FrameRequest>> {
    if frame == FrameArg::Lab {
        if vertical.is_some() || forward.is_some() {
            return Err(UsageError(
                "--vertical and --forward choose the axes of --frame opensim; add --frame opensim"
                    .into(),
            )
            .into());
        }
        return Ok(None);
    }
    let vertical =
        Axis::parse(vertical.unwrap_or("z")).map_err(|e| UsageError(format!("--vertical: {e}")))?;
    let forward = match forward {
        Some(f) => Some(Axis::parse(f).map_err(|e| UsageError(format!("--forward: {e}")))?),
        None => None,
    };
    Ok(Some(FrameRequest { vertical, forward }))
}
