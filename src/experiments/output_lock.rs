//! One writer per output directory: compare, sweep, merge and reproduce hold an exclusive lock on the directory while they write into it.

use std::path::{Path, PathBuf};

use crate::error::{CorralError, Result};

/// An exclusive advisory lock (`flock`) on an output directory, held until
/// it is dropped or the process ends (the kernel lets go of it even after
/// SIGKILL, so no stale lock is ever left behind). A second corral asking
/// for the same directory is refused at once instead of mixing its files
/// with the first's.
#[derive(Debug)]
pub struct OutputLock {
    /// Kept open: the lock lives on this handle.
    _directory: std::fs::File,
    /// The directory locked.
    pub path: PathBuf,
}

impl OutputLock {
    /// Lock the existing directory `dir`, named `flag` in errors; refused
    /// when another process holds it.
    pub fn acquire(dir: &Path, flag: &str) -> Result<Self> {
        let refuse = |problem: String| CorralError::Argument {
            what: format!("{flag} {}", dir.display()),
            problem,
        };
        let directory = std::fs::File::open(dir)
            .map_err(|e| refuse(format!("cannot be opened to lock it: {e}")))?;
        match directory.try_lock() {
            Ok(()) => Ok(Self {
                _directory: directory,
                path: dir.to_owned(),
            }),
            Err(std::fs::TryLockError::WouldBlock) => Err(refuse(
                "another corral is writing there now; wait for it to end or choose another directory"
                    .to_owned(),
            )),
            Err(std::fs::TryLockError::Error(e)) => {
                Err(refuse(format!("cannot be locked for writing: {e}")))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::OutputLock;

    #[test]
    fn a_second_writer_is_refused_until_the_first_lets_go() {
        let dir = std::env::temp_dir().join(format!("corral-lock-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let first = OutputLock::acquire(&dir, "--out").unwrap();
        // A second open file description, as a second process would have.
        let refused = OutputLock::acquire(&dir, "--out").unwrap_err().to_string();
        assert!(
            refused.contains("another corral is writing there"),
            "{refused}"
        );
        assert!(refused.contains("--out"), "{refused}");
        drop(first);
        OutputLock::acquire(&dir, "--out").unwrap();
        let _ = std::fs::remove_dir_all(&dir);
    }
}
