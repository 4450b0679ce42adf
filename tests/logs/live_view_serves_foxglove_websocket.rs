//! `corral run --live` through the built binary: a plain WebSocket client
//! speaking Foxglove's protocol (subprotocol `foxglove.sdk.v1`) sees the
//! channels advertised, subscribes and receives `/tf` at the paced rate;
//! a client offering only the older name `foxglove.websocket.v1` (Foxglove
//! 1.x, Lichtblick) is answered in that name and receives `/tf` too; a port
//! in use is refused with exit 2; Ctrl-C ends it with a finished log.

use crate::common;
use crate::common::corral_command as corral;

use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use foxglove::Decode;
use foxglove::schemas::FrameTransforms;
use tungstenite::client::IntoClientRequest;
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

fn temp_dir() -> std::path::PathBuf {
    common::scratch_dir("live")
}

/// Start a live run and read the port it prints.
fn start_live(extra: &[&str]) -> (Child, u16) {
    let mut child = corral()
        .args(["run", "worlds/paper.toml", "--live", "--port", "0"])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    stdout.read_line(&mut line).unwrap();
    // Keep reading, so that the summary at the end finds the pipe open.
    std::thread::spawn(move || std::io::copy(&mut stdout, &mut std::io::sink()));
    let port = line
        .split("ws://127.0.0.1:")
        .nth(1)
        .and_then(|rest| rest.split(|c: char| !c.is_ascii_digit()).next())
        .and_then(|p| p.parse().ok())
        .unwrap_or_else(|| panic!("no port in {line:?}"));
    (child, port)
}

fn connect(port: u16) -> WebSocket<MaybeTlsStream<TcpStream>> {
    connect_offering(port, "foxglove.sdk.v1")
}

/// Connect offering only `subprotocol`; the server must answer in it.
fn connect_offering(port: u16, subprotocol: &str) -> WebSocket<MaybeTlsStream<TcpStream>> {
    let mut request = format!("ws://127.0.0.1:{port}")
        .into_client_request()
        .unwrap();
    request
        .headers_mut()
        .insert("Sec-WebSocket-Protocol", subprotocol.parse().unwrap());
    let (socket, response) = tungstenite::connect(request).unwrap();
    assert_eq!(response.headers()["Sec-WebSocket-Protocol"], subprotocol);
    socket
}

/// Subscribe to every advertised channel; return the subscription id of `/tf`.
fn subscribe_all(socket: &mut WebSocket<MaybeTlsStream<TcpStream>>) -> (u32, Vec<String>) {
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut topics = Vec::new();
    let mut tf = None;
    while tf.is_none() || topics.len() < 9 {
        assert!(Instant::now() < deadline, "advertised only {topics:?}");
        let Message::Text(text) = socket.read().unwrap() else {
            continue;
        };
        let message: serde_json::Value = serde_json::from_str(&text).unwrap();
        if message["op"] != "advertise" {
            continue;
        }
        let mut subscriptions = Vec::new();
        for channel in message["channels"].as_array().unwrap() {
            let id = 1 + topics.len() as u32;
            let topic = channel["topic"].as_str().unwrap().to_owned();
            assert_eq!(channel["encoding"], "protobuf", "{topic}");
            if topic == "/tf" {
                assert_eq!(channel["schemaName"], "foxglove.FrameTransforms");
                tf = Some(id);
            }
            subscriptions.push(serde_json::json!({ "id": id, "channelId": channel["id"] }));
            topics.push(topic);
        }
        let subscribe = serde_json::json!({ "op": "subscribe", "subscriptions": subscriptions });
        socket
            .send(Message::Text(subscribe.to_string().into()))
            .unwrap();
    }
    (tf.unwrap(), topics)
}

/// The next `/tf` message: (log time ns, wall time received, transforms).
fn next_tf(
    socket: &mut WebSocket<MaybeTlsStream<TcpStream>>,
    subscription: u32,
) -> (u64, Instant, FrameTransforms) {
    loop {
        if let Message::Binary(data) = socket.read().unwrap() {
            // Opcode 1 (message data), subscription id, log time, payload.
            if data[0] == 1 && u32::from_le_bytes(data[1..5].try_into().unwrap()) == subscription {
                let time = u64::from_le_bytes(data[5..13].try_into().unwrap());
                let message = FrameTransforms::decode(&data[13..]).unwrap();
                return (time, Instant::now(), message);
            }
        }
    }
}

fn interrupt(child: &mut Child) -> Option<i32> {
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    child.wait().unwrap().code()
}

#[test]
fn a_websocket_client_subscribes_and_receives_tf_paced_by_speed() {
    let dir = temp_dir();
    let log = dir.join("live.mcap");
    let out = log.to_str().unwrap();
    let (mut child, port) = start_live(&["--speed", "2", "--duration", "120", "--out", out]);
    let mut socket = connect(port);
    let (tf, topics) = subscribe_all(&mut socket);
    for topic in ["/tf", "/robots", "/arena", "/robot_states", "/metrics"] {
        assert!(
            topics.iter().any(|t| t == topic),
            "{topic} not in {topics:?}"
        );
    }
    let (first_ns, first_at, transforms) = next_tf(&mut socket, tf);
    assert_eq!(
        transforms.transforms.len(),
        22,
        "one transform per robot and one per label"
    );
    assert_eq!(transforms.transforms[0].child_frame_id, "robot_0");
    std::thread::sleep(Duration::from_millis(1500));
    // Skip what queued while this test slept: the newest message shows the pace.
    let mut last = next_tf(&mut socket, tf);
    let started = Instant::now();
    while started.elapsed() < Duration::from_millis(300) {
        last = next_tf(&mut socket, tf);
    }
    let (last_ns, last_at, _) = last;
    let simulated_s = (last_ns - first_ns) as f64 * 1e-9;
    let wall_s = (last_at - first_at).as_secs_f64();
    let pace = simulated_s / wall_s;
    assert!(
        (1.4..2.6).contains(&pace),
        "--speed 2 ran {simulated_s:.2} s of simulation in {wall_s:.2} s"
    );
    drop(socket);
    assert_eq!(interrupt(&mut child), Some(130), "Ctrl-C ends a live run");
    let verify = corral().arg("verify").arg(&log).output().unwrap();
    assert_eq!(
        verify.status.code(),
        Some(0),
        "the live run's log: {}",
        String::from_utf8_lossy(&verify.stdout)
    );
}

#[test]
fn a_client_offering_only_the_foxglove_1x_name_receives_tf() {
    let (mut child, port) = start_live(&["--no-log", "--duration", "120"]);
    // Two clients at once, one per name, both served by the same run.
    let mut legacy = connect_offering(port, "foxglove.websocket.v1");
    let mut sdk = connect(port);
    let (tf, topics) = subscribe_all(&mut legacy);
    assert!(topics.iter().any(|t| t == "/robots"), "{topics:?}");
    let (first_ns, _, transforms) = next_tf(&mut legacy, tf);
    assert_eq!(
        transforms.transforms.len(),
        22,
        "one transform per robot and one per label"
    );
    let (later_ns, _, _) = next_tf(&mut legacy, tf);
    assert!(later_ns > first_ns, "the legacy client keeps receiving");
    let (sdk_tf, _) = subscribe_all(&mut sdk);
    next_tf(&mut sdk, sdk_tf);
    drop(legacy);
    drop(sdk);
    assert_eq!(interrupt(&mut child), Some(130));
}

#[test]
fn a_live_port_in_use_is_refused_with_exit_2() {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let output = corral()
        .args([
            "run",
            "worlds/paper.toml",
            "--live",
            "--no-log",
            "--port",
            &port,
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(stderr.contains(&port), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn a_live_run_that_ends_says_so_and_keeps_serving_until_ctrl_c() {
    // Before, the server closed as the run ended, and Foxglove showed
    // "Player problem ws:connection-failed".
    let log = temp_dir().join("ended.mcap");
    let out = log.to_str().unwrap();
    let (mut child, port) = start_live(&["--speed", "10", "--duration", "1", "--out", out]);
    let mut socket = connect(port);
    let deadline = Instant::now() + Duration::from_secs(30);
    let status = loop {
        assert!(Instant::now() < deadline, "no status message");
        let Message::Text(text) = socket.read().unwrap() else {
            continue;
        };
        let message: serde_json::Value = serde_json::from_str(&text).unwrap();
        if message["op"] == "status" {
            break message;
        }
    };
    assert!(
        status["message"]
            .as_str()
            .unwrap()
            .contains("The run is over at 1.00 s"),
        "{status}"
    );
    // The log is whole while the view lingers, the server still takes a
    // new client, and the process waits for Ctrl-C.
    corral::logging::LogFile::open(&log)
        .unwrap()
        .overview()
        .unwrap();
    let _late = connect(port);
    std::thread::sleep(Duration::from_millis(500));
    assert!(child.try_wait().unwrap().is_none(), "ended before Ctrl-C");
    assert_eq!(interrupt(&mut child), Some(0), "a finished run ends with 0");
    // For scripts, --exit-at-end ends with the run.
    let started = Instant::now();
    let status = corral()
        .args([
            "run",
            "worlds/tiny.toml",
            "--live",
            "--port",
            "0",
            "--speed",
            "20",
            "--duration",
            "1",
            "--no-log",
            "--exit-at-end",
        ])
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    assert!(started.elapsed() < Duration::from_secs(20));
}
