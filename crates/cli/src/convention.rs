//! The command-line convention (docs/cli.md): deprecated spellings kept as hidden aliases for
//! one release, with a warning when used, and the test that walks every subcommand's clap
//! definition.

/// `(subcommand path, old spelling, new spelling)` of every deprecated long option; the old
/// one is a hidden alias of the new one.
pub const DEPRECATED: &[(&str, &str, &str)] = &[
    ("convert", "filter-hz", "lowpass-hz"),
    ("angles", "filter-hz", "lowpass-hz"),
    ("gait", "threshold-n", "threshold"),
    ("optimize", "pop", "population"),
    ("fk-compare", "filter-hz", "lowpass-hz"),
    ("linkage simulate", "body-mass", "mass"),
    ("linkage loads", "body-mass", "mass"),
];

/// Warnings for the deprecated spellings in a command line (`exodyn SUB [SUB2] ... --old`).
pub fn deprecation_warnings(args: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    let words: Vec<&str> = args.iter().skip(1).map(String::as_str).collect();
    for (path, old, new) in DEPRECATED {
        let parts: Vec<&str> = path.split(' ').collect();
        if words.len() < parts.len() || words[..parts.len()] != parts[..] {
            continue;
        }
        let flag = format!("--{old}");
        if words.iter().any(|w| *w == flag || w.starts_with(&format!("{flag}="))) {
            out.push(format!(
                "warning: `exodyn {path} --{old}` is deprecated and will be removed in the next release; use --{new}"
            ));
        }
    }
    out
}

#[cfg(test)]
#[path = "tests/convention_unit.rs"]
mod tests;
