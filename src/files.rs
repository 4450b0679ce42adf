//! Files in and out: inputs that must be regular files, and outputs that appear whole or not at all (written beside their final name, then renamed).

use std::path::{Path, PathBuf};

use crate::error::{CorralError, Result};

/// The largest input file corral reads whole (world files, trials.csv,
/// shard.json), bytes: far above any it writes, far below what would
/// exhaust memory.
pub const MAX_INPUT_BYTES: u64 = 256 * 1024 * 1024;

/// Read a whole input file, refusing anything but a regular file (a FIFO
/// would block forever, a device could stream without end) and anything
/// over [`MAX_INPUT_BYTES`]. The file is opened without blocking, so a FIFO
/// put in place after the check cannot hang the read either.
pub fn read_regular_file(path: &Path) -> Result<Vec<u8>> {
    use std::io::Read;
    use std::os::unix::fs::OpenOptionsExt;
    let read_error = |source| CorralError::Read {
        path: path.to_owned(),
        source,
    };
    let metadata = std::fs::metadata(path).map_err(read_error)?;
    if !metadata.is_file() {
        return Err(read_error(std::io::Error::other("not a regular file")));
    }
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .map_err(read_error)?;
    if !file.metadata().map_err(read_error)?.is_file() {
        return Err(read_error(std::io::Error::other("not a regular file")));
    }
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(read_error)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(read_error(std::io::Error::other(format!(
            "larger than the {} MiB corral reads",
            MAX_INPUT_BYTES / (1024 * 1024)
        ))));
    }
    Ok(bytes)
}

/// Read a whole input text file under the rules of [`read_regular_file`].
pub fn read_regular_text(path: &Path) -> Result<String> {
    let bytes = read_regular_file(path)?;
    String::from_utf8(bytes).map_err(|_| CorralError::Read {
        path: path.to_owned(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidData, "not UTF-8 text"),
    })
}

/// Refuse an output `path` that is one of `inputs` (the same file, by any
/// name) or that exists as anything but a regular file: an output may only
/// be a new path or replace a regular file that is not read by the same
/// command. `flag` names the output in the error.
pub fn check_output(path: &Path, inputs: &[&Path], flag: &str) -> Result<()> {
    use std::os::unix::fs::MetadataExt;
    let refuse = |problem: String| CorralError::Argument {
        what: format!("{flag} {}", path.display()),
        problem,
    };
    let Ok(metadata) = std::fs::symlink_metadata(path) else {
        return Ok(());
    };
    let metadata = if metadata.file_type().is_symlink() {
        std::fs::metadata(path)
            .map_err(|e| refuse(format!("a link that cannot be followed: {e}")))?
    } else {
        metadata
    };
    if !metadata.is_file() {
        return Err(refuse(
            "exists and is not a regular file; refusing to replace it".to_owned(),
        ));
    }
    for input in inputs {
        if let Ok(other) = std::fs::metadata(input)
            && other.dev() == metadata.dev()
            && other.ino() == metadata.ino()
        {
            return Err(refuse(format!(
                "is the input {}; refusing to replace it",
                input.display()
            )));
        }
    }
    Ok(())
}

/// Check, before any work, that `path` can be written: it passes
/// [`check_output`] and its directory takes a new file (one is created
/// beside it and removed at once). `flag` names the output in the error.
pub fn check_writable(path: &Path, inputs: &[&Path], flag: &str) -> Result<()> {
    check_output(path, inputs, flag)?;
    let probe = partial_path(path);
    let created = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe);
    match created {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(error) => Err(CorralError::Argument {
            what: format!("{flag} {}", path.display()),
            problem: format!("cannot be written: {error}"),
        }),
    }
}

/// The temporary name `path` is written under before the rename.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(format!(".partial-{}", std::process::id()));
    path.with_file_name(name)
}

/// Write `bytes` to `path` so that `path` is either its old content or all
/// of the new: a run killed mid-write leaves only a `.partial-<pid>` file,
/// and a write that fails removes its partial file. Only a new path or a
/// regular file is replaced (never a device, FIFO or directory).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    check_output(path, &[], "output")?;
    let write_error = |source: std::io::Error| CorralError::Write {
        path: path.to_owned(),
        source,
    };
    let partial = partial_path(path);
    let written = std::fs::write(&partial, bytes).and_then(|()| std::fs::rename(&partial, path));
    if let Err(error) = written {
        let _ = std::fs::remove_file(&partial);
        return Err(write_error(error));
    }
    Ok(())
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

    #[test]
    fn outputs_never_replace_devices_or_inputs() {
        let dir = std::env::temp_dir().join(format!("corral-outputs-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let input = dir.join("w.toml");
        std::fs::write(&input, "seed = 1\n").unwrap();
        let link = dir.join("link.json");
        std::os::unix::fs::symlink(&input, &link).unwrap();
        assert!(check_output(&input, &[&input], "--x").is_err());
        assert!(check_output(&link, &[&input], "--x").is_err());
        assert!(check_output(Path::new("/dev/null"), &[], "--x").is_err());
        assert!(check_output(&dir, &[], "--x").is_err());
        assert!(check_output(&dir.join("new.json"), &[&input], "--x").is_ok());
        assert!(write_atomically(Path::new("/dev/null"), b"x").is_err());
        // A write that fails leaves no partial file behind.
        assert!(write_atomically(&dir.join("missing").join("x.csv"), b"x").is_err());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
