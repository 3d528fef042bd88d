//! Mapping of errors to exit codes.

/// An error in how the command was called (exit code 2), found after argument parsing,
/// e.g. two options that exclude each other. Data errors are any other `anyhow::Error` (exit 1).
/// The pipeline's own, so that its refusals of options are usage errors here too.
pub use exodyn_pipeline::UsageError;

/// Prints the error chain of a failed command to stderr and returns the exit code.
pub fn code(result: anyhow::Result<()>) -> i32 {
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {}", clip(&e.to_string()));
            for cause in e.chain().skip(1) {
                eprintln!("  caused by: {}", clip(&cause.to_string()));
            }
            if e.downcast_ref::<UsageError>().is_some() { 2 } else { 1 }
        }
    }
}

/// Longest message line printed whole [characters]: exodyn's own messages (a file, line and
/// column, the markers a trial has, a hint) fit; a longer line (an echoed line of a file, a name
/// of megabytes) keeps its first [`KEEP`] characters and says how many were cut.
const LONGEST: usize = 1000;
/// Characters kept of a line longer than [`LONGEST`].
const KEEP: usize = 200;

/// `msg` with every line longer than [`LONGEST`] characters cut to its first [`KEEP`].
pub fn clip(msg: &str) -> String {
    let mut out = String::with_capacity(msg.len().min(4096));
    for (k, line) in msg.split('\n').enumerate() {
        if k > 0 {
            out.push('\n');
        }
        let n = line.chars().count();
        if n > LONGEST {
            out.extend(line.chars().take(KEEP));
            out.push_str(&format!("… ({} more characters)", n - KEEP));
        } else {
            out.push_str(line);
        }
    }
    out
}

#[cfg(test)]
mod tests {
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
}
