//! Where a run log's MCAP bytes go: a file, or memory.

use std::fs::File;
use std::io::{Cursor, Seek, SeekFrom, Write};

/// Where the MCAP bytes go: a file (written under a partial name and renamed
/// when finished) or memory (tests, `verify`'s replay).
pub enum LogTarget {
    File(File),
    Memory(Cursor<Vec<u8>>),
}

impl Write for LogTarget {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Self::File(f) => f.write(buf),
            Self::Memory(m) => m.write(buf),
        }
    }
    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        match self {
            Self::File(f) => f.write_all(buf),
            Self::Memory(m) => m.write_all(buf),
        }
    }
    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Self::File(f) => f.flush(),
            Self::Memory(m) => m.flush(),
        }
    }
}

impl Seek for LogTarget {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        match self {
            Self::File(f) => f.seek(pos),
            Self::Memory(m) => m.seek(pos),
        }
    }
}

impl Default for LogTarget {
    fn default() -> Self {
        Self::Memory(Cursor::new(Vec::new()))
    }
}
