//! Errors of the kinetics crate.

/// What went wrong in a kinematic or kinetic computation, with what to do about it.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum KineticsError {
    /// Points that should span a frame coincide, are collinear or missing.
    #[error("cannot build a segment frame: {what}; check the markers (gaps, swapped labels)")]
    DegenerateFrame {
        /// Which construction failed and why.
        what: String,
    },
    /// Fewer usable markers than the method needs.
    #[error(
        "only {found} usable markers, {needed} needed; fill gaps or add markers to the segment"
    )]
    TooFewMarkers {
        /// Markers with finite coordinates.
        found: usize,
        /// Minimum needed.
        needed: usize,
    },
    /// Fewer frames than the method needs.
    #[error("only {found} frames, {needed} needed")]
    TooFewFrames {
        /// Frames given.
        found: usize,
        /// Minimum needed.
        needed: usize,
    },
    /// Inputs of different lengths.
    #[error("inputs do not match: {what}")]
    Mismatch {
        /// Which lengths differ.
        what: String,
    },
    /// An input value out of its valid range.
    #[error("invalid input: {what}; {hint}")]
    InvalidInput {
        /// The value and its name.
        what: String,
        /// What to do.
        hint: String,
    },
}
