//! A channel that encodes its messages into one reused buffer: corral's own messages under their `corral.` schema names, Foxglove's with the SDK's schemas.

use std::marker::PhantomData;
use std::sync::Arc;

use foxglove::{Context, Encode, PartialMetadata, RawChannel, Schema};
use prost::Message;

/// The derive names a type's schema `<lowercase name>.<Name>`; corral's
/// messages go by `corral.<Name>`. The descriptor's package is renamed with
/// it, so that readers resolving the schema name in the descriptor (Foxglove,
/// `mcap-protobuf-support`) find the message.
pub fn corral_schema<T: Encode>() -> Schema {
    let derived = T::get_schema().expect("derived messages have a schema");
    let mut files = foxglove::prost_types::FileDescriptorSet::decode(&derived.data[..])
        .expect("the SDK writes a valid descriptor set");
    let (package, name) = derived
        .name
        .split_once('.')
        .expect("derived schema names are package.Name");
    for file in &mut files.file {
        if file.package.as_deref() == Some(package) {
            file.package = Some("corral".to_owned());
            file.name = Some(format!("corral/{name}.proto"));
        }
    }
    Schema::new(format!("corral.{name}"), "protobuf", files.encode_to_vec())
}

/// Logs `T`, encoded into one reused buffer (the SDK's own `Channel` grows
/// a small buffer per message, which showed in profiles of the logger).
pub struct EncodedChannel<T: Encode> {
    raw: Arc<RawChannel>,
    buffer: Vec<u8>,
    message: PhantomData<fn(&T)>,
}

impl<T: Encode> EncodedChannel<T> {
    /// One of corral's messages, under its `corral.` schema.
    pub fn corral(context: &Arc<Context>, topic: &str) -> Self {
        Self::with_schema(context, topic, corral_schema::<T>())
    }

    /// A Foxglove message, with the SDK's own schema.
    pub fn foxglove(context: &Arc<Context>, topic: &str) -> Self {
        let schema = T::get_schema().expect("the SDK's messages have a schema");
        Self::with_schema(context, topic, schema)
    }

    fn with_schema(context: &Arc<Context>, topic: &str, schema: Schema) -> Self {
        let raw = context
            .channel_builder(topic)
            .schema(schema)
            .message_encoding("protobuf")
            .build_raw()
            .expect("one channel per topic in a run's own context");
        Self {
            raw,
            buffer: Vec::new(),
            message: PhantomData,
        }
    }

    /// Write `message` at `log_time_ns` (simulation time).
    pub fn log(&mut self, message: &T, log_time_ns: u64) {
        if !self.raw.has_sinks() {
            return;
        }
        self.buffer.clear();
        message
            .encode(&mut self.buffer)
            .expect("a Vec grows to any message");
        self.raw
            .log_with_meta(&self.buffer, PartialMetadata::with_log_time(log_time_ns));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logging::RobotStates;

    #[test]
    fn renamed_schemas_resolve_in_their_own_descriptor() {
        let schema = corral_schema::<RobotStates>();
        assert_eq!(schema.name, "corral.RobotStates");
        let pool = prost_reflect::DescriptorPool::decode(&schema.data[..]).unwrap();
        let message = pool.get_message_by_name("corral.RobotStates").unwrap();
        let robots = message.get_field_by_name("robots").unwrap();
        assert!(robots.is_list());
        let state = robots.kind();
        let state = state.as_message().unwrap();
        assert!(state.get_field_by_name("x_cm").is_some());
        assert!(
            state
                .get_field_by_name("role")
                .unwrap()
                .kind()
                .as_enum()
                .is_some()
        );
    }
}
