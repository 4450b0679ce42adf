//! Reads corral logs back: channels, counts, metadata, the world, recorded robot states.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::error::{CorralError, Result};
use crate::logging::frame::RobotState;

/// What `corral inspect` shows of a log.
#[derive(Debug, Clone, PartialEq)]
pub struct LogOverview {
    pub library: String,
    /// (topic, schema name, message count) per channel, by topic.
    pub channels: Vec<(String, String, u64)>,
    pub message_count: u64,
    pub start_ns: u64,
    pub end_ns: u64,
    /// Metadata records by name.
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// (name, media type, size) per attachment.
    pub attachments: Vec<(String, String, usize)>,
}

/// A log file in memory.
pub struct LogFile {
    pub path: PathBuf,
    bytes: Vec<u8>,
}

impl LogFile {
    pub fn open(path: &Path) -> Result<Self> {
        let bytes = crate::files::read_regular_file(path)?;
        Ok(Self {
            path: path.to_owned(),
            bytes,
        })
    }

    fn error(&self, message: impl std::fmt::Display) -> CorralError {
        CorralError::Log {
            path: self.path.clone(),
            message: message.to_string(),
        }
    }

    fn summary(&self) -> Result<mcap::Summary> {
        mcap::Summary::read(&self.bytes)
            .map_err(|e| self.error(e))?
            .ok_or_else(|| self.error("no summary section (the file was not finished)"))
    }

    pub fn overview(&self) -> Result<LogOverview> {
        let summary = self.summary()?;
        let stats = summary
            .stats
            .clone()
            .ok_or_else(|| self.error("no statistics record"))?;
        let mut channels: Vec<(String, String, u64)> = summary
            .channels
            .values()
            .map(|c| {
                let schema = c
                    .schema
                    .as_ref()
                    .map_or_else(String::new, |s| s.name.clone());
                (
                    c.topic.clone(),
                    schema,
                    stats
                        .channel_message_counts
                        .get(&c.id)
                        .copied()
                        .unwrap_or(0),
                )
            })
            .collect();
        channels.sort();
        let mut metadata = BTreeMap::new();
        for index in &summary.metadata_indexes {
            let record = mcap::read::metadata(&self.bytes, index).map_err(|e| self.error(e))?;
            metadata.insert(record.name, record.metadata);
        }
        let mut attachments = Vec::new();
        for index in &summary.attachment_indexes {
            let attachment =
                mcap::read::attachment(&self.bytes, index).map_err(|e| self.error(e))?;
            attachments.push((
                attachment.name.clone(),
                attachment.media_type.clone(),
                attachment.data.len(),
            ));
        }
        let library = mcap::read::LinearReader::new(&self.bytes)
            .map_err(|e| self.error(e))?
            .find_map(|record| match record {
                Ok(mcap::records::Record::Header(header)) => Some(header.library),
                _ => None,
            })
            .unwrap_or_default();
        Ok(LogOverview {
            library,
            channels,
            message_count: stats.message_count,
            start_ns: stats.message_start_time,
            end_ns: stats.message_end_time,
            metadata,
            attachments,
        })
    }

    /// The world file attached to the log: (name, text).
    pub fn world(&self) -> Result<(String, String)> {
        let summary = self.summary()?;
        let index = summary
            .attachment_indexes
            .first()
            .ok_or_else(|| self.error("no world attachment"))?;
        let attachment = mcap::read::attachment(&self.bytes, index).map_err(|e| self.error(e))?;
        let text = String::from_utf8(attachment.data.to_vec()).map_err(|e| self.error(e))?;
        Ok((attachment.name, text))
    }

    /// Every message on `/robot/<id>/state`, in file order: (log time, state).
    pub fn robot_states(&self) -> Result<Vec<(u64, RobotState)>> {
        let mut states = Vec::new();
        for message in mcap::MessageStream::new(&self.bytes).map_err(|e| self.error(e))? {
            let message = message.map_err(|e| self.error(e))?;
            if message.channel.topic.starts_with("/robot/")
                && message.channel.topic.ends_with("/state")
            {
                let state: RobotState = serde_json::from_slice(&message.data)
                    .map_err(|e| self.error(format!("{}: {e}", message.channel.topic)))?;
                states.push((message.log_time, state));
            }
        }
        Ok(states)
    }
}
