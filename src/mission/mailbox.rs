//! A robot's radio: messages delivered to it this tick and messages it sends.

use crate::mission::message::Message;

#[derive(Debug, Clone, Default, PartialEq)]
/// One robot's radio: what it heard and what it will send.
pub struct Mailbox {
    /// Messages delivered since the last tick.
    pub inbox: Vec<Message>,
    /// Messages to send at this tick.
    pub outbox: Vec<Message>,
}
