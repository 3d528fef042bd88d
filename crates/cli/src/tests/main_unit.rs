//! Unit tests of `main`.

use super::*;

/// clap's own consistency checks over every subcommand (the deferred arguments included).
#[test]
fn command_line_passes_clap_checks() {
    cli().debug_assert();
}

/// Every listed subcommand builds its arguments and answers `--help` as clap derive did:
/// the subcommand's own line as its description.
#[test]
fn every_subcommand_has_its_arguments_and_line() {
    let mut names: Vec<_> = SUBCOMMANDS.iter().map(|s| s.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), SUBCOMMANDS.len(), "duplicate subcommand names");
    let mut cmd = cli();
    cmd.build();
    for s in SUBCOMMANDS {
        let sub = cmd.find_subcommand(s.name).expect("listed subcommand"); // ok: test
        assert_eq!(sub.get_about().map(|a| a.to_string()).as_deref(), Some(s.about));
        // beyond clap's own --help: the subcommand's arguments or its own subcommands
        let own = sub.get_arguments().filter(|a| a.get_id() != "help").count()
            + sub.get_subcommands().count();
        assert!(own > 0, "exodyn {} has no arguments", s.name);
    }
    let err = cli().try_get_matches_from(["exodyn", "id", "--no-such-flag"]).unwrap_err();
    assert_eq!(err.exit_code(), 2);
}
