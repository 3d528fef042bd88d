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

/// `--frame`, `--vertical` and `--forward`, shared by `convert` and `grf`.
#[derive(clap::Args, Debug, Clone)]
pub struct FrameArgs {
    /// Frame of the written coordinates (and C3D plate corners, forces, points and torques):
    /// `lab` (the input's) or `opensim` (y up, x forward along the detected progression,
    /// z right), so that a z-up trial stands upright in OpenSim.
    #[arg(long, value_enum, default_value_t = FrameArg::Lab)]
    pub frame: FrameArg,
    /// With --frame opensim: the input's vertical axis (x, y or z). Default: z (C3D).
    #[arg(long, value_name = "AXIS")]
    pub vertical: Option<String>,
    /// With --frame opensim: the input's forward axis (+x, -y, …) instead of the progression
    /// detected from the markers (needed for treadmill and standing trials).
    #[arg(long, value_name = "AXIS", allow_hyphen_values = true)]
    pub forward: Option<String>,
}

impl FrameArgs {
    /// The request for OpenSim's ground, or `None` for `--frame lab` ([`request`]).
    pub fn request(&self) -> anyhow::Result<Option<FrameRequest>> {
        request(self.frame, self.vertical.as_deref(), self.forward.as_deref())
    }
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
