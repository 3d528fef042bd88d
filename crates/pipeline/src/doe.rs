//! Designs of experiments (`exodyn doe <ccd|bbd|factorial|lhs>`): the design chosen by its
//! options ([`design`]), as a CSV table ready for an FE tool to fill in; and the factor bounds
//! as the command line writes them (`NAME=LOW:HIGH`, natural units), read here for `exodyn doe`
//! and for the search bounds of `exodyn optimize`.

use exodyn_surrogate::doe::{self, Alpha, CcdKind, Design, Factor};

use crate::UsageError;

/// Parses `NAME=LOW:HIGH` (bounds in the factor's natural unit), e.g. `P1=27:33`; it does not
/// check LOW ≤ HIGH (the callers do, with their own messages).
pub fn parse_bound(text: &str) -> Result<Factor, UsageError> {
    let bad = || UsageError(format!("--bounds {text:?}: write NAME=LOW:HIGH, e.g. P1=27:33"));
    let (name, range) = text.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
    let low: f64 = lo.trim().parse().map_err(|_| bad())?;
    let high: f64 = hi.trim().parse().map_err(|_| bad())?;
    let name = name.trim();
    if name.is_empty() {
        return Err(bad());
    }
    Ok(Factor { name: name.to_string(), low, high })
}

/// Which design to build, with its own settings (the subcommands of `exodyn doe`).
#[derive(Debug, Clone, PartialEq)]
pub enum DesignKind {
    /// Central composite design: factorial core, 2k axial points, centre points.
    Ccd {
        /// `circumscribed`, `inscribed` or `face-centred` (also `face-centered`, `face`).
        kind: String,
        /// α: `rotatable` (n_F^¼), `spherical` (√k), `orthogonal`, or a number (coded units).
        alpha: String,
        /// Generators of a fractional core, e.g. `F=ABCDE`; `None`: the default core.
        generators: Option<Vec<String>>,
        /// Number of centre points.
        center: usize,
    },
    /// Box–Behnken design (k ≥ 3).
    Bbd {
        /// Number of centre points.
        center: usize,
    },
    /// Two-level full or fractional factorial (Yates order).
    Factorial {
        /// Generators of a fraction, e.g. `E=ABCD`; empty: the full factorial.
        generators: Vec<String>,
    },
    /// Latin hypercube optimised by maximin distance.
    Lhs {
        /// Number of runs.
        runs: usize,
        /// Seed of the random generator.
        seed: u64,
        /// Swap trials of the maximin optimisation.
        iterations: usize,
    },
}

/// The options of `exodyn doe`: the design, its factors and the table to make of it.
#[derive(Debug, Clone, PartialEq)]
pub struct DoeOptions {
    /// The design and its settings.
    pub kind: DesignKind,
    /// The factors in order, `NAME=LOW:HIGH` in natural units.
    pub bounds: Vec<String>,
    /// Output columns to leave empty in the table (for the FE tool to fill in).
    pub outputs: Vec<String>,
    /// Table in coded units (−1 at LOW, +1 at HIGH) instead of natural units.
    pub coded: bool,
}

/// A design of experiments and its table.
#[derive(Debug, Clone)]
pub struct DoeTable {
    /// The design in coded units.
    pub design: Design,
    /// The factors, natural units.
    pub factors: Vec<Factor>,
    /// The CSV table: one row per run, a column per factor (natural or coded units), then the
    /// empty output columns.
    pub csv: String,
    /// The design's settings, for the provenance record (name, value).
    pub settings: Vec<(&'static str, String)>,
    /// Some run lies outside the bounds (the axial points of a circumscribed CCD).
    pub outside_bounds: bool,
}

/// Builds the design of `opts`: what the designs refuse is a [`UsageError`] (they see only
/// option values).
pub fn design(opts: &DoeOptions) -> Result<DoeTable, UsageError> {
    let factors: Vec<Factor> =
        opts.bounds.iter().map(|b| parse_bound(b)).collect::<Result<_, _>>()?;
    doe::validate_factors(&factors).map_err(|e| UsageError(e.to_string()))?;
    let usage = |e: doe::DoeError| UsageError(e.to_string());
    let k = opts.bounds.len();
    let (design, settings): (Design, Vec<(&'static str, String)>) = match &opts.kind {
        DesignKind::Ccd { kind, alpha, generators, center } => {
            let kind_v = match kind.as_str() {
                "circumscribed" => CcdKind::Circumscribed,
                "inscribed" => CcdKind::Inscribed,
                "face-centred" | "face-centered" | "face" => CcdKind::FaceCentred,
                _ => {
                    return Err(UsageError(format!(
                        "--kind {kind}: use circumscribed, inscribed or face-centred"
                    )));
                }
            };
            let alpha_v = match alpha.as_str() {
                "rotatable" => Alpha::Rotatable,
                "spherical" => Alpha::Spherical,
                "orthogonal" => Alpha::Orthogonal,
                v => Alpha::Value(v.parse().map_err(|_| {
                    UsageError(format!(
                        "--alpha {v}: use rotatable, spherical, orthogonal or a number"
                    ))
                })?),
            };
            let d = doe::central_composite(k, kind_v, alpha_v, generators.as_deref(), *center)
                .map_err(usage)?;
            (
                d,
                vec![
                    ("kind", kind.clone()),
                    ("alpha", alpha.clone()),
                    ("center_points", center.to_string()),
                ],
            )
        }
        DesignKind::Bbd { center } => {
            let d = doe::box_behnken(k, *center).map_err(usage)?;
            (d, vec![("center_points", center.to_string())])
        }
        DesignKind::Factorial { generators } => {
            let d = doe::fractional_factorial(k, generators).map_err(usage)?;
            (d, vec![("generators", generators.join(" "))])
        }
        DesignKind::Lhs { runs, seed, iterations } => {
            let d = doe::maximin_lhs(*runs, k, *seed, *iterations).map_err(usage)?;
            (d, vec![("seed", seed.to_string()), ("iterations", iterations.to_string())])
        }
    };
    let csv = design.to_csv(&factors, &opts.outputs, opts.coded);
    let outside_bounds = design.points.iter().flatten().any(|z| z.abs() > 1.0 + 1e-12);
    Ok(DoeTable { design, factors, csv, settings, outside_bounds })
}
