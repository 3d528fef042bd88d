//! The crate's error type: every variant names what failed (file, field, link, joint, dyad,
//! crank angle) and says what to do.

use std::path::PathBuf;

/// Why a mechanism could not be read, built, assembled or analysed.
#[derive(Debug, thiserror::Error)]
pub enum LinkageError {
    /// The mechanism file could not be read.
    #[error("cannot read mechanism file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The TOML text is not valid or does not match the format (the message has line and column).
    #[error("{file}: {message}\n  hint: see docs/linkage-format.md for the mechanism format")]
    Parse {
        /// File name (or "<string>").
        file: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A field holds a value the format does not allow.
    #[error("{file}: {field}: {message}")]
    Invalid {
        /// File name (or the preset's name).
        file: String,
        /// The offending field, e.g. `joint "C" links`.
        field: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// The mechanism does not have one degree of freedom driven by its driver.
    #[error(
        "{mechanism}: mobility (Grübler) is {mobility}, but one degree of freedom driven by the \
         crank is needed: {hint}"
    )]
    Mobility {
        /// Mechanism name.
        mechanism: String,
        /// 3·(moving links) − 2·(joints): the degrees of freedom before the driver.
        mobility: i64,
        /// What to change.
        hint: String,
    },
    /// A dyad cannot be closed at this input angle: its two outer joints are too far apart
    /// (or too close) for its two link lengths.
    #[error(
        "{mechanism}: dyad {dyad} cannot assemble at crank angle {angle:.6} rad ({deg:.2}°): \
         distance between its outer joints is {distance:.6} m, but the links reach only \
         {min_reach:.6}…{max_reach:.6} m; change the link lengths or the crank range",
        deg = angle.to_degrees()
    )]
    CannotAssemble {
        /// Mechanism name.
        mechanism: String,
        /// Dyad name (its joints, e.g. `B-E-D`).
        dyad: String,
        /// Crank angle [rad].
        angle: f64,
        /// Distance between the outer joints [m].
        distance: f64,
        /// Smallest reachable distance [m].
        min_reach: f64,
        /// Largest reachable distance [m].
        max_reach: f64,
    },
    /// A dyad is at (or passes) a dead-centre (singular) position: its links are aligned, the
    /// branch cannot be followed and velocities are unbounded.
    #[error(
        "{mechanism}: dyad {dyad} passes a dead-centre position at crank angle {angle:.6} rad \
         ({deg:.2}°): its two links are aligned (sine of the transmission angle {sine:.2e}); \
         the branch cannot be followed through it. Change the link lengths",
        deg = angle.to_degrees()
    )]
    DeadCentre {
        /// Mechanism name.
        mechanism: String,
        /// Dyad (or group) name.
        dyad: String,
        /// Crank angle [rad].
        angle: f64,
        /// |sin| of the angle between the dyad's two links (0 at the dead centre).
        sine: f64,
    },
    /// The Newton–Raphson loop-closure solver did not converge.
    #[error(
        "{mechanism}: loop closure of {group} did not converge at crank angle {angle:.6} rad \
         ({deg:.2}°) after {iterations} iterations (residual {residual:.3e} m); the mechanism \
         may not assemble there or may be at a singular position",
        deg = angle.to_degrees()
    )]
    NoConvergence {
        /// Mechanism name.
        mechanism: String,
        /// Group of links solved together.
        group: String,
        /// Crank angle [rad].
        angle: f64,
        /// Iterations done.
        iterations: usize,
        /// Final residual norm [m].
        residual: f64,
    },
    /// A synthesis setting is not usable.
    #[error("synthesis: {0}")]
    Synthesis(String),
}
