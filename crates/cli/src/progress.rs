//! Feedback on long work: when stderr is a terminal and a command runs longer than
//! [`DELAY`], a spinner with the command's name and the elapsed time is drawn on stderr
//! (indicatif) until the command ends; nothing when stderr is a file or pipe, under `--quiet`,
//! or for commands that finish sooner.

use std::io::IsTerminal as _;
use std::sync::mpsc;
use std::time::Duration;

/// How long a command runs before the spinner appears.
pub const DELAY: Duration = Duration::from_secs(1);

/// A running spinner thread; [`Spinner::finish`] stops and clears it.
pub struct Spinner {
    stop: Option<mpsc::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Spinner {
    /// Starts the delayed spinner for `what` (e.g. `anfis train`), or nothing when `enabled` is
    /// false or stderr is not a terminal.
    pub fn start(what: String, enabled: bool) -> Spinner {
        if !enabled || !std::io::stderr().is_terminal() {
            return Spinner { stop: None, thread: None };
        }
        let (tx, rx) = mpsc::channel::<()>();
        let thread = std::thread::spawn(move || {
            // EXODYN_PROGRESS_DELAY_MS: a shorter delay, for the test that runs under a pty
            let delay = std::env::var("EXODYN_PROGRESS_DELAY_MS")
                .ok()
                .and_then(|v| v.parse().ok())
                .map_or(DELAY, Duration::from_millis);
            if rx.recv_timeout(delay).is_ok() {
                return;
            }
            let bar = indicatif::ProgressBar::new_spinner();
            bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            bar.set_style(
                indicatif::ProgressStyle::with_template("{spinner} exodyn {msg} … {elapsed}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
            );
            bar.set_message(what);
            while rx.recv_timeout(Duration::from_millis(100)).is_err() {
                bar.tick();
            }
            bar.finish_and_clear();
        });
        Spinner { stop: Some(tx), thread: Some(thread) }
    }

    /// Stops the spinner and clears its line (before the command's result is reported).
    pub fn finish(mut self) {
        if let Some(tx) = self.stop.take() {
            let _ = tx.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
