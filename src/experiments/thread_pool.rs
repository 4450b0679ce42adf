//! The pool of threads that experiments run their trials on, one run per thread at a time.

use crate::error::{CorralError, Result};

/// A pool of `jobs` threads (at least one) for runs side by side.
pub(crate) fn thread_pool(jobs: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| CorralError::Argument {
            what: "--jobs".to_owned(),
            problem: e.to_string(),
        })
}
