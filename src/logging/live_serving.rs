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
        self.send(LogItem::Live)?;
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

    /// Keep the connection open after the run ends, until `flag` is set
    /// (Ctrl-C), instead of closing it at once, which Foxglove shows as
    /// "Player problem ws:connection-failed". Connected clients get a
    /// status message saying the run is over and keep its final state.
    pub fn linger_after_the_end(&mut self, flag: std::sync::Arc<std::sync::atomic::AtomicBool>) {
        self.linger = Some(flag);
    }

    /// The lingering itself (from `finish`, once the log file is whole):
    /// a no-op without a live server, a linger flag, or after an interrupt.
    pub(super) fn linger_live(&mut self, end_s: f64, interrupted: bool) {
        let (Some((server, _)), Some(flag)) = (&self.live, &self.linger) else {
            return;
        };
        if interrupted {
            return;
        }
        server.publish_status(foxglove::websocket::Status::info(format!(
            "The run is over at {end_s:.2} s: this is its final state. Stop corral with Ctrl-C."
        )));
        while !flag.load(std::sync::atomic::Ordering::SeqCst) {
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
    }
}
