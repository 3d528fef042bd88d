//! `exodyn doe <ccd|bbd|factorial|lhs>`: writes a design of experiments as a CSV table ready
//! for an FE tool to fill in (one row per run, a column per factor, empty output columns).

use crate::exit::UsageError;
use exodyn_report::Provenance;
use exodyn_surrogate::doe::{self, Alpha, CcdKind, Design, Factor};
use std::path::PathBuf;

/// Arguments of `exodyn doe`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    design: DesignArgs,
}

/// Options shared by every design.
#[derive(clap::Args, Clone)]
struct Common {
    /// A factor and its bounds in natural units, NAME=LOW:HIGH (repeat, in order), e.g. P1=27:33.
    #[arg(long = "bounds", value_name = "NAME=LOW:HIGH", required = true)]
    bounds: Vec<String>,
    /// Output columns to leave empty for the FE tool, comma-separated (e.g. P7,P8,P9).
    #[arg(long, value_delimiter = ',')]
    outputs: Vec<String>,
    /// Write coded units (−1 … +1 between the bounds) instead of natural units.
    #[arg(long)]
    coded: bool,
    /// Output CSV file (a provenance sidecar <file>.json is written beside it).
    #[arg(short, long)]
    output: PathBuf,
    /// Overwrite existing output files.
    #[arg(long)]
    force: bool,
}

#[derive(clap::Subcommand)]
enum DesignArgs {
    /// Central composite design: factorial core + 2k axial points + centre points.
    Ccd {
        #[command(flatten)]
        common: Common,
        /// circumscribed (axial at ±α outside the bounds), inscribed (axial at the bounds,
        /// factorial at ±1/α) or face-centred (α = 1).
        #[arg(long, default_value = "circumscribed")]
        kind: String,
        /// α: rotatable (n_F^¼), spherical (√k), orthogonal, or a number.
        #[arg(long, default_value = "rotatable")]
        alpha: String,
        /// Generators of a fractional core, e.g. F=ABCDE (letters name the factors in order);
        /// default: full core for k ≤ 4, half fraction for 5 ≤ k ≤ 7.
        #[arg(long, value_delimiter = ',')]
        generators: Option<Vec<String>>,
        /// Number of centre points.
        #[arg(long, default_value_t = 1)]
        center: usize,
    },
    /// Box–Behnken design (k ≥ 3).
    Bbd {
        #[command(flatten)]
        common: Common,
        /// Number of centre points.
        #[arg(long, default_value_t = 3)]
        center: usize,
    },
    /// Two-level full or fractional factorial (Yates order).
    Factorial {
        #[command(flatten)]
        common: Common,
        /// Generators of a fraction, e.g. E=ABCD,F=-ABC; none = full factorial.
        #[arg(long, value_delimiter = ',')]
        generators: Vec<String>,
    },
    /// Latin hypercube optimised by maximin distance (seeded, deterministic).
    Lhs {
        #[command(flatten)]
        common: Common,
        /// Number of runs.
        #[arg(long)]
        runs: usize,
        /// Seed of the random generator.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Swap trials of the maximin optimisation.
        #[arg(long, default_value_t = 20000)]
        iterations: usize,
    },
}

/// Parses `NAME=LOW:HIGH`.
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

/// Runs `exodyn doe`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let common = match &args.design {
        DesignArgs::Ccd { common, .. }
        | DesignArgs::Bbd { common, .. }
        | DesignArgs::Factorial { common, .. }
        | DesignArgs::Lhs { common, .. } => common,
    };
    let factors: Vec<Factor> =
        common.bounds.iter().map(|b| parse_bound(b)).collect::<Result<_, _>>()?;
    exodyn_surrogate::doe::validate_factors(&factors).map_err(|e| UsageError(e.to_string()))?;
    // the designs see only command-line values: what they refuse is a usage error (exit 2)
    let usage = |e: exodyn_surrogate::doe::DoeError| UsageError(e.to_string());
    let (common, design, settings): (Common, Design, Vec<(&str, String)>) = match args.design {
        DesignArgs::Ccd { common, kind, alpha, generators, center } => {
            let k = common.bounds.len();
            let kind_v = match kind.as_str() {
                "circumscribed" => CcdKind::Circumscribed,
                "inscribed" => CcdKind::Inscribed,
                "face-centred" | "face-centered" | "face" => CcdKind::FaceCentred,
                _ => {
                    return Err(UsageError(format!(
                        "--kind {kind}: use circumscribed, inscribed or face-centred"
                    ))
                    .into());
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
            let d = doe::central_composite(k, kind_v, alpha_v, generators.as_deref(), center)
                .map_err(usage)?;
            (
                common,
                d,
                vec![("kind", kind), ("alpha", alpha), ("center_points", center.to_string())],
            )
        }
        DesignArgs::Bbd { common, center } => {
            let d = doe::box_behnken(common.bounds.len(), center).map_err(usage)?;
            (common, d, vec![("center_points", center.to_string())])
        }
        DesignArgs::Factorial { common, generators } => {
            let d = doe::fractional_factorial(common.bounds.len(), &generators).map_err(usage)?;
            (common, d, vec![("generators", generators.join(" "))])
        }
        DesignArgs::Lhs { common, runs, seed, iterations } => {
            let d = doe::maximin_lhs(runs, common.bounds.len(), seed, iterations).map_err(usage)?;
            (common, d, vec![("seed", seed.to_string()), ("iterations", iterations.to_string())])
        }
    };
    let factors: Vec<Factor> =
        common.bounds.iter().map(|b| parse_bound(b)).collect::<Result<_, _>>()?;
    exodyn_surrogate::doe::validate_factors(&factors).map_err(|e| UsageError(e.to_string()))?;
    let csv = design.to_csv(&factors, &common.outputs, common.coded);
    let mut prov = Provenance::for_this_run()
        .unit(
            "factors",
            if common.coded {
                "coded (-1 at LOW, +1 at HIGH)"
            } else {
                "natural units of the bounds"
            },
        )
        .setting("design", &design.description)
        .setting("runs", design.len());
    for (k, v) in settings {
        prov = prov.setting(k, v);
    }
    for f in &factors {
        prov = prov.setting(&format!("bounds.{}", f.name), format!("{}:{}", f.low, f.high));
    }
    let side = exodyn_report::write_with_sidecar(&common.output, csv, &prov, common.force)?;
    let mut text =
        format!("{}: {} runs, {} factors\n", design.description, design.len(), factors.len());
    if design.points.iter().flatten().any(|z| z.abs() > 1.0 + 1e-12) {
        text.push_str("note: axial points lie outside the bounds (circumscribed CCD); check the FE model accepts them\n");
    }
    text.push_str(&format!("wrote {} (and {})\n", common.output.display(), side.display()));
    print_out(&text);
    Ok(())
}

/// Writes to stdout, ignoring a closed pipe (e.g. `| head`) instead of panicking.
pub fn print_out(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().write_all(text.as_bytes());
}
