//! A thin handshake layer in front of the SDK's WebSocket server, so that
//! clients offering the older subprotocol name `foxglove.websocket.v1`
//! (Foxglove 1.x, Lichtblick) connect as well as those offering the SDK's.
//!
//! The SDK server (foxglove 0.30) accepts only `foxglove.sdk.v1` and
//! `foxglove.sdk.v1.1`, and has no option to accept more. The data on the
//! wire of `foxglove.websocket.v1` is what the SDK sends under
//! `foxglove.sdk.v1` (inline schemas), so the relay renames the offered
//! subprotocol in the upgrade request, renames it back in the response, and
//! then copies bytes both ways untouched. Clients offering an SDK name are
//! passed through as they are.

use std::io::{self, Read, Write};
use std::net::{Shutdown, SocketAddr, TcpListener, TcpStream};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

/// The subprotocol name of the Foxglove WebSocket protocol before the SDK.
const LEGACY_SUBPROTOCOL: &str = "foxglove.websocket.v1";
/// The SDK's name for the same protocol, with schemas inline.
const SDK_SUBPROTOCOL: &str = "foxglove.sdk.v1";
/// Longest HTTP head the relay reads before giving up on a connection.
const MAX_HEAD_BYTES: usize = 16 * 1024;
/// How long a client may take to send its upgrade request.
const HEAD_TIMEOUT: Duration = Duration::from_secs(10);
/// How often the accept loop looks at its stop flag.
const ACCEPT_NAP: Duration = Duration::from_millis(20);

/// Accepts connections on the public port and relays each to the SDK server.
pub struct SubprotocolRelay {
    stop: Arc<AtomicBool>,
    accept_thread: Option<JoinHandle<()>>,
}

impl SubprotocolRelay {
    /// Relay every connection accepted on `listener` to `backend`.
    pub fn start(listener: TcpListener, backend: SocketAddr) -> io::Result<Self> {
        listener.set_nonblocking(true)?;
        let stop = Arc::new(AtomicBool::new(false));
        let stop_flag = Arc::clone(&stop);
        let accept_thread = std::thread::Builder::new()
            .name("corral-live-relay".into())
            .spawn(move || accept_loop(&listener, backend, &stop_flag))?;
        Ok(Self {
            stop,
            accept_thread: Some(accept_thread),
        })
    }

    /// Stop accepting; connections already relayed end when the server
    /// behind them closes.
    pub fn stop(mut self) {
        self.stop_accepting();
    }

    fn stop_accepting(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.accept_thread.take() {
            let _ = thread.join();
        }
    }
}

impl Drop for SubprotocolRelay {
    fn drop(&mut self) {
        self.stop_accepting();
    }
}

fn accept_loop(listener: &TcpListener, backend: SocketAddr, stop: &AtomicBool) {
    while !stop.load(Ordering::Relaxed) {
        match listener.accept() {
            Ok((client, _)) => {
                // A connection that fails only ends itself.
                let _ = std::thread::Builder::new()
                    .name("corral-live-connection".into())
                    .spawn(move || {
                        let _ = relay_connection(client, backend);
                    });
            }
            Err(e) if e.kind() == io::ErrorKind::WouldBlock => std::thread::sleep(ACCEPT_NAP),
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            // Out of descriptors and the like: wait, then try again.
            Err(_) => std::thread::sleep(ACCEPT_NAP),
        }
    }
}

/// Relay one client: rewrite the handshake, then copy bytes both ways.
fn relay_connection(mut client: TcpStream, backend: SocketAddr) -> io::Result<()> {
    client.set_nonblocking(false)?;
    client.set_read_timeout(Some(HEAD_TIMEOUT))?;
    let (request, rest) = read_head(&mut client)?;
    let (request, renamed) = offer_sdk_name(&request);
    let mut server = TcpStream::connect(backend)?;
    server.set_nodelay(true)?;
    client.set_nodelay(true)?;
    server.write_all(request.as_bytes())?;
    server.write_all(&rest)?;

    server.set_read_timeout(Some(HEAD_TIMEOUT))?;
    let (response, rest) = read_head(&mut server)?;
    let response = if renamed {
        answer_legacy_name(&response)
    } else {
        response
    };
    client.write_all(response.as_bytes())?;
    client.write_all(&rest)?;
    client.set_read_timeout(None)?;
    server.set_read_timeout(None)?;

    let mut client_reader = client.try_clone()?;
    let mut server_writer = server.try_clone()?;
    let upstream = std::thread::Builder::new()
        .name("corral-live-upstream".into())
        .spawn(move || {
            let _ = io::copy(&mut client_reader, &mut server_writer);
            let _ = server_writer.shutdown(Shutdown::Write);
        })?;
    let _ = io::copy(&mut server, &mut client);
    let _ = client.shutdown(Shutdown::Both);
    let _ = server.shutdown(Shutdown::Both);
    let _ = upstream.join();
    Ok(())
}

/// Read an HTTP head (up to the blank line); return it and any bytes after.
fn read_head(stream: &mut TcpStream) -> io::Result<(String, Vec<u8>)> {
    let mut buffer = Vec::with_capacity(1024);
    let mut chunk = [0_u8; 4096];
    loop {
        if let Some(end) = find_head_end(&buffer) {
            let rest = buffer.split_off(end);
            let head = String::from_utf8(buffer)
                .map_err(|_| io::Error::new(io::ErrorKind::InvalidData, "head is not UTF-8"))?;
            return Ok((head, rest));
        }
        if buffer.len() > MAX_HEAD_BYTES {
            return Err(io::Error::new(io::ErrorKind::InvalidData, "head too long"));
        }
        let read = stream.read(&mut chunk)?;
        if read == 0 {
            return Err(io::ErrorKind::UnexpectedEof.into());
        }
        buffer.extend_from_slice(&chunk[..read]);
    }
}

/// The index just past the `\r\n\r\n` that ends an HTTP head.
fn find_head_end(buffer: &[u8]) -> Option<usize> {
    buffer
        .windows(4)
        .position(|window| window == b"\r\n\r\n")
        .map(|at| at + 4)
}

/// The request with `foxglove.websocket.v1` renamed to the SDK's name, if
/// the client offers it and no SDK name; and whether it was renamed.
fn offer_sdk_name(request: &str) -> (String, bool) {
    let mut renamed = false;
    let lines: Vec<String> = request
        .split_inclusive("\r\n")
        .map(|line| match protocol_header(line) {
            Some(offered) => {
                let names: Vec<&str> = offered.split(',').map(str::trim).collect();
                let offers_sdk = names.iter().any(|name| name.starts_with("foxglove.sdk."));
                if names.contains(&LEGACY_SUBPROTOCOL) && !offers_sdk {
                    renamed = true;
                    let names: Vec<&str> = names
                        .iter()
                        .map(|&name| {
                            if name == LEGACY_SUBPROTOCOL {
                                SDK_SUBPROTOCOL
                            } else {
                                name
                            }
                        })
                        .collect();
                    format!("Sec-WebSocket-Protocol: {}\r\n", names.join(", "))
                } else {
                    line.to_owned()
                }
            }
            None => line.to_owned(),
        })
        .collect();
    (lines.concat(), renamed)
}

/// The response with the SDK's subprotocol name renamed back to the one the
/// client offered.
fn answer_legacy_name(response: &str) -> String {
    response
        .split_inclusive("\r\n")
        .map(|line| match protocol_header(line) {
            Some(chosen) if chosen.trim() == SDK_SUBPROTOCOL => {
                format!("Sec-WebSocket-Protocol: {LEGACY_SUBPROTOCOL}\r\n")
            }
            _ => line.to_owned(),
        })
        .collect()
}

/// The value of a `Sec-WebSocket-Protocol` header line, if `line` is one.
fn protocol_header(line: &str) -> Option<&str> {
    let (name, value) = line.split_once(':')?;
    name.trim()
        .eq_ignore_ascii_case("sec-websocket-protocol")
        .then(|| value.trim_end_matches("\r\n").trim())
}

#[cfg(test)]
mod tests {
    use super::*;

    const REQUEST: &str =
        "GET / HTTP/1.1\r\nHost: x\r\nsec-websocket-protocol: foxglove.websocket.v1\r\n\r\n";

    #[test]
    fn a_legacy_offer_is_renamed_and_the_answer_renamed_back() {
        let (request, renamed) = offer_sdk_name(REQUEST);
        assert!(renamed);
        assert!(request.contains("Sec-WebSocket-Protocol: foxglove.sdk.v1\r\n"));
        assert!(!request.contains(LEGACY_SUBPROTOCOL));
        assert!(request.ends_with("\r\n\r\n"));
        let response =
            "HTTP/1.1 101 Switching Protocols\r\nSec-WebSocket-Protocol: foxglove.sdk.v1\r\n\r\n";
        let answer = answer_legacy_name(response);
        assert_eq!(
            answer,
            "HTTP/1.1 101 Switching Protocols\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n"
        );
    }

    #[test]
    fn an_sdk_offer_passes_unchanged() {
        let request = REQUEST.replace(
            "foxglove.websocket.v1",
            "foxglove.websocket.v1, foxglove.sdk.v1.1",
        );
        let (rewritten, renamed) = offer_sdk_name(&request);
        assert!(!renamed);
        assert_eq!(rewritten, request);
    }

    #[test]
    fn a_head_ends_at_the_blank_line() {
        assert_eq!(find_head_end(b"GET /\r\n\r\nabc"), Some(9));
        assert_eq!(find_head_end(b"GET /\r\n"), None);
    }
}
