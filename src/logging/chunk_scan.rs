//! An MCAP file walked by its record framing, each chunk checked on its own (size, decompression, CRC) and the summary by its CRC: what every reader checks before it trusts a log, and what `recover` resynchronises with past damage.
//!
//! A record is an opcode, a little-endian u64 length and that many bytes.
//! A flipped bit can break any of the three; the walk never trusts a
//! length beyond the file, never decompresses a chunk larger than
//! [`MAX_CHUNK_BYTES`], and after a damaged stretch looks for the next
//! place where an intact chunk (or the data's end) starts.

use mcap::records::Record;

/// A chunk claiming to decompress to more than this is damaged: corral's
/// chunks are a few MB, and trusting the field would allocate it.
pub const MAX_CHUNK_BYTES: u64 = 256 << 20;

const CHUNK: u8 = 0x06;
const DATA_END: u8 = 0x0F;
const FOOTER: u8 = 0x02;
/// The opcodes MCAP defines (header 0x01 to data end 0x0F).
const KNOWN: std::ops::RangeInclusive<u8> = 0x01..=0x0F;

/// One stretch of the file, in order.
#[derive(Debug)]
pub enum Piece {
    /// An intact record: the records it holds (a chunk's, checked and
    /// decompressed once, or the record itself).
    Record(Vec<Record<'static>>),
    /// Bytes `start .. end` that hold no intact record.
    Damaged {
        /// First byte skipped.
        start: u64,
        /// One past the last.
        end: u64,
        /// What was wrong at `start`.
        why: String,
        /// The record at `start` runs past the end of the file with nothing
        /// intact after it: the file was cut short, not damaged.
        cut_short: bool,
    },
}

/// The opcode, body and end offset of the record framed at `at`, if the
/// framing fits in `bytes`.
fn framed(bytes: &[u8], at: usize) -> Option<(u8, &[u8], usize)> {
    let header = bytes.get(at..at.checked_add(9)?)?;
    let length = u64::from_le_bytes(header[1..9].try_into().expect("eight bytes"));
    let end = (at as u64 + 9).checked_add(length)?;
    let end = usize::try_from(end).ok()?;
    Some((header[0], bytes.get(at + 9..end)?, end))
}

/// The records of the chunk whose body is `body`, checked: its size is
/// sane, it decompresses, and its CRC (when it has one) matches. Owned,
/// so they outlive the buffer they were checked in.
pub fn chunk_records(body: &[u8]) -> Result<Vec<Record<'static>>, String> {
    let Record::Chunk { header, .. } =
        mcap::read::parse_record(CHUNK, body).map_err(|e| e.to_string())?
    else {
        unreachable!("a chunk opcode parses as a chunk");
    };
    if header.uncompressed_size > MAX_CHUNK_BYTES {
        return Err(format!(
            "its header claims {} bytes uncompressed (at most {MAX_CHUNK_BYTES} are believed)",
            header.uncompressed_size
        ));
    }
    // The chunk alone between the magic and a data end record, read with
    // the CRC checked over the whole decompressed chunk before any record
    // in it is parsed (a record's own length is trusted only then), and
    // every length capped.
    let mut buffer = Vec::with_capacity(body.len() + 30);
    buffer.extend_from_slice(mcap::MAGIC);
    buffer.push(CHUNK);
    buffer.extend_from_slice(&(body.len() as u64).to_le_bytes());
    buffer.extend_from_slice(body);
    buffer.push(DATA_END);
    buffer.extend_from_slice(&4u64.to_le_bytes());
    buffer.extend_from_slice(&0u32.to_le_bytes());
    let options = mcap::sans_io::linear_reader::LinearReaderOptions::default()
        .with_skip_end_magic(true)
        .with_prevalidate_chunk_crcs(true)
        .with_record_length_limit(MAX_CHUNK_BYTES as usize);
    let mut reader = mcap::sans_io::linear_reader::LinearReader::new_with_options(options);
    let mut unread: &[u8] = &buffer;
    let mut records = Vec::new();
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| e.to_string())? {
            mcap::sans_io::linear_reader::LinearReadEvent::ReadRequest(need) => {
                let n = need.min(unread.len());
                if n == 0 {
                    break;
                }
                reader.insert(n).copy_from_slice(&unread[..n]);
                reader.notify_read(n);
                unread = &unread[n..];
            }
            mcap::sans_io::linear_reader::LinearReadEvent::Record { data, opcode } => {
                match mcap::read::parse_record(opcode, data).map_err(|e| e.to_string())? {
                    Record::DataEnd(_) => return Ok(records),
                    record => records.push(record.into_owned()),
                }
            }
        }
    }
    Err("it ends inside its records".to_owned())
}

/// An intact record: its opcode, the records it holds and where it ends.
type Intact = (u8, Vec<Record<'static>>, usize);

/// Why the record at an offset is not intact, and whether that is only
/// because its length runs past the end of the file.
struct NotIntact {
    why: String,
    cut_short: bool,
}

/// Whether the record framed at `at` is intact: a chunk whose records
/// check, or another record that parses.
fn intact(bytes: &[u8], at: usize) -> Result<Intact, NotIntact> {
    let damaged = |why: String| NotIntact {
        why,
        cut_short: false,
    };
    let Some((opcode, body, end)) = framed(bytes, at) else {
        return Err(NotIntact {
            why: "a record cut short (its length runs past the end of the file)".to_owned(),
            cut_short: true,
        });
    };
    if !KNOWN.contains(&opcode) {
        return Err(damaged(format!(
            "no MCAP record starts here (opcode {opcode:#04x})"
        )));
    }
    let records = if opcode == CHUNK {
        chunk_records(body).map_err(|why| damaged(format!("a damaged chunk: {why}")))?
    } else {
        vec![
            mcap::read::parse_record(opcode, body)
                .map_err(|e| damaged(format!("a damaged record (opcode {opcode:#04x}): {e}")))?
                .into_owned(),
        ]
    };
    Ok((opcode, records, end))
}

/// Whether the records from `at` on are intact up to a footer that ends
/// where the file's closing magic starts: a data end or footer found past
/// damage is believed only then (their few bytes also occur by chance
/// inside other records, a chunk's CRC does not).
fn clean_tail(bytes: &[u8], mut at: usize) -> bool {
    while let Ok((opcode, _, end)) = intact(bytes, at) {
        if opcode == FOOTER {
            return end + mcap::MAGIC.len() == bytes.len() && bytes.ends_with(mcap::MAGIC);
        }
        at = end;
    }
    false
}

/// The first offset after `from` where an intact chunk starts, or the
/// data end or footer of an intact tail.
fn next_intact(bytes: &[u8], from: usize) -> Option<usize> {
    (from + 1..bytes.len().saturating_sub(8)).find(|&at| match bytes[at] {
        CHUNK => intact(bytes, at).is_ok(),
        DATA_END | FOOTER => clean_tail(bytes, at),
        _ => false,
    })
}

/// Walk the records of `bytes` (an MCAP file; its magic is skipped) up to
/// the footer, through the data end and the summary section: intact
/// records as they are, damaged stretches skipped to the next intact
/// chunk. A walk that ends in damage with nothing intact
/// after it ends with that damage.
pub fn scan(bytes: &[u8]) -> Vec<Piece> {
    let mut pieces = Vec::new();
    let mut at = mcap::MAGIC.len();
    while at < bytes.len() {
        match intact(bytes, at) {
            Ok((opcode, records, end)) => {
                pieces.push(Piece::Record(records));
                if opcode == FOOTER {
                    break;
                }
                at = end;
            }
            Err(NotIntact { why, cut_short }) => {
                let resumed = next_intact(bytes, at);
                pieces.push(Piece::Damaged {
                    start: at as u64,
                    end: resumed.unwrap_or(bytes.len()) as u64,
                    why,
                    cut_short: cut_short && resumed.is_none(),
                });
                match resumed {
                    Some(next) => at = next,
                    None => break,
                }
            }
        }
    }
    pieces
}

/// Check a finished log before it is read: the summary's CRC, and each
/// chunk the summary indexes. The first problem, naming the chunk by its
/// byte offset.
pub fn check_finished(bytes: &[u8], summary: &mcap::Summary) -> Result<(), String> {
    for (k, index) in summary.chunk_indexes.iter().enumerate() {
        let at = usize::try_from(index.chunk_start_offset).unwrap_or(usize::MAX);
        match intact(bytes, at) {
            Ok((CHUNK, _, _)) => {}
            Ok((opcode, _, _)) => {
                return Err(format!(
                    "chunk {k} at byte {at}: the index points at a record of opcode {opcode:#04x}, not a chunk"
                ));
            }
            Err(NotIntact { why, .. }) => return Err(format!("chunk {k} at byte {at}: {why}")),
        }
    }
    Ok(())
}

/// Check the summary section's CRC against the footer's, before the
/// summary is parsed (`Ok` when the footer records none).
pub fn check_summary_crc(bytes: &[u8]) -> Result<(), String> {
    // The footer: opcode, length, summary start, summary offset start, CRC.
    let footer_at = bytes
        .len()
        .checked_sub(mcap::MAGIC.len() + 1 + 8 + 20)
        .ok_or("too short for a footer")?;
    let footer = &bytes[footer_at..bytes.len() - mcap::MAGIC.len()];
    if footer[0] != FOOTER {
        return Err(format!("no footer record at byte {footer_at}"));
    }
    let field = |k: usize| u64::from_le_bytes(footer[9 + 8 * k..17 + 8 * k].try_into().expect("8"));
    let summary_start = field(0);
    let saved = u32::from_le_bytes(footer[25..29].try_into().expect("4"));
    if saved == 0 || summary_start == 0 {
        return Ok(());
    }
    let start = usize::try_from(summary_start)
        .ok()
        .filter(|&s| s <= footer_at)
        .ok_or_else(|| {
            format!("the footer's summary start {summary_start} lies past the footer")
        })?;
    let calculated = crc32fast::hash(&bytes[start..footer_at + 25]);
    if calculated == saved {
        Ok(())
    } else {
        Err(format!(
            "the summary section (bytes {start} .. {footer_at}) is damaged: its CRC is {calculated:#010x}, the footer says {saved:#010x}"
        ))
    }
}
