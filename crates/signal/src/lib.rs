//! Signal processing for motion capture: Butterworth filters and zero-lag filtering, the
//! OpenSim-compatible IIR variant, gap filling, resampling, derivatives, smoothing splines,
//! cycle normalisation and comparison metrics. One algorithm per file; the theory is in
//! `docs/theory/signal.md` (equation numbers are cited in each item's doc).
//!
//! Functions that run over samples write into caller buffers or re-use an internal buffer
//! ([`ZeroLag`]); none allocates inside its per-sample loop. Bad input (too short, NaN, a
//! cut-off at or above Nyquist) is a [`SignalError`], never a panic.

mod bspline;
pub mod butterworth;
pub mod cubic_spline;
pub mod cycles;
pub mod derivative;
pub mod error;
pub mod filtfilt;
pub mod gap_fill;
pub mod gcv_spline;
pub mod metrics;
pub mod opensim_iir;
pub mod opensim_kinematics;
pub mod resample;
pub mod smoothing_spline;

pub use butterworth::{BandType, Biquad, Sos, butterworth};
pub use cubic_spline::{CubicSpline, EndCondition};
pub use cycles::{CyclePeaks, DEFAULT_CYCLE_POINTS, cycle_period_from_peaks, normalize_cycle};
pub use derivative::{central_difference, second_difference};
pub use error::{MAX_RESAMPLE_FACTOR, Result, SignalError, resample_count};
pub use filtfilt::{ZeroLag, double_pass_correction, filtfilt};
pub use gap_fill::{DEFAULT_MAX_GAP, Gap, GapReport, fill_gaps};
pub use gcv_spline::{GcvBasis, GcvSpline, SplineWeights};
pub use metrics::{max_abs_deviation, pearson, rmse, rmse_2d};
pub use opensim_iir::{opensim_filter_padded, opensim_lowpass_iir, opensim_storage_lowpass};
pub use opensim_kinematics::{OpensimKinematics, opensim_id_kinematics};
pub use resample::{Interpolation, resample, resample_uniform};
pub use smoothing_spline::{SmoothingSpline, woltring_p_for_cutoff};
