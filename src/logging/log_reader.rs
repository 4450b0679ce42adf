//! Reads corral logs back: channels, counts, metadata, the world, and messages decoded with the schemas the log embeds.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use prost_reflect::{DescriptorPool, DynamicMessage, MessageDescriptor, ReflectMessage, Value};

use crate::error::{CorralError, Result};
use crate::logging::corral_messages::{Kind, RobotState, Role};

/// What `corral inspect` shows of a log.
#[derive(Debug, Clone, PartialEq)]
pub struct LogOverview {
    /// The library that wrote it (the MCAP header's).
    pub library: String,
    /// (topic, schema name, message count) per channel, by topic.
    pub channels: Vec<(String, String, u64)>,
    /// Messages in the log.
    pub message_count: u64,
    /// First message's time, ns.
    pub start_ns: u64,
    /// Last message's time, ns.
    pub end_ns: u64,
    /// Metadata records by name.
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// (name, media type, size) per attachment.
    pub attachments: Vec<(String, String, usize)>,
}

/// A log file in memory.
pub struct LogFile {
    /// Where it was read from.
    pub path: PathBuf,
    bytes: Vec<u8>,
    /// The summary, once it and every chunk it indexes have been checked
    /// (or the first problem found).
    checked: std::cell::OnceCell<std::result::Result<mcap::Summary, String>>,
}

impl LogFile {
    /// Read and map the log at `path`, checking it is an MCAP file.
    pub fn open(path: &Path) -> Result<Self> {
        let bytes = crate::files::read_regular_file(path)?;
        Ok(Self {
            path: path.to_owned(),
            bytes,
            checked: std::cell::OnceCell::new(),
        })
    }

    /// A log already in memory (a recorder's [`finish`](super::RunRecorder::finish)).
    pub fn from_bytes(name: &str, bytes: Vec<u8>) -> Self {
        Self {
            path: PathBuf::from(name),
            bytes,
            checked: std::cell::OnceCell::new(),
        }
    }

    fn error(&self, message: impl std::fmt::Display) -> CorralError {
        CorralError::Log {
            path: self.path.clone(),
            message: message.to_string(),
        }
    }

    /// A file that starts as MCAP but does not end as one: a run cut short
    /// (killed, or a full disk) before its log was finished.
    fn is_unfinished(&self) -> bool {
        self.bytes.starts_with(mcap::MAGIC) && !self.bytes.ends_with(mcap::MAGIC)
    }

    fn summary(&self) -> Result<&mcap::Summary> {
        if !self.bytes.starts_with(mcap::MAGIC) {
            let looks_like_toml = self.path.extension().is_some_and(|e| e == "toml")
                || std::str::from_utf8(&self.bytes).ok().is_some_and(|text| {
                    !text.trim().is_empty() && text.parse::<toml::Table>().is_ok()
                });
            return Err(CorralError::Argument {
                what: self.path.display().to_string(),
                problem: if looks_like_toml {
                    "is a TOML file (a world file?), not an MCAP log; give a log a run wrote (corral run WORLD --out LOG)".to_owned()
                } else {
                    "is not an MCAP log (it does not start with MCAP's magic bytes)".to_owned()
                },
            });
        }
        if self.is_unfinished() {
            return Err(self.error(format!(
                "an unfinished log (it stops before its end, as a run cut short or a full disk leaves it); `corral recover {} --out LOG` rewrites what it holds as a finished log",
                self.path.display()
            )));
        }
        self.checked
            .get_or_init(|| self.checked_summary())
            .as_ref()
            .map_err(|message| self.error(message))
    }

    /// The summary, read only after its CRC checks, and every chunk it
    /// indexes checked (size, decompression, CRC) before any is read: a
    /// damaged log is refused, naming the first bad chunk by its offset.
    fn checked_summary(&self) -> std::result::Result<mcap::Summary, String> {
        use crate::logging::chunk_scan::{check_finished, check_summary_crc};
        let recover = format!(
            "; `corral recover {} --out LOG` keeps every intact chunk",
            self.path.display()
        );
        check_summary_crc(&self.bytes).map_err(|why| why + &recover)?;
        let summary = mcap::Summary::read(&self.bytes)
            .map_err(|e| e.to_string())?
            .ok_or("no summary section (the file was not finished)")?;
        check_finished(&self.bytes, &summary).map_err(|why| why + &recover)?;
        Ok(summary)
    }

    /// Its header, channels, counts and time range.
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

    /// Every message on `topic`, in file order, decoded with the protobuf
    /// schema the log holds for it: (log time, message).
    pub fn messages(&self, topic: &str) -> Result<Vec<(u64, DynamicMessage)>> {
        let mut descriptor: Option<(u16, MessageDescriptor)> = None;
        let mut decoded = Vec::new();
        // Every chunk is checked before a message is read.
        self.summary()?;
        for message in mcap::MessageStream::new(&self.bytes).map_err(|e| self.error(e))? {
            let message = message.map_err(|e| self.error(e))?;
            if message.channel.topic != topic {
                continue;
            }
            let known = descriptor
                .as_ref()
                .filter(|(id, _)| *id == message.channel.id);
            let message_descriptor = match known {
                Some((_, d)) => d.clone(),
                None => {
                    let d = self.descriptor(&message.channel)?;
                    descriptor = Some((message.channel.id, d.clone()));
                    d
                }
            };
            let value = DynamicMessage::decode(message_descriptor, &message.data[..])
                .map_err(|e| self.error(format!("{topic}: {e}")))?;
            decoded.push((message.log_time, value));
        }
        Ok(decoded)
    }

    /// Messages on `topic` as JSON (proto field names, defaults included,
    /// enums as numbers as Foxglove shows them): for tests and tools.
    pub fn messages_json(&self, topic: &str) -> Result<Vec<(u64, serde_json::Value)>> {
        let options = prost_reflect::SerializeOptions::new()
            .use_proto_field_name(true)
            .skip_default_fields(false)
            .stringify_64_bit_integers(false)
            .use_enum_numbers(true);
        self.messages(topic)?
            .into_iter()
            .map(|(t, m)| {
                let value = m
                    .serialize_with_options(serde_json::value::Serializer, &options)
                    .map_err(|e| self.error(format!("{topic}: {e}")))?;
                Ok((t, value))
            })
            .collect()
    }

    fn descriptor(&self, channel: &mcap::Channel<'_>) -> Result<MessageDescriptor> {
        let topic = &channel.topic;
        let schema = channel
            .schema
            .as_ref()
            .ok_or_else(|| self.error(format!("{topic}: no schema")))?;
        if schema.encoding != "protobuf" {
            return Err(self.error(format!(
                "{topic}: schema encoding `{}`, not protobuf (a log from an older corral?)",
                schema.encoding
            )));
        }
        // prost-reflect 0.16.5 panics while it reports some malformed
        // descriptors (an unknown `syntax` among them): refuse those first.
        let files = <prost_reflect::prost_types::FileDescriptorSet as prost::Message>::decode(
            &schema.data[..],
        )
        .map_err(|e| self.error(format!("{topic}: schema {}: {e}", schema.name)))?;
        if let Some(syntax) = files
            .file
            .iter()
            .filter_map(|f| f.syntax.as_deref())
            .find(|s| !matches!(*s, "" | "proto2" | "proto3"))
        {
            return Err(self.error(format!(
                "{topic}: schema {}: unknown protobuf syntax `{}` (proto2 or proto3)",
                schema.name,
                syntax.escape_default()
            )));
        }
        let pool = DescriptorPool::decode(&schema.data[..])
            .map_err(|e| self.error(format!("{topic}: schema {}: {e}", schema.name)))?;
        pool.get_message_by_name(&schema.name)
            .ok_or_else(|| self.error(format!("{topic}: schema lacks message {}", schema.name)))
    }

    /// Every robot in every `/robot_states` message, in file order: (log time, state).
    pub fn robot_states(&self) -> Result<Vec<(u64, RobotState)>> {
        let mut states = Vec::new();
        for (time, message) in self.messages("/robot_states")? {
            let robots = message
                .get_field_by_name("robots")
                .ok_or_else(|| self.error("/robot_states: no field `robots`"))?;
            for robot in robots.as_list().unwrap_or_default() {
                let robot = robot
                    .as_message()
                    .ok_or_else(|| self.error("/robot_states: a robot is not a message"))?;
                states.push((time, self.robot_state(robot)?));
            }
        }
        Ok(states)
    }

    fn robot_state(&self, message: &DynamicMessage) -> Result<RobotState> {
        let field = |name: &str| -> Result<Option<Value>> {
            let descriptor = message.descriptor();
            let field = descriptor
                .get_field_by_name(name)
                .ok_or_else(|| self.error(format!("/robot_states: no field `{name}`")))?;
            let absent = field.supports_presence() && !message.has_field(&field);
            Ok((!absent).then(|| message.get_field(&field).into_owned()))
        };
        let f32_of = |name: &str| -> Result<f32> {
            Ok(field(name)?.and_then(|v| v.as_f32()).unwrap_or(0.0))
        };
        let optional_f32 =
            |name: &str| -> Result<Option<f32>> { Ok(field(name)?.and_then(|v| v.as_f32())) };
        let optional_u32 =
            |name: &str| -> Result<Option<u32>> { Ok(field(name)?.and_then(|v| v.as_u32())) };
        let enum_of = |name: &str| -> Result<i32> {
            Ok(field(name)?.and_then(|v| v.as_enum_number()).unwrap_or(0))
        };
        let role_number = enum_of("role")?;
        let role = [
            Role::Patrolling,
            Role::Leader,
            Role::Follower,
            Role::Free,
            Role::Captured,
            Role::Failed,
            Role::Exhausted,
        ]
        .into_iter()
        .find(|r| *r as i32 == role_number)
        .unwrap_or(Role::Patrolling);
        Ok(RobotState {
            id: optional_u32("id")?.unwrap_or(0),
            kind: if enum_of("kind")? == Kind::Target as i32 {
                Kind::Target
            } else {
                Kind::Hunter
            },
            role,
            x_cm: f32_of("x_cm")?,
            y_cm: f32_of("y_cm")?,
            heading_rad: f32_of("heading_rad")?,
            speed_cm_s: f32_of("speed_cm_s")?,
            omega_rad_s: f32_of("omega_rad_s")?,
            cmd_v_cm_s: optional_f32("cmd_v_cm_s")?,
            cmd_omega_rad_s: optional_f32("cmd_omega_rad_s")?,
            wheel_left_cm_s: f32_of("wheel_left_cm_s")?,
            wheel_right_cm_s: f32_of("wheel_right_cm_s")?,
            energy_used: field("energy_used")?
                .and_then(|v| v.as_f64())
                .unwrap_or(0.0),
            energy_drawn_j: field("energy_drawn_j")?
                .and_then(|v| v.as_f64())
                .unwrap_or(0.0),
            target: optional_u32("target")?,
            leader: optional_u32("leader")?,
        })
    }
}
