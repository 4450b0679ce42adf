//! Where log messages go: an MCAP file, or memory for tests.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};

use super::positioned_writer::PositionedWriter;
use crate::error::{CorralError, Result};

/// What a run log says about itself before the first message.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    /// The `corral` metadata record: seed, algorithm, world path, version...
    pub metadata: BTreeMap<String, String>,
    /// Name and text of the world file, attached verbatim.
    pub world_name: String,
    pub world_text: String,
}

/// A destination for JSON messages on named channels.
pub trait LogSink: Send {
    /// Register a channel with its JSON schema; returns its id.
    fn add_channel(&mut self, topic: &str, schema_name: &str, schema_json: &str) -> Result<u16>;
    /// Write one message; `log_time_ns` is simulation time.
    fn write(&mut self, channel: u16, log_time_ns: u64, data: &[u8]) -> Result<()>;
    /// Write the message `encode` appends to the (empty) buffer it is given,
    /// so that a sink can have it encoded in place instead of copied.
    fn write_encoded(
        &mut self,
        channel: u16,
        log_time_ns: u64,
        encode: &mut dyn FnMut(&mut Vec<u8>),
    ) -> Result<()> {
        let mut data = Vec::new();
        encode(&mut data);
        self.write(channel, log_time_ns, &data)
    }
    /// Write `closing` (how the run ended) and complete the log.
    fn finish(&mut self, closing: BTreeMap<String, String>) -> Result<()>;
}

/// Keeps everything in memory (tests).
#[derive(Debug, Default, Clone, PartialEq)]
pub struct MemorySink {
    /// (topic, schema name) per channel id.
    pub channels: Vec<(String, String)>,
    pub messages: Vec<(u16, u64, Vec<u8>)>,
    pub closing: Option<BTreeMap<String, String>>,
}

impl MemorySink {
    /// Messages on `topic`, decoded as JSON, with their log times.
    pub fn on_topic(&self, topic: &str) -> Vec<(u64, serde_json::Value)> {
        self.messages
            .iter()
            .filter(|(c, ..)| self.channels[usize::from(*c)].0 == topic)
            .map(|(_, t, data)| (*t, serde_json::from_slice(data).expect("valid JSON")))
            .collect()
    }
}

impl LogSink for MemorySink {
    fn add_channel(&mut self, topic: &str, schema_name: &str, _schema_json: &str) -> Result<u16> {
        self.channels
            .push((topic.to_owned(), schema_name.to_owned()));
        Ok((self.channels.len() - 1) as u16)
    }

    fn write(&mut self, channel: u16, log_time_ns: u64, data: &[u8]) -> Result<()> {
        self.messages.push((channel, log_time_ns, data.to_vec()));
        Ok(())
    }

    fn finish(&mut self, closing: BTreeMap<String, String>) -> Result<()> {
        self.closing = Some(closing);
        Ok(())
    }
}

/// An MCAP file: zstd chunks, message and chunk indexes, statistics.
pub struct McapSink {
    /// Where the finished log goes.
    path: PathBuf,
    /// Where it is written until then.
    partial_path: PathBuf,
    writer: Option<mcap::Writer<PositionedWriter<File>>>,
    sequence: u32,
    /// Reused for messages encoded in place.
    scratch: Vec<u8>,
}

impl McapSink {
    /// Create the file and write the metadata and the world attachment
    /// before any schema (older Foxglove readers reject a chunk that holds
    /// schemas but no messages).
    ///
    /// The log is written to `<path>.partial-<pid>` and renamed to `path`
    /// when finished (also on Ctrl-C, SIGTERM or an error unwinding the
    /// run), so a file at `path` is always a whole log. An existing `path`
    /// that is not a regular file (a device, a FIFO, a directory) is refused.
    pub fn create(path: &Path, info: &RunInfo) -> Result<Self> {
        let error = |message: String| CorralError::Log {
            path: path.to_owned(),
            message,
        };
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|e| CorralError::Write {
                path: path.to_owned(),
                source: e,
            })?;
        }
        if let Ok(metadata) = std::fs::metadata(path)
            && !metadata.is_file()
        {
            return Err(CorralError::Write {
                path: path.to_owned(),
                source: std::io::Error::other("exists and is not a regular file"),
            });
        }
        let partial_path = crate::files::partial_path(path);
        let file = File::create(&partial_path).map_err(|source| CorralError::Write {
            path: path.to_owned(),
            source,
        })?;
        let mut writer = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(1)
            // zstd worker threads per chunk cost more than they save here and
            // compete with the simulation; the log has its own writer thread.
            .compression_threads(0)
            .profile("")
            .library(format!("corral {}", env!("CARGO_PKG_VERSION")))
            .create(
                PositionedWriter::with_capacity(1 << 20, file).map_err(|source| {
                    CorralError::Write {
                        path: path.to_owned(),
                        source,
                    }
                })?,
            )
            .map_err(|e| error(e.to_string()))?;
        writer
            .write_metadata(&mcap::records::Metadata {
                name: "corral".to_owned(),
                metadata: info.metadata.clone(),
            })
            .map_err(|e| error(e.to_string()))?;
        writer
            .attach(&mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name: info.world_name.clone(),
                media_type: "application/toml".to_owned(),
                data: std::borrow::Cow::Borrowed(info.world_text.as_bytes()),
            })
            .map_err(|e| error(e.to_string()))?;
        Ok(Self {
            path: path.to_owned(),
            partial_path,
            writer: Some(writer),
            sequence: 0,
            scratch: Vec::new(),
        })
    }

    fn writer(&mut self) -> Result<&mut mcap::Writer<PositionedWriter<File>>> {
        let path = self.path.clone();
        self.writer.as_mut().ok_or_else(|| CorralError::Log {
            path,
            message: "log already finished".to_owned(),
        })
    }

    fn error(&self, error: mcap::McapError) -> CorralError {
        // The I/O cause ("File too large", "No space left on device") is the useful part.
        let message = match std::error::Error::source(&error) {
            Some(cause) => format!("{error}: {cause}"),
            None => error.to_string(),
        };
        CorralError::Log {
            path: self.path.clone(),
            message,
        }
    }
}

impl LogSink for McapSink {
    fn add_channel(&mut self, topic: &str, schema_name: &str, schema_json: &str) -> Result<u16> {
        let writer = self.writer()?;
        let result = writer
            .add_schema(schema_name, "jsonschema", schema_json.as_bytes())
            .and_then(|schema| writer.add_channel(schema, topic, "json", &BTreeMap::new()));
        result.map_err(|e| self.error(e))
    }

    fn write(&mut self, channel: u16, log_time_ns: u64, data: &[u8]) -> Result<()> {
        self.sequence = self.sequence.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: log_time_ns,
            publish_time: log_time_ns,
        };
        let result = self.writer()?.write_to_known_channel(&header, data);
        result.map_err(|e| self.error(e))
    }

    fn write_encoded(
        &mut self,
        channel: u16,
        log_time_ns: u64,
        encode: &mut dyn FnMut(&mut Vec<u8>),
    ) -> Result<()> {
        let mut data = std::mem::take(&mut self.scratch);
        data.clear();
        encode(&mut data);
        let result = self.write(channel, log_time_ns, &data);
        self.scratch = data;
        result
    }

    fn finish(&mut self, closing: BTreeMap<String, String>) -> Result<()> {
        let mut writer = match self.writer.take() {
            Some(writer) => writer,
            None => return Ok(()),
        };
        let result = writer
            .write_metadata(&mcap::records::Metadata {
                name: "corral.outcome".to_owned(),
                metadata: closing,
            })
            .and_then(|_| writer.finish().map(|_| ()));
        result.map_err(|e| self.error(e))?;
        use std::io::Write;
        let write_error = |source| CorralError::Write {
            path: self.path.clone(),
            source,
        };
        writer.into_inner().flush().map_err(write_error)?;
        std::fs::rename(&self.partial_path, &self.path).map_err(write_error)
    }
}

impl Drop for McapSink {
    /// A sink dropped without `finish` (an error unwinding the run) still
    /// completes its file so that what was written stays readable.
    fn drop(&mut self) {
        if let Some(mut writer) = self.writer.take()
            && writer.finish().is_ok()
        {
            use std::io::Write;
            if writer.into_inner().flush().is_ok() {
                let _ = std::fs::rename(&self.partial_path, &self.path);
            }
        }
    }
}
