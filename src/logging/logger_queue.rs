//! The queue from the simulation to the logger thread: items gathered into batches, each handed over when it fills.

use std::sync::mpsc::{SyncSender, sync_channel};
use std::thread::JoinHandle;

use crate::logging::frame_logger::{FrameLogger, LogItem};

/// Batches queued for the logger thread before the simulation waits for it:
/// enough that the simulation rarely waits on a small world.
const QUEUE: usize = 32;
/// Items per batch: waking the logger thread for every frame costs the
/// simulation more than the frame does. A live run sends every frame at once.
const BATCH: usize = 16;
/// Robot states per batch, at most: big worlds send a batch per frame, so
/// the queue holds at most `QUEUE` frames (a few tens of MB at 10,000 robots).
const BATCH_ROBOTS: usize = 4096;

/// The logger thread stopped before it was asked to (it panicked).
#[derive(Debug)]
pub(super) struct LoggerStopped;

/// The logger thread and the batch being gathered for it.
pub(super) struct LoggerQueue {
    thread: Option<(SyncSender<Vec<LogItem>>, JoinHandle<()>)>,
    /// Items not yet handed to the logger thread, and the robot states in them.
    batch: Vec<LogItem>,
    batch_robots: usize,
}

impl LoggerQueue {
    /// Start a thread that logs every item through `logger`, in order, and
    /// calls `end_chunk` for each [`LogItem::EndChunk`] (after every item
    /// queued before it), and again after the plotted messages the logger
    /// held, so that they make a chunk of their own. When the queue stops,
    /// the last held messages are sent (the writer closes their chunk).
    pub(super) fn spawn(
        mut logger: FrameLogger,
        end_chunk: Option<Box<dyn Fn() + Send>>,
    ) -> std::io::Result<Self> {
        let (sender, queue) = sync_channel::<Vec<LogItem>>(QUEUE);
        let thread = std::thread::Builder::new()
            .name("corral-log".to_owned())
            .spawn(move || {
                for batch in queue {
                    for item in batch {
                        match (&item, &end_chunk) {
                            (LogItem::EndChunk, Some(end_chunk)) => {
                                end_chunk();
                                if logger.release_plots() {
                                    end_chunk();
                                }
                            }
                            _ => logger.log(item),
                        }
                    }
                }
                if let Some(end_chunk) = &end_chunk {
                    end_chunk();
                }
                logger.release_plots();
            })?;
        Ok(Self {
            thread: Some((sender, thread)),
            batch: Vec::with_capacity(BATCH),
            batch_robots: 0,
        })
    }

    /// Add `item` to the batch; true when the batch is full and should be
    /// handed over.
    pub(super) fn push(&mut self, item: LogItem) -> bool {
        if let LogItem::Frame(frame) = &item {
            self.batch_robots += frame.states.robots.len();
        }
        self.batch.push(item);
        self.batch.len() >= BATCH || self.batch_robots >= BATCH_ROBOTS
    }

    /// Hand the batch to the thread (waiting while its queue is full); false
    /// when there was nothing to hand over.
    pub(super) fn flush(&mut self) -> Result<bool, LoggerStopped> {
        if self.batch.is_empty() {
            return Ok(false);
        }
        let batch = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH));
        self.batch_robots = 0;
        if let Some((sender, _)) = &self.thread
            && sender.send(batch).is_err()
        {
            return Err(LoggerStopped);
        }
        Ok(true)
    }

    /// Let the thread write everything queued, and stop it.
    pub(super) fn stop(&mut self) {
        let _ = self.flush();
        if let Some((sender, thread)) = self.thread.take() {
            drop(sender);
            // A panic there is a bug; it has been printed already.
            let _ = thread.join();
        }
    }
}
