//! The `corral` command line: run, check (and later log, inspect, compare) worlds.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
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
            eprintln!("corral: {line}");
            // Every error that reaches here is bad input: a file, key or argument.
            ExitCode::from(2)
        }
    }
}
