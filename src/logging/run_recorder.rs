//! Records a run through the Foxglove SDK: one `Context` per run, an MCAP
//! writer (a file or memory) and optionally a live WebSocket server on it.
//! The simulation only takes snapshots; a logger thread turns them into
//! messages, encodes and compresses them (see [`FrameLogger`] for what is
//! sent when).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use foxglove::{Context, McapAttachment, McapWriteOptions, McapWriterHandle};

use crate::error::{CorralError, Result};
use crate::logging::corral_messages::{Contact, ContactPhase};
use crate::logging::frame::{Frame, time_ns};
use crate::logging::frame_logger::{FrameLogger, LogItem};
use crate::logging::log_target::LogTarget;
use crate::logging::logger_queue::{LoggerQueue, LoggerStopped};
use crate::logging::positioned_writer::{IoErrorSlot, PositionedWriter};
use crate::logging::run_info::run_info;
use crate::logging::scene_encoder;
use crate::logging::subprotocol_relay::SubprotocolRelay;
use crate::simulation::{RunLog, Simulation};

/// The file a log goes to: its final path and the partial one used until then.
struct LogPaths {
    path: PathBuf,
    partial: PathBuf,
}

/// How errors name a log: its final path, or `<memory>`.
fn display_path(paths: Option<&LogPaths>) -> PathBuf {
    paths.map_or_else(|| PathBuf::from("<memory>"), |p| p.path.clone())
}

/// Writes a run. Log time is simulation time in ns from 0.
pub struct RunRecorder {
    pub(super) context: Arc<Context>,
    /// Shared with the logger thread, which ends chunks on it; the only
    /// owner again once that thread is stopped.
    mcap: Option<Arc<McapWriterHandle<PositionedWriter<LogTarget>>>>,
    paths: Option<LogPaths>,
    io_error: IoErrorSlot,
    pub(super) live: Option<(foxglove::WebSocketServerHandle, SubprotocolRelay)>,
    logger: LoggerQueue,
    steps_per_frame: u64,
    /// The span of CHUNK_SPAN_S the chunk being written began in.
    chunk_span: u64,
    /// With a live server: keep serving after the run ends, until this
    /// flag is set (Ctrl-C), instead of closing the connection.
    pub(super) linger: Option<Arc<std::sync::atomic::AtomicBool>>,
}

/// A chunk is closed at least this often, simulated s, so a run killed
/// with SIGKILL (or a machine that stops) leaves all but the last second
/// recoverable by `corral recover`; size-limited chunks alone held 19 to
/// 37 s of the paper world, so a live run killed in its first half-minute
/// left nothing.
pub const CHUNK_SPAN_S: f64 = 1.0;

fn mcap_options() -> McapWriteOptions {
    McapWriteOptions::new()
        .compression(Some(foxglove::McapCompression::Zstd))
        .compression_level(1)
        // zstd worker threads per chunk cost more than they save here and
        // compete with the simulation.
        .compression_threads(0)
        .profile("")
        .library(format!("corral {}", env!("CARGO_PKG_VERSION")))
}

impl RunRecorder {
    /// Log to the MCAP file `path`: written as `<path>.partial-<pid>` and
    /// renamed when finished (also when the recorder is dropped by an error
    /// unwinding the run), so a file at `path` is always a whole log. An
    /// existing `path` that is not a regular file is refused.
    pub fn to_file(path: &Path, sim: &Simulation) -> Result<Self> {
        let write_error = |source| CorralError::Write {
            path: path.to_owned(),
            source,
        };
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(write_error)?;
        }
        if let Ok(metadata) = std::fs::metadata(path)
            && !metadata.is_file()
        {
            return Err(write_error(std::io::Error::other(
                "exists and is not a regular file",
            )));
        }
        let partial = crate::files::partial_path(path);
        let file = File::create(&partial).map_err(write_error)?;
        let paths = LogPaths {
            path: path.to_owned(),
            partial,
        };
        Self::start(Some((LogTarget::File(file), Some(paths))), sim)
    }

    /// Log to memory; [`RunRecorder::finish`] hands the MCAP bytes back.
    pub fn to_memory(sim: &Simulation) -> Result<Self> {
        Self::start(
            Some((LogTarget::Memory(Cursor::new(Vec::new())), None)),
            sim,
        )
    }

    /// No file: only a live server (`corral run --live --no-log`).
    pub fn without_file(sim: &Simulation) -> Result<Self> {
        Self::start(None, sim)
    }

    fn start(target: Option<(LogTarget, Option<LogPaths>)>, sim: &Simulation) -> Result<Self> {
        let context = Context::new();
        let io_error = IoErrorSlot::default();
        let (mcap, paths) = match target {
            Some((target, paths)) => {
                let name = display_path(paths.as_ref());
                let error = |message: String| CorralError::Log {
                    path: name.clone(),
                    message,
                };
                let writer = PositionedWriter::with_capacity(1 << 20, target, io_error.clone())
                    .map_err(|e| error(e.to_string()))?;
                let handle = context
                    .mcap_writer_with_options(mcap_options())
                    .create(writer)
                    .map_err(|e| error(e.to_string()))?;
                // Metadata and the world go first: a chunk holding records
                // but no message is rejected by older Foxglove readers.
                let info = run_info(sim);
                handle
                    .write_metadata("corral", info.metadata)
                    .map_err(|e| error(e.to_string()))?;
                handle
                    .attach(&McapAttachment {
                        log_time: 0,
                        create_time: 0,
                        name: info.world_name,
                        media_type: "application/toml".to_owned(),
                        data: std::borrow::Cow::Owned(info.world_text.into_bytes()),
                    })
                    .map_err(|e| error(e.to_string()))?;
                (Some(Arc::new(handle)), paths)
            }
            None => (None, None),
        };
        let logger = FrameLogger::new(
            &context,
            scene_encoder::arena(&sim.spec, 0),
            sim.robot_count(),
            sim.spec.file.arena.width_cm,
            mcap.is_some(),
        );
        let end_chunk = mcap.as_ref().map(|handle| {
            let handle = Arc::clone(handle);
            // A write error here is caught by the I/O slot, which the
            // simulation reads after every hand-over.
            Box::new(move || {
                let _ = handle.flush();
            }) as Box<dyn Fn() + Send>
        });
        let logger =
            LoggerQueue::spawn(logger, end_chunk).map_err(|source| CorralError::Write {
                path: display_path(paths.as_ref()),
                source,
            })?;
        let rate = sim.spec.file.logging.rate_hz;
        let steps_per_frame = ((1.0 / (rate * sim.spec.dt_s())).round() as u64).max(1);
        let mut recorder = Self {
            context,
            mcap,
            paths,
            io_error,
            live: None,
            logger,
            steps_per_frame,
            chunk_span: 0,
            linger: None,
        };
        recorder.send(LogItem::Frame(Box::new(Frame::capture(sim))))?;
        Ok(recorder)
    }

    /// Queue `item` for the logger thread; hand over the batch when it is
    /// full (waiting while the thread's queue is full).
    pub(super) fn send(&mut self, item: LogItem) -> Result<()> {
        let full = self.logger.push(item);
        if full || self.live.is_some() {
            match self.logger.flush() {
                Ok(true) => self.check_io()?,
                Ok(false) => {}
                Err(LoggerStopped) => {
                    return Err(CorralError::Log {
                        path: self.name(),
                        message: "the logger thread stopped".to_owned(),
                    });
                }
            }
        }
        Ok(())
    }

    /// The log file's path, if the log goes to one.
    fn name(&self) -> PathBuf {
        display_path(self.paths.as_ref())
    }

    /// The first write error the file met, if any.
    fn check_io(&self) -> Result<()> {
        match self.io_error.get() {
            Some(message) => Err(CorralError::Log {
                path: self.name(),
                message,
            }),
            None => Ok(()),
        }
    }

    fn frame(&mut self, sim: &Simulation) -> Result<()> {
        let frame = Frame::capture(sim);
        if let Some((live, _)) = &self.live {
            live.broadcast_time(frame.time_ns);
        }
        self.send(LogItem::Frame(Box::new(frame)))
    }

    /// Contacts that started or ended in the last step.
    fn contacts(&mut self, sim: &Simulation) -> Result<()> {
        let changes = sim.scene.contact_changes();
        if changes.started.is_empty() && changes.ended.is_empty() {
            return Ok(());
        }
        let now_s = sim.time_s();
        let t = time_ns(now_s);
        let started = changes
            .started
            .iter()
            .map(|(id, record)| (t, Contact::new(*id, record, now_s, ContactPhase::Start)));
        let ended = changes
            .ended
            .iter()
            .map(|(id, record)| (t, Contact::new(*id, record, now_s, ContactPhase::End)));
        self.send(LogItem::Contacts(started.chain(ended).collect()))
    }

    /// Write the last frame, open contacts and how the run ended, and complete
    /// the log. Returns the MCAP bytes of a log kept in memory.
    pub fn finish(mut self, sim: &Simulation, interrupted: bool) -> Result<Option<Vec<u8>>> {
        if !sim.steps().is_multiple_of(self.steps_per_frame) {
            self.frame(sim)?;
        }
        let now_s = sim.time_s();
        let open = sim
            .scene
            .open_contacts()
            .map(|(id, record)| {
                let message = Contact::new(id, record, now_s, ContactPhase::Open);
                (time_ns(now_s), message)
            })
            .collect();
        self.send(LogItem::Contacts(open))?;
        self.logger.stop();
        let summary = sim.summary(0.0);
        let mut closing = BTreeMap::new();
        closing.insert("outcome".to_owned(), summary.outcome.name().to_owned());
        closing.insert(
            "capture_time_s".to_owned(),
            summary
                .capture_time_s
                .map_or_else(|| "null".to_owned(), |t| t.to_string()),
        );
        closing.insert("sim_time_s".to_owned(), now_s.to_string());
        closing.insert("steps".to_owned(), sim.steps().to_string());
        closing.insert("interrupted".to_owned(), interrupted.to_string());
        let Some(mcap) = self.mcap.take().map(sole_handle) else {
            self.linger_live(now_s, interrupted);
            self.stop_live();
            return Ok(None);
        };
        let name = self.name();
        let error = |message: String| CorralError::Log {
            path: name.clone(),
            message,
        };
        mcap.write_metadata("corral.outcome", closing)
            .map_err(|e| error(e.to_string()))?;
        let closed = mcap.close();
        // The I/O cause ("File too large", "No space left on device") is the useful part.
        self.check_io()?;
        let mut writer = closed.map_err(|e| error(e.to_string()))?;
        writer.flush().map_err(|e| error(e.to_string()))?;
        let finished = match writer.into_inner() {
            LogTarget::Memory(bytes) => Some(bytes.into_inner()),
            LogTarget::File(file) => {
                drop(file);
                if let Some(paths) = self.paths.take() {
                    std::fs::rename(&paths.partial, &paths.path).map_err(|source| {
                        CorralError::Write {
                            path: paths.path.clone(),
                            source,
                        }
                    })?;
                }
                None
            }
        };
        // The file is whole before a live view lingers on it.
        self.linger_live(now_s, interrupted);
        self.stop_live();
        Ok(finished)
    }
}

impl RunRecorder {
    /// Drop the recording without finishing it: its partial file is
    /// removed and the path it would have replaced is left untouched (a
    /// run that never started, such as a live server that could not bind).
    pub fn discard(mut self) {
        self.logger.stop();
        self.stop_live();
        drop(self.mcap.take());
        if let Some(paths) = self.paths.take() {
            let _ = std::fs::remove_file(&paths.partial);
        }
    }
}

impl Drop for RunRecorder {
    /// A recorder dropped without `finish` (an error unwinding the run)
    /// still completes its file so that what was written stays readable.
    fn drop(&mut self) {
        self.logger.stop();
        self.stop_live();
        if let Some(mcap) = self.mcap.take()
            && let Ok(mcap) = Arc::try_unwrap(mcap)
            && let Ok(mut writer) = mcap.close()
            && writer.flush().is_ok()
            && let Some(paths) = self.paths.take()
        {
            let _ = std::fs::rename(&paths.partial, &paths.path);
        }
    }
}

/// The MCAP writer, once the logger thread that shared it has stopped.
fn sole_handle<T>(handle: Arc<T>) -> T {
    Arc::try_unwrap(handle).unwrap_or_else(|_| {
        panic!("the logger thread still holds the MCAP writer after it stopped")
    })
}

impl RunLog for RunRecorder {
    fn record(&mut self, sim: &Simulation) -> Result<()> {
        if !sim.step_events().is_empty() {
            self.send(LogItem::Events(sim.step_events().to_vec()))?;
        }
        self.contacts(sim)?;
        if sim.steps().is_multiple_of(self.steps_per_frame) {
            self.frame(sim)?;
        }
        // Whole simulated spans of CHUNK_SPAN_S: the same steps end chunks
        // in every run of a world and seed, so logs stay byte-identical.
        let span = (sim.time_s() / CHUNK_SPAN_S).floor() as u64;
        if span > self.chunk_span {
            self.chunk_span = span;
            self.send(LogItem::EndChunk)?;
        }
        Ok(())
    }
}
