//! The library's error type: every variant carries the facts (file, key, value) a user needs.

use std::path::PathBuf;

/// Everything that can go wrong before or around a run. How a run *ended*
/// (captured, escaped, timed out) is not an error: see [`crate::metrics::Outcome`].
#[derive(Debug, thiserror::Error)]
pub enum CorralError {
    /// A file could not be read (missing, unreadable, not a regular file).
    #[error("{path}: cannot read file: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("{path}: cannot write file: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax errors, unknown keys and type errors, with line and column.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A value that parses but makes no sense (negative radius, R < 2r...).
    #[error("{path}: key `{key}`: {problem}")]
    Invalid {
        /// The world file.
        path: PathBuf,
        /// The key, dotted from the top (`hunters.count`, `faults[2].at_s`).
        key: String,
        /// What is wrong with its value.
        problem: String,
    },
    /// Spawning could not place the requested robots.
    #[error("{path}: key `{key}`: {problem}")]
    Spawn {
        /// The world file.
        path: PathBuf,
        /// The key that asked for what cannot fit.
        key: String,
        /// What could not be placed, and why.
        problem: String,
    },
    /// A log that is not a readable corral MCAP file, or could not be written.
    #[error("{path}: MCAP: {message}")]
    Log {
        /// The log.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An argument or setting that makes no sense (`--jobs 0`, `--shard 3/2`).
    #[error("{what}: {problem}")]
    Argument {
        /// The argument, as the user wrote it.
        what: String,
        /// What is wrong with it.
        problem: String,
    },
    /// The live view's server could not start (a port in use, say).
    #[error("--live {address}: {message}")]
    Live {
        /// The address asked for.
        address: String,
        /// Why the server could not start.
        message: String,
    },
}

/// corral's result type.
pub type Result<T, E = CorralError> = std::result::Result<T, E>;
