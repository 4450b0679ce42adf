//! Mission logic: messages between hunters and the radio that carries them.

mod mailbox;
mod message;

pub use mailbox::Mailbox;
pub use message::{Message, MessageBody};
