//! The `corral` command line: run, check (and later log, inspect, compare) worlds.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::run() {
        Ok(code) => code,
        Err(error) => {
            eprintln!("corral: {error:#}");
            // Every error that reaches here is bad input: a file, key or argument.
            ExitCode::from(2)
        }
    }
}
