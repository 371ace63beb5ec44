//! The live view: the log's messages streamed over the Foxglove SDK's WebSocket server, paced to
//! their simulation time so the Foxglove app shows a press as it runs.

use crate::SimError;
use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{Context, WebSocketServerHandle};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Counts the subscriptions clients have made, so a run can wait for its viewer.
#[derive(Default)]
struct Subscriptions(AtomicUsize);

impl ServerListener for Subscriptions {
    fn on_subscribe(&self, _client: Client, _channel: ChannelView) {
        self.0.fetch_add(1, Ordering::SeqCst);
    }
}

/// Where a live view listens and how fast it plays.
#[derive(Debug, Clone, PartialEq)]
pub struct LiveOptions {
    /// Host to bind (`127.0.0.1` keeps it on this machine).
    pub host: String,
    /// Port to bind (0: any free port, see [`LiveView::port`]).
    pub port: u16,
    /// Simulated seconds per wall-clock second (0: as fast as the simulation runs).
    pub speed: f64,
}

impl LiveOptions {
    /// The default address of the Foxglove app's WebSocket connection.
    pub const DEFAULT_ADDR: &'static str = "127.0.0.1:8765";

    /// Parses `HOST:PORT` and checks the speed.
    pub fn parse(addr: &str, speed: f64) -> Result<LiveOptions, SimError> {
        let bad = |why: &str| SimError::Live {
            addr: addr.to_string(),
            reason: why.to_string(),
        };
        let (host, port) = addr
            .rsplit_once(':')
            .ok_or_else(|| bad("expected HOST:PORT, such as 127.0.0.1:8765"))?;
        let port = port
            .parse::<u16>()
            .map_err(|_| bad("the port must be a number in 0-65535"))?;
        if host.is_empty() {
            return Err(bad("the host is empty"));
        }
        if !(speed.is_finite() && speed >= 0.0) {
            return Err(SimError::Scenario {
                field: "live_speed",
                value: speed,
                why: "must be ≥ 0 (0 streams as fast as the simulation runs)",
            });
        }
        Ok(LiveOptions {
            host: host.trim_matches(['[', ']']).to_string(),
            port,
            speed,
        })
    }
}

/// A running WebSocket server fed by a log's context.
pub struct LiveView {
    server: WebSocketServerHandle,
    subscriptions: Arc<Subscriptions>,
    speed: f64,
    /// Wall-clock time and simulation time of the first paced message.
    start: Option<(Instant, f64)>,
    /// The last simulation time told to clients, s.
    told: f64,
}

impl LiveView {
    /// Starts the server on `ctx`, so every channel of the log streams on it.
    pub fn start(ctx: &Arc<Context>, options: LiveOptions) -> Result<LiveView, SimError> {
        let subscriptions = Arc::new(Subscriptions::default());
        let server = ctx
            .websocket_server()
            .name("trowel")
            .capabilities([foxglove::websocket::Capability::Time])
            .listener(subscriptions.clone())
            .bind(options.host.clone(), options.port)
            .start_blocking()
            .map_err(|e| SimError::Live {
                addr: format!("{}:{}", options.host, options.port),
                reason: e.to_string(),
            })?;
        Ok(LiveView {
            server,
            subscriptions,
            speed: options.speed,
            start: None,
            told: f64::NEG_INFINITY,
        })
    }

    /// The port it listens on.
    pub fn port(&self) -> u16 {
        self.server.port()
    }

    /// Blocks until a client has subscribed to a topic, then gives it a moment to subscribe to
    /// the rest (the Foxglove app subscribes to what its panels show), so the run it watches
    /// starts with its first message.
    pub fn wait_for_viewer(&self) {
        while self.subscriptions.0.load(Ordering::SeqCst) == 0 {
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(Duration::from_millis(250));
    }

    /// Waits until simulation time `t` is due on the wall clock, and tells clients the time.
    pub fn pace(&mut self, t: f64) {
        if self.speed > 0.0 {
            let (wall0, t0) = *self.start.get_or_insert((Instant::now(), t));
            let due = wall0 + Duration::from_secs_f64(((t - t0) / self.speed).max(0.0));
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
        }
        // The app's clock at 100 Hz is smooth enough, and spares the clients 1 kHz messages.
        if t - self.told >= 0.01 {
            self.server
                .broadcast_time((t.max(0.0) * 1e9).round() as u64);
            self.told = t;
        }
    }

    /// Stops the server, after a moment for its clients' queues to drain.
    pub fn stop(self) {
        std::thread::sleep(Duration::from_millis(250));
        self.server.stop().wait_blocking();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn addresses_parse_as_host_and_port() {
        let o = LiveOptions::parse(LiveOptions::DEFAULT_ADDR, 1.0).unwrap();
        assert_eq!((o.host.as_str(), o.port), ("127.0.0.1", 8765));
        let v6 = LiveOptions::parse("[::1]:0", 0.0).unwrap();
        assert_eq!((v6.host.as_str(), v6.port), ("::1", 0));
        for bad in ["localhost", "h:99999", ":80", "h:-1"] {
            let e = LiveOptions::parse(bad, 1.0).unwrap_err().to_string();
            assert!(e.contains(bad) && e.contains("HOST:PORT"), "{e}");
        }
        assert!(LiveOptions::parse("h:1", -1.0).is_err());
        assert!(LiveOptions::parse("h:1", f64::NAN).is_err());
    }
}
