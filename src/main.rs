//! The `corral` command line: run, check (and later log, inspect, compare) worlds.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    // Output piped into a reader that stops early (`corral inspect LOG |
    // head -n 1`) ends the process quietly, as command-line tools do,
    // instead of panicking in println! on EPIPE. Logs are finished before
    // anything is printed, so no run loses its log this way.
    // SAFETY: called first in main, before any thread exists; restoring the
    // default disposition of SIGPIPE has no other effect on this program.
    // A file-size limit (ulimit -f) makes a write fail with EFBIG, an error
    // the run reports, instead of killing the process with SIGXFSZ.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
    match cli::run() {
        Ok(code) => code,
        Err(error) => {
            // One line: the outermost message plus any cause it does not already spell out.
            let mut line = error.to_string();
            for cause in error.chain().skip(1) {
                let cause = cause.to_string();
                if !line.contains(&cause) {
                    line = format!("{line}: {cause}");
                }
            }
            // One line even when a value in it holds a newline, and no
            // byte from a file (a NUL, an ESC sequence) acts on the terminal.
            eprintln!("corral: {}", cli::printable(&line, false));
            // Every error that reaches here is bad input: a file, key or argument.
            ExitCode::from(2)
        }
    }
}
