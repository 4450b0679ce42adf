//! No file in src/ grows past about 400 lines, as the house style and
//! docs/architecture.md ask: a file that does has several roles to split.

use std::fs;
use std::path::{Path, PathBuf};

/// The most lines a file in src/ may have, unit tests included.
const MAX_LINES: usize = 400;

fn rust_files(dir: &Path, files: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, files);
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
}

#[test]
fn no_file_in_src_is_over_400_lines() {
    let mut files = Vec::new();
    rust_files(Path::new("src"), &mut files);
    assert!(files.len() > 50, "found only {} files", files.len());
    files.sort();
    let long: Vec<(String, usize)> = files
        .iter()
        .map(|f| {
            (
                f.display().to_string(),
                fs::read_to_string(f).unwrap().lines().count(),
            )
        })
        .filter(|(_, lines)| *lines > MAX_LINES)
        .collect();
    assert!(long.is_empty(), "files over {MAX_LINES} lines: {long:?}");
}
