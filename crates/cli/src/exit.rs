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
            for line in message_lines(&e) {
                eprintln!("{line}");
            }
            if e.downcast_ref::<UsageError>().is_some() { 2 } else { 1 }
        }
    }
}

/// The lines printed for a failed command: `error: …`, then each cause not already said by
/// the lines before it (an error that quotes its source, as `cannot read the file: No such file
/// or directory`, would otherwise print the source's text again).
pub fn message_lines(e: &anyhow::Error) -> Vec<String> {
    let mut said = e.to_string();
    let mut lines = vec![format!("error: {}", clip(&said))];
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if said.contains(&c) {
            continue;
        }
        lines.push(format!("  caused by: {}", clip(&c)));
        said.push('\n');
        said.push_str(&c);
    }
    lines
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
#[path = "tests/exit_unit.rs"]
mod tests;
