//! A buffered file writer that knows its own position, so asking for it costs no system call.
//!
//! The MCAP writer asks for the stream position before and after nearly
//! every record outside the chunks (one message index per channel per
//! chunk, the summary), and `std::io::BufWriter` answers each question by
//! flushing and calling `lseek`. With it a 10 s paper run made 867 system
//! calls and a 10 s swarm run 620,693; with this writer 331 and 4,867
//! (`strace -f -c`). Only a real move (the MCAP writer going back to fill
//! in a chunk header) flushes and seeks.

use std::io::{self, Seek, SeekFrom, Write};
use std::sync::{Arc, Mutex};

/// The first I/O error a writer met, shared with whoever drives it: the SDK
/// reports write errors only to its own tracing, so the recorder asks here.
#[derive(Debug, Clone, Default)]
pub struct IoErrorSlot(Arc<Mutex<Option<String>>>);

impl IoErrorSlot {
    fn set(&self, error: &io::Error) {
        let mut slot = self.0.lock().expect("not poisoned");
        if slot.is_none() {
            *slot = Some(error.to_string());
        }
    }

    /// The first error's text, if one happened.
    pub fn get(&self) -> Option<String> {
        self.0.lock().expect("not poisoned").clone()
    }

    fn note<T>(&self, result: io::Result<T>) -> io::Result<T> {
        if let Err(error) = &result {
            self.set(error);
        }
        result
    }
}

/// Buffers writes to `inner` and tracks the logical position itself.
pub struct PositionedWriter<W: Write + Seek> {
    inner: W,
    buffer: Vec<u8>,
    capacity: usize,
    /// Position in `inner` where `buffer` starts.
    buffer_start: u64,
    errors: IoErrorSlot,
}

impl<W: Write + Seek> PositionedWriter<W> {
    /// `inner` must be at its start position (a freshly created file).
    /// Errors writing to `inner` are also noted in `errors`.
    pub fn with_capacity(capacity: usize, mut inner: W, errors: IoErrorSlot) -> io::Result<Self> {
        let buffer_start = inner.stream_position()?;
        Ok(Self {
            inner,
            buffer: Vec::with_capacity(capacity),
            capacity,
            buffer_start,
            errors,
        })
    }

    /// Flush and hand back the inner writer.
    pub fn into_inner(mut self) -> W
    where
        W: Default,
    {
        let _ = self.flush_buffer();
        std::mem::take(&mut self.inner)
    }

    fn position(&self) -> u64 {
        self.buffer_start + self.buffer.len() as u64
    }

    /// Write the buffer out; the inner writer's position becomes `position()`.
    fn flush_buffer(&mut self) -> io::Result<()> {
        let written = self.inner.write_all(&self.buffer);
        self.errors.note(written)?;
        self.buffer_start += self.buffer.len() as u64;
        self.buffer.clear();
        Ok(())
    }
}

impl<W: Write + Seek> Drop for PositionedWriter<W> {
    /// Like `BufWriter`: what was written reaches the file even when the
    /// owner goes away without flushing (errors here have nowhere to go;
    /// the MCAP writer's `finish` flushes and reports them).
    fn drop(&mut self) {
        let _ = self.flush_buffer();
    }
}

impl<W: Write + Seek> Write for PositionedWriter<W> {
    fn write(&mut self, data: &[u8]) -> io::Result<usize> {
        if self.buffer.len() + data.len() > self.capacity {
            self.flush_buffer()?;
            if data.len() >= self.capacity {
                let written = self.inner.write(data);
                let written = self.errors.note(written)?;
                self.buffer_start += written as u64;
                return Ok(written);
            }
        }
        self.buffer.extend_from_slice(data);
        Ok(data.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        self.flush_buffer()?;
        let flushed = self.inner.flush();
        self.errors.note(flushed)
    }
}

impl<W: Write + Seek> Seek for PositionedWriter<W> {
    fn seek(&mut self, target: SeekFrom) -> io::Result<u64> {
        if target == SeekFrom::Current(0) {
            return Ok(self.position());
        }
        self.flush_buffer()?;
        let moved = self.inner.seek(target);
        self.buffer_start = self.errors.note(moved)?;
        Ok(self.buffer_start)
    }

    fn stream_position(&mut self) -> io::Result<u64> {
        Ok(self.position())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Cursor;

    /// The same writes and seeks through `PositionedWriter` and straight
    /// into a cursor give the same bytes and the same positions.
    #[test]
    fn behaves_like_the_unbuffered_writer() {
        let mut plain = Cursor::new(Vec::new());
        let mut buffered =
            PositionedWriter::with_capacity(16, Cursor::new(Vec::new()), IoErrorSlot::default())
                .unwrap();
        let chunk: Vec<u8> = (0u8..40).collect();
        for step in 0..60usize {
            let n = (step * 7) % 23;
            let data = &chunk[..n];
            assert_eq!(plain.write(data).unwrap(), n);
            buffered.write_all(data).unwrap();
            assert_eq!(
                buffered.stream_position().unwrap(),
                plain.stream_position().unwrap()
            );
            if step % 9 == 4 {
                // Go back and overwrite, as MCAP does with a chunk header.
                let end = plain.stream_position().unwrap();
                let back = SeekFrom::Start(end / 2);
                assert_eq!(buffered.seek(back).unwrap(), plain.seek(back).unwrap());
                plain.write_all(b"HEAD").unwrap();
                buffered.write_all(b"HEAD").unwrap();
                let forward = SeekFrom::Start(end.max(end / 2 + 4));
                assert_eq!(
                    buffered.seek(forward).unwrap(),
                    plain.seek(forward).unwrap()
                );
            }
        }
        assert_eq!(buffered.into_inner().into_inner(), plain.into_inner());
    }
}
