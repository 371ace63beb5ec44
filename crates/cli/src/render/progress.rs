//! Progress on a terminal: a bar for campaigns, a spinner for fits; hidden when piped or when
//! JSON is asked for.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

/// A progress bar on a terminal, hidden when piped or when JSON is asked for.
pub fn progress(total: u64, visible: bool) -> ProgressBar {
    let bar = if visible && std::io::stderr().is_terminal() {
        ProgressBar::new(total)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} presses  {per_sec}  {elapsed} (eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// A spinner on a terminal for work of unknown length, hidden when piped or for JSON.
pub fn spinner(visible: bool) -> ProgressBar {
    let bar = if visible && std::io::stderr().is_terminal() {
        ProgressBar::new_spinner()
    } else {
        ProgressBar::hidden()
    };
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar
}
