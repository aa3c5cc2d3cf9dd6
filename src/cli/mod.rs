//! The subcommands, one file each; `main.rs` holds the argument types and the dispatch.

pub mod calibrate;
pub mod check;
pub mod estimate;
pub mod plot;
pub mod run;
pub mod run_folder;
pub mod sweep;

/// For the commands that only print (check, estimate, plot, calibrate): a closed stdout
/// (`flexdem estimate … | head -1`) ends the process quietly, as it does for other Unix
/// tools, instead of the panic Rust's ignored SIGPIPE turns it into. `run` and `sweep`
/// keep SIGPIPE ignored: a run must write its files to the end whatever its terminal does.
pub fn quiet_on_closed_stdout() {
    #[cfg(unix)]
    // SAFETY: called once at start-up, before any thread is spawned; SIG_DFL is a valid handler.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
