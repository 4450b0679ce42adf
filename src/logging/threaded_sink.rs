//! A sink that hands encoded messages to a writer thread in batches, so that
//! compression and file I/O overlap the simulation on another core.

use std::collections::BTreeMap;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use crate::error::{CorralError, Result};
use crate::logging::log_sink::LogSink;

/// Encoded messages on their way to the writer thread.
struct Batch {
    data: Vec<u8>,
    /// (channel, log time, end of the message in `data`).
    messages: Vec<(u16, u64, usize)>,
    /// Set on the last batch: complete the log with this.
    closing: Option<BTreeMap<String, String>>,
}

/// Bytes a batch collects before it is sent (a few frames of the paper world).
const BATCH_BYTES: usize = 64 * 1024;

impl Batch {
    fn new() -> Self {
        Self {
            // Room for the message that crosses the threshold, so it rarely grows.
            data: Vec::with_capacity(2 * BATCH_BYTES),
            messages: Vec::with_capacity(1024),
            closing: None,
        }
    }
}

/// Batches in use at once: when all are queued the simulation waits for the
/// writer. A small pool is reused while it is hot in cache; fresh batches
/// would cost a page fault per 4 KiB.
const BATCH_POOL: usize = 6;

struct Writer<S> {
    batches: SyncSender<Batch>,
    /// Emptied batches coming back, so their buffers are reused.
    spare: Receiver<Batch>,
    /// Batches made so far (at most [`BATCH_POOL`]).
    made: usize,
    thread: JoinHandle<(S, Result<()>)>,
}

/// Forwards every write to `S` on a writer thread (started at the first
/// message). Channels are registered on the caller's thread. The first
/// error the writer meets is returned by the next write or by `finish`.
/// Dropped without `finish`, it still lets the writer drain and drop `S`
/// (an [`McapSink`](super::McapSink) then completes its file).
pub struct ThreadedSink<S: LogSink + 'static> {
    sink: Option<S>,
    writer: Option<Writer<S>>,
    batch: Batch,
}

fn write_batches<S: LogSink>(
    mut sink: S,
    batches: Receiver<Batch>,
    spare: SyncSender<Batch>,
) -> (S, Result<()>) {
    for mut batch in batches {
        let mut start = 0;
        for &(channel, log_time_ns, end) in &batch.messages {
            if let Err(error) = sink.write(channel, log_time_ns, &batch.data[start..end]) {
                return (sink, Err(error));
            }
            start = end;
        }
        if let Some(closing) = batch.closing.take() {
            let result = sink.finish(closing);
            return (sink, result);
        }
        batch.data.clear();
        batch.messages.clear();
        let _ = spare.try_send(batch);
    }
    (sink, Ok(()))
}

impl<S: LogSink + 'static> ThreadedSink<S> {
    pub fn new(sink: S) -> Self {
        Self {
            sink: Some(sink),
            writer: None,
            batch: Batch::new(),
        }
    }

    /// The wrapped sink, once `finish` has returned (or before any message).
    pub fn into_inner(mut self) -> Option<S> {
        self.stop().ok();
        self.sink.take()
    }

    fn start(&mut self) -> &mut Writer<S> {
        if self.writer.is_none() {
            let sink = self.sink.take().expect("a sink until the writer starts");
            let (batches, queue) = sync_channel(BATCH_POOL);
            let (give_back, spare) = sync_channel(BATCH_POOL);
            let thread = std::thread::Builder::new()
                .name("corral-log".to_owned())
                .spawn(move || write_batches(sink, queue, give_back))
                .expect("spawn the log writer thread");
            self.writer = Some(Writer {
                batches,
                spare,
                made: 1,
                thread,
            });
        }
        self.writer.as_mut().expect("started above")
    }

    /// Send the current batch; a closed queue means the writer stopped on an error.
    fn send(&mut self) -> Result<()> {
        let writer = self.start();
        let next = match writer.spare.try_recv() {
            Ok(batch) => Some(batch),
            Err(_) if writer.made < BATCH_POOL => {
                writer.made += 1;
                Some(Batch::new())
            }
            // Wait for the writer to hand one back (none if it stopped).
            Err(_) => writer.spare.recv().ok(),
        };
        let batch = std::mem::replace(&mut self.batch, next.unwrap_or_else(Batch::new));
        if self
            .writer
            .as_ref()
            .expect("started")
            .batches
            .send(batch)
            .is_err()
        {
            return Err(self.stop().err().unwrap_or_else(|| CorralError::Log {
                path: "log".into(),
                message: "the log writer stopped".to_owned(),
            }));
        }
        Ok(())
    }

    /// Wait for the writer thread and take the sink back.
    fn stop(&mut self) -> Result<()> {
        let Some(writer) = self.writer.take() else {
            return Ok(());
        };
        drop(writer.batches);
        let (sink, result) = writer.thread.join().expect("log writer thread panicked");
        self.sink = Some(sink);
        result
    }
}

impl<S: LogSink + 'static> LogSink for ThreadedSink<S> {
    fn add_channel(&mut self, topic: &str, schema_name: &str, schema_json: &str) -> Result<u16> {
        match self.sink.as_mut() {
            Some(sink) if self.writer.is_none() => {
                sink.add_channel(topic, schema_name, schema_json)
            }
            _ => Err(CorralError::Log {
                path: "log".into(),
                message: format!("channel {topic} added after the first message"),
            }),
        }
    }

    fn write(&mut self, channel: u16, log_time_ns: u64, data: &[u8]) -> Result<()> {
        self.write_encoded(channel, log_time_ns, &mut |out| out.extend_from_slice(data))
    }

    /// Encodes straight into the batch.
    fn write_encoded(
        &mut self,
        channel: u16,
        log_time_ns: u64,
        encode: &mut dyn FnMut(&mut Vec<u8>),
    ) -> Result<()> {
        encode(&mut self.batch.data);
        self.batch
            .messages
            .push((channel, log_time_ns, self.batch.data.len()));
        if self.batch.data.len() >= BATCH_BYTES {
            self.send()?;
        }
        Ok(())
    }

    fn finish(&mut self, closing: BTreeMap<String, String>) -> Result<()> {
        self.batch.closing = Some(closing);
        self.send()?;
        self.stop()
    }
}

impl<S: LogSink + 'static> Drop for ThreadedSink<S> {
    /// Hand over what is still batched, then let the writer drain.
    fn drop(&mut self) {
        let sink_present = self.writer.is_some() || self.sink.is_some();
        if sink_present && !self.batch.messages.is_empty() {
            let _ = self.send();
        }
        let _ = self.stop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logging::MemorySink;

    /// A sink that fails on its n-th write.
    struct FailingSink(usize);

    impl LogSink for FailingSink {
        fn add_channel(&mut self, _: &str, _: &str, _: &str) -> Result<u16> {
            Ok(0)
        }
        fn write(&mut self, _: u16, _: u64, _: &[u8]) -> Result<()> {
            self.0 = self.0.saturating_sub(1);
            if self.0 == 0 {
                return Err(CorralError::Log {
                    path: "test.mcap".into(),
                    message: "disk full".to_owned(),
                });
            }
            Ok(())
        }
        fn finish(&mut self, _: BTreeMap<String, String>) -> Result<()> {
            Ok(())
        }
    }

    #[test]
    fn forwards_every_message_in_order() {
        let mut sink = ThreadedSink::new(MemorySink::default());
        let channel = sink.add_channel("/a", "a", "{}").unwrap();
        let mut expected = MemorySink::default();
        expected.add_channel("/a", "a", "{}").unwrap();
        for k in 0..20_000u64 {
            let data = format!("{{\"k\":{k}}}");
            sink.write(channel, k, data.as_bytes()).unwrap();
            expected.write(channel, k, data.as_bytes()).unwrap();
        }
        let mut closing = BTreeMap::new();
        closing.insert("outcome".to_owned(), "captured".to_owned());
        sink.finish(closing.clone()).unwrap();
        expected.finish(closing).unwrap();
        assert_eq!(sink.into_inner().unwrap(), expected);
    }

    #[test]
    fn a_writer_error_reaches_the_caller() {
        let mut sink = ThreadedSink::new(FailingSink(10));
        let data = vec![b'x'; 1000];
        let mut outcome = Ok(());
        for k in 0..10_000 {
            outcome = sink.write(0, k, &data);
            if outcome.is_err() {
                break;
            }
        }
        let outcome = outcome.and_then(|_| sink.finish(BTreeMap::new()));
        let message = outcome.unwrap_err().to_string();
        assert!(message.contains("disk full"), "{message}");
    }
}
