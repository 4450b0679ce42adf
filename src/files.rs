//! Files in and out: inputs that must be regular files, and outputs that appear whole or not at all (written beside their final name, then renamed).

use std::path::{Path, PathBuf};

use crate::error::{CorralError, Result};

/// Read a whole input file, refusing anything but a regular file (a FIFO
/// would block forever, a device could stream without end).
pub fn read_regular_file(path: &Path) -> Result<Vec<u8>> {
    let read_error = |source| CorralError::Read {
        path: path.to_owned(),
        source,
    };
    let metadata = std::fs::metadata(path).map_err(read_error)?;
    if !metadata.is_file() {
        return Err(read_error(std::io::Error::other("not a regular file")));
    }
    std::fs::read(path).map_err(read_error)
}

/// The temporary name `path` is written under before the rename.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(format!(".partial-{}", std::process::id()));
    path.with_file_name(name)
}

/// Write `bytes` to `path` so that `path` is either its old content or all
/// of the new: a run killed mid-write leaves only a `.partial-<pid>` file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let write_error = |source: std::io::Error| CorralError::Write {
        path: path.to_owned(),
        source,
    };
    let partial = partial_path(path);
    std::fs::write(&partial, bytes).map_err(write_error)?;
    std::fs::rename(&partial, path).map_err(write_error)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_whole_and_leaves_no_partial_file() {
        let dir = std::env::temp_dir().join(format!("corral-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("trials.csv");
        write_atomically(&path, b"old").unwrap();
        write_atomically(&path, b"new content").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new content");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("trials.csv")]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
