//! Unit tests of `exit`.

/// "caused by: No such file or directory" was printed twice under an error that quotes it.
#[test]
fn a_cause_already_said_is_not_repeated() {
    #[derive(Debug)]
    struct Quoting(std::io::Error);
    impl std::fmt::Display for Quoting {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "x.osim: cannot read the file: {}", self.0)
        }
    }
    impl std::error::Error for Quoting {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.0)
        }
    }
    let io = std::io::Error::from(std::io::ErrorKind::NotFound);
    let e = anyhow::Error::new(Quoting(io)).context("generic model x.osim");
    let lines = super::message_lines(&e);
    let text = lines.join("\n");
    assert_eq!(text.matches("not found").count(), 1, "{text}");
    assert_eq!(lines.len(), 2, "{text}");
    assert!(lines[1].contains("x.osim: cannot read the file"), "{text}");
    // a cause with new information is kept
    let e = anyhow::anyhow!("disk on fire").context("writing y");
    assert_eq!(super::message_lines(&e).len(), 2);
}

#[test]
fn long_lines_are_cut_short_ones_kept() {
    let long = format!("bad value {} here", "x".repeat(1_000_000));
    let c = super::clip(&format!("first\n{long}\nlast"));
    let lines: Vec<&str> = c.lines().collect();
    assert_eq!(lines[0], "first");
    assert_eq!(lines[2], "last");
    assert!(lines[1].starts_with("bad value xxx"));
    assert!(lines[1].ends_with(&format!("… ({} more characters)", long.len() - super::KEEP)));
    assert!(lines[1].chars().count() < super::KEEP + 40);
    // a message of a few hundred characters (a hint listing markers) is kept whole
    let hint = format!("error naming {}", "m".repeat(500));
    assert_eq!(super::clip(&hint), hint);
    assert_eq!(super::clip("short"), "short");
}
