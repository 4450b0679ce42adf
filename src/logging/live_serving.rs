//! A recording served live: the Foxglove WebSocket server on a run's channels, and its stop after the last messages.

use crate::error::{CorralError, Result};
use crate::logging::frame_logger::LogItem;
use crate::logging::run_recorder::RunRecorder;
use crate::logging::subprotocol_relay::SubprotocolRelay;

impl RunRecorder {
    /// Serve this run's channels over the Foxglove WebSocket protocol on
    /// `host:port` (port 0: any free port); returns the bound port.
    ///
    /// corral binds the public port itself and relays each connection to
    /// the SDK server on a loopback port, so that clients offering the
    /// older subprotocol name `foxglove.websocket.v1` connect too.
    pub fn serve(&mut self, host: &str, port: u16) -> Result<u16> {
        let address = format!("{host}:{port}");
        let live_error = |message: String| CorralError::Live {
            address: address.clone(),
            message,
        };
        let listener =
            std::net::TcpListener::bind((host, port)).map_err(|e| live_error(e.to_string()))?;
        let bound = listener
            .local_addr()
            .map_err(|e| live_error(e.to_string()))?
            .port();
        let handle = self
            .context
            .websocket_server()
            .name("corral")
            .bind("127.0.0.1", 0)
            .capabilities([foxglove::websocket::Capability::Time])
            .start_blocking()
            .map_err(|e| live_error(e.to_string()))?;
        let backend = std::net::SocketAddr::from(([127, 0, 0, 1], handle.port()));
        let relay = match SubprotocolRelay::start(listener, backend) {
            Ok(relay) => relay,
            Err(e) => {
                handle.stop().wait_blocking();
                return Err(live_error(e.to_string()));
            }
        };
        self.live = Some((handle, relay));
        // A client that connects now sees the scene at once.
        self.send(LogItem::Refresh)?;
        Ok(bound)
    }

    /// Stop the live server, if one is running, after its last messages.
    pub(super) fn stop_live(&mut self) {
        if let Some((server, relay)) = self.live.take() {
            relay.stop();
            server.stop().wait_blocking();
        }
    }
}
