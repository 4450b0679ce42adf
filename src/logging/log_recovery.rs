//! `corral recover`: what an interrupted or full-disk run wrote, rewritten as an indexed, finished MCAP log.

use std::collections::BTreeSet;
use std::path::Path;

use mcap::records::Record;

use crate::error::{CorralError, Result};

/// What a recovery kept.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Recovery {
    /// Schemas copied.
    pub schemas: usize,
    /// Channels copied.
    pub channels: usize,
    /// Messages copied.
    pub messages: u64,
    /// Metadata records copied.
    pub metadata: usize,
    /// Attachments copied.
    pub attachments: usize,
    /// Log time of the last message kept, ns.
    pub last_log_time_ns: Option<u64>,
    /// Why reading stopped before a proper end (a record cut short), if it did.
    pub stopped: Option<String>,
}

/// Read `partial` record by record, through every whole chunk, until its
/// end or the first record cut short, and write what it holds (schemas,
/// channels, messages, metadata, attachments) to `out` as a finished,
/// indexed MCAP file, atomically. A metadata record `corral.recovered`
/// says where it came from and why reading stopped.
pub fn recover(partial: &Path, out: &Path) -> Result<Recovery> {
    crate::files::check_output(out, &[partial], "--out")?;
    let bytes = crate::files::read_regular_file(partial)?;
    let bad = |message: String| CorralError::Log {
        path: partial.to_owned(),
        message,
    };
    if !bytes.starts_with(mcap::MAGIC) {
        return Err(bad(
            "not an MCAP file (no MCAP magic at its start)".to_owned()
        ));
    }
    let write_error = |e: mcap::McapError| CorralError::Log {
        path: out.to_owned(),
        message: e.to_string(),
    };
    let mut writer = mcap::WriteOptions::new()
        .create(std::io::Cursor::new(Vec::new()))
        .map_err(write_error)?;
    let mut recovery = Recovery {
        schemas: 0,
        channels: 0,
        messages: 0,
        metadata: 0,
        attachments: 0,
        last_log_time_ns: None,
        stopped: None,
    };
    let (mut schemas, mut channels) = (BTreeSet::new(), BTreeSet::new());
    let records = mcap::read::ChunkFlattener::new_with_options(
        &bytes,
        mcap::read::Options::IgnoreEndMagic.into(),
    )
    .map_err(|e| bad(e.to_string()))?;
    for record in records {
        let record = match record {
            Ok(record) => record,
            Err(error) => {
                recovery.stopped = Some(error.to_string());
                break;
            }
        };
        match record {
            // Schemas and channels repeat (in every chunk): each is added once.
            Record::Schema { header, data } if schemas.insert(header.id) => {
                writer
                    .add_schema_with_id(header.id, &header.name, &header.encoding, &data)
                    .map_err(write_error)?;
                recovery.schemas += 1;
            }
            Record::Channel(channel) if channels.insert(channel.id) => {
                writer
                    .add_channel_with_id(
                        channel.id,
                        channel.schema_id,
                        &channel.topic,
                        &channel.message_encoding,
                        &channel.metadata,
                    )
                    .map_err(write_error)?;
                recovery.channels += 1;
            }
            Record::Message { header, data } if channels.contains(&header.channel_id) => {
                writer
                    .write_to_known_channel(&header, &data)
                    .map_err(write_error)?;
                recovery.messages += 1;
                recovery.last_log_time_ns = Some(
                    recovery
                        .last_log_time_ns
                        .map_or(header.log_time, |t| t.max(header.log_time)),
                );
            }
            Record::Metadata(metadata) => {
                writer.write_metadata(&metadata).map_err(write_error)?;
                recovery.metadata += 1;
            }
            Record::Attachment { header, data, .. } => {
                writer
                    .attach(&mcap::Attachment {
                        log_time: header.log_time,
                        create_time: header.create_time,
                        name: header.name,
                        media_type: header.media_type,
                        data,
                    })
                    .map_err(write_error)?;
                recovery.attachments += 1;
            }
            Record::DataEnd(_) | Record::Footer(_) => break,
            _ => {}
        }
    }
    let note = mcap::records::Metadata {
        name: "corral.recovered".to_owned(),
        metadata: [
            ("from".to_owned(), partial.display().to_string()),
            ("messages".to_owned(), recovery.messages.to_string()),
            (
                "stopped".to_owned(),
                recovery
                    .stopped
                    .clone()
                    .unwrap_or_else(|| "at the end of its data".to_owned()),
            ),
        ]
        .into_iter()
        .collect(),
    };
    writer.write_metadata(&note).map_err(write_error)?;
    writer.finish().map_err(write_error)?;
    let bytes = writer.into_inner().into_inner();
    crate::files::write_atomically(out, &bytes)?;
    Ok(recovery)
}
