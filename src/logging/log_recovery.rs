//! `corral recover`: what an interrupted or full-disk run wrote, rewritten as an indexed, finished MCAP log.

use std::collections::BTreeSet;
use std::path::Path;

use mcap::records::Record;

use crate::logging::chunk_scan::Piece;

use crate::error::{CorralError, Result};

/// Bytes `recover` skipped because they held no intact record.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SkippedBytes {
    /// First byte skipped.
    pub start: u64,
    /// One past the last.
    pub end: u64,
    /// What was wrong there.
    pub why: String,
    /// Log time of the last message kept before it, ns (`None` at the start).
    pub after_log_time_ns: Option<u64>,
    /// Log time of the first message kept after it, ns (`None` at the end).
    pub before_log_time_ns: Option<u64>,
}

impl SkippedBytes {
    /// `bytes 1200 .. 5000 (a damaged chunk: ...), messages between 12.000 and 19.500 s lost`.
    pub fn text(&self) -> String {
        let time = |t: Option<u64>, or: &str| {
            t.map_or_else(|| or.to_owned(), |t| format!("{:.3} s", t as f64 * 1e-9))
        };
        format!(
            "bytes {} .. {} ({}): messages between {} and {} lost",
            self.start,
            self.end,
            self.why,
            time(self.after_log_time_ns, "the start"),
            time(self.before_log_time_ns, "the end")
        )
    }
}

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
    /// Why reading stopped before a proper end (the file ends inside a
    /// record, as a run cut short leaves it), if it did.
    pub stopped: Option<String>,
    /// Damaged stretches skipped with intact records after them, or a
    /// whole record at the end that failed its check: data lost.
    pub skipped: Vec<SkippedBytes>,
}

impl Recovery {
    /// Whether anything written whole was lost (a damaged stretch was
    /// skipped). A file that merely ends inside its last record lost
    /// only what was never written whole.
    pub fn dropped_data(&self) -> bool {
        !self.skipped.is_empty()
    }
}

/// Read `partial` record by record, each chunk checked on its own (size,
/// decompression, CRC), skipping past any damaged stretch to the next
/// intact chunk, and write what it holds (schemas, channels, messages,
/// metadata, attachments) to `out` as a finished, indexed MCAP file,
/// atomically. A message whose chunk failed its check is never written.
/// A metadata record `corral.recovered` says where it came from, why
/// reading stopped and what was skipped.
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
        skipped: Vec::new(),
    };
    let (mut schemas, mut channels) = (BTreeSet::new(), BTreeSet::new());
    let pieces = crate::logging::chunk_scan::scan(&bytes);
    // Schemas and channels first, from every intact chunk and the summary
    // section: a damaged chunk that held a channel's first record must not
    // take the channel's later messages with it. Each is added once.
    for piece in &pieces {
        let Piece::Record(records) = piece else {
            continue;
        };
        for record in records {
            match record {
                Record::Schema { header, data } if schemas.insert(header.id) => {
                    writer
                        .add_schema_with_id(header.id, &header.name, &header.encoding, data)
                        .map_err(write_error)?;
                    recovery.schemas += 1;
                }
                Record::Channel(channel)
                    if (channel.schema_id == 0 || schemas.contains(&channel.schema_id))
                        && channels.insert(channel.id) =>
                {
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
                _ => {}
            }
        }
    }
    let keep = |record: Record<'_>,
                recovery: &mut Recovery,
                writer: &mut mcap::Writer<_>|
     -> Result<bool> {
        match record {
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
                // The first message after a skip bounds the time it lost.
                if let Some(skip) = recovery
                    .skipped
                    .last_mut()
                    .filter(|s| s.before_log_time_ns.is_none())
                {
                    skip.before_log_time_ns = Some(header.log_time);
                }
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
            Record::DataEnd(_) | Record::Footer(_) => return Ok(false),
            _ => {}
        }
        Ok(true)
    };
    'pieces: for piece in pieces {
        match piece {
            Piece::Record(records) => {
                for record in records {
                    if !keep(record, &mut recovery, &mut writer)? {
                        break 'pieces;
                    }
                }
            }
            // The file ends inside its last record: what a run cut short leaves.
            Piece::Damaged {
                why,
                cut_short: true,
                ..
            } => {
                recovery.stopped = Some(why);
            }
            Piece::Damaged {
                start, end, why, ..
            } => recovery.skipped.push(SkippedBytes {
                start,
                end,
                why,
                after_log_time_ns: recovery.last_log_time_ns,
                before_log_time_ns: None,
            }),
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
            (
                "skipped".to_owned(),
                if recovery.skipped.is_empty() {
                    "nothing".to_owned()
                } else {
                    recovery
                        .skipped
                        .iter()
                        .map(SkippedBytes::text)
                        .collect::<Vec<_>>()
                        .join("; ")
                },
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
