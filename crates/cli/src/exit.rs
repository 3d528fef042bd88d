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
            eprintln!("error: {e}");
            for cause in e.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            if e.downcast_ref::<UsageError>().is_some() { 2 } else { 1 }
        }
    }
}
