//! The library's error type: every variant carries the facts (file, key, value) a user needs.

use std::path::PathBuf;

/// Everything that can go wrong before or around a run. How a run *ended*
/// (captured, escaped, timed out) is not an error: see [`crate::metrics::Outcome`].
#[derive(Debug, thiserror::Error)]
pub enum CorralError {
    #[error("{path}: cannot read file: {source}")]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: cannot write file: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax errors, unknown keys and type errors, with line and column.
    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },
    /// A value that parses but makes no sense (negative radius, R < 2r...).
    #[error("{path}: key `{key}`: {problem}")]
    Invalid {
        path: PathBuf,
        key: String,
        problem: String,
    },
    /// Spawning could not place the requested robots.
    #[error("{path}: key `{key}`: {problem}")]
    Spawn {
        path: PathBuf,
        key: String,
        problem: String,
    },
    #[error("{path}: MCAP: {message}")]
    Log { path: PathBuf, message: String },
    #[error("{what}: {problem}")]
    Argument { what: String, problem: String },
    /// The live view's server could not start (a port in use, say).
    #[error("--live {address}: {message}")]
    Live { address: String, message: String },
}

pub type Result<T, E = CorralError> = std::result::Result<T, E>;
