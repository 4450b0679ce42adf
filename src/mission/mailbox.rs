//! A robot's radio: messages delivered to it this tick and messages it sends.

use crate::mission::message::Message;

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mailbox {
    pub inbox: Vec<Message>,
    pub outbox: Vec<Message>,
}
