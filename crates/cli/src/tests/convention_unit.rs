//! Unit tests of `convention`.

use super::*;
use clap::Command;

/// Long names no visible option may have (docs/cli.md, "One spelling per concept"): the
/// concept's one name is on the right.
const OUTSIDE: &[(&str, &str)] = &[
    ("filter-hz", "lowpass-hz"),
    ("cutoff", "lowpass-hz"),
    ("threshold-n", "threshold"),
    ("pop", "population"),
    ("body-mass", "mass"),
    ("ik-setup", "setup"),
    ("output-file", "-o/--output"),
    ("out", "-o/--output"),
    ("input", "a positional input"),
    ("z-up", "vertical"),
    ("up", "vertical"),
    ("rng-seed", "seed"),
];

/// Kept for now, each with its reason (docs/cli.md lists them as open).
const EXCEPTIONS: &[(&str, &str)] = &[
    // `--output` names the output column of the training table there
    ("anfis train", "output-file"),
    // a boolean; `--vertical AXIS` needs a type change in the body (issue #21, open)
    ("ik", "z-up"),
    // analyze_identity (#19) hashes analyze's stderr and provenance (the command line):
    // renaming to `--setup` changes its fixture, to be done with it
    ("analyze", "ik-setup"),
    // `-i/--input` or `--analysis`: two named alternatives (docs/cli.md: named when
    // there is no one main input)
    ("device", "input"),
    // `-i/--input STATES.csv`, the one main input, named (to become positional)
    ("dyn", "input"),
    ("effort", "input"),
];

fn walk(cmd: &Command, path: &str, out: &mut Vec<(String, Command)>) {
    for sub in cmd.get_subcommands() {
        let p = if path.is_empty() {
            sub.get_name().to_string()
        } else {
            format!("{path} {}", sub.get_name())
        };
        out.push((p.clone(), sub.clone()));
        walk(sub, &p, out);
    }
}

fn all() -> Vec<(String, Command)> {
    let mut cmd = crate::cli();
    cmd.build();
    let mut subs = Vec::new();
    walk(&cmd, "", &mut subs);
    subs
}

/// Every option of every subcommand follows docs/cli.md: kebab-case long names, none of the
/// spellings outside the convention, `-o/--output` for an output path, `-o` for nothing
/// else, deprecated spellings hidden.
#[test]
fn every_subcommand_follows_the_convention() {
    let subs = all();
    assert!(subs.len() >= 30, "{} subcommands", subs.len());
    let mut bad = Vec::new();
    for (path, sub) in &subs {
        for a in sub.get_arguments() {
            let Some(long) = a.get_long() else { continue };
            let ok_case =
                long.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
                    && !long.starts_with('-')
                    && !long.ends_with('-')
                    && !long.contains("--");
            if !ok_case {
                bad.push(format!("exodyn {path} --{long}: not kebab-case"));
            }
            let excepted = EXCEPTIONS
                .iter()
                .any(|(p, l)| (path == p || path.starts_with(&format!("{p} "))) && *l == long);
            if let Some((_, want)) = OUTSIDE.iter().find(|(o, _)| *o == long)
                && !excepted
                && !a.is_hide_set()
            {
                bad.push(format!("exodyn {path} --{long}: outside the convention, use {want}"));
            }
            if long == "output" && a.get_action().takes_values() && a.get_short() != Some('o') {
                // anfis train's `--output` is a column name, not a path
                if path != "anfis train" {
                    bad.push(format!("exodyn {path} --output: give it the short -o"));
                }
            }
            // anfis train: `-o/--output-file`, its `--output` is a column (docs/cli.md, open)
            if a.get_short() == Some('o') && long != "output" && path != "anfis train" {
                bad.push(format!("exodyn {path} -o is --{long}: -o is always --output"));
            }
            for alias in a.get_all_aliases().unwrap_or_default() {
                if OUTSIDE.iter().any(|(o, _)| *o == alias)
                    && !DEPRECATED
                        .iter()
                        .any(|(p, old, new)| p == path && *old == alias && *new == long)
                {
                    bad.push(format!("exodyn {path} --{alias}: an old spelling not in DEPRECATED"));
                }
            }
            if a.get_visible_aliases().is_some_and(|v| !v.is_empty()) {
                bad.push(format!(
                    "exodyn {path} --{long}: aliases are hidden (deprecated spellings)"
                ));
            }
        }
    }
    assert!(bad.is_empty(), "{} options outside docs/cli.md:\n{}", bad.len(), bad.join("\n"));
}

/// Each DEPRECATED entry is a hidden alias of its new spelling in that subcommand, and
/// the old spelling still parses.
#[test]
fn deprecated_spellings_are_hidden_aliases_that_still_work() {
    let subs = all();
    for (path, old, new) in DEPRECATED {
        let (_, sub) =
            subs.iter().find(|(p, _)| p == path).unwrap_or_else(|| panic!("no subcommand {path}"));
        let a = sub
            .get_arguments()
            .find(|a| a.get_long() == Some(new))
            .unwrap_or_else(|| panic!("exodyn {path} has no --{new}"));
        assert!(
            a.get_all_aliases().unwrap_or_default().contains(old),
            "exodyn {path} --{new} lacks the alias --{old}"
        );
        let args: Vec<String> = std::iter::once("exodyn".to_string())
            .chain(path.split(' ').map(String::from))
            .chain([format!("--{old}"), "1".into()])
            .collect();
        let w = deprecation_warnings(&args);
        assert_eq!(w.len(), 1, "{args:?}");
        assert!(w[0].contains(&format!("--{new}")), "{}", w[0]);
    }
    let none = deprecation_warnings(&["exodyn".into(), "convert".into(), "--lowpass-hz".into()]);
    assert!(none.is_empty());
}
