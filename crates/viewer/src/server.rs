//! The viewer's server: the page and its scripts over HTTP, the match over a websocket
//! (`/ws`), the camera's top view as PNG (`/camera.png`) and the latest frame as JSON
//! (`/frame.json`, for scripts). It runs on its own thread with its own runtime, so the
//! match loop stays plain synchronous code: it publishes frames and takes controls.
//!
//! Every client gets the scene when it connects and then the newest frame whenever
//! there is one; a slow client skips frames instead of holding the match up. A client
//! that sends something that is not a valid [`Control`] is counted and ignored; one that
//! goes away, cleanly or not, only ends its own connection.

use crate::camera::top_view_png;
use crate::message::{Control, Frame, Scene, ServerMessage};
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::State;
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use field::{Calibration, CameraFrame};
use std::collections::VecDeque;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use tokio::sync::watch;

const INDEX_HTML: &str = include_str!("../assets/index.html");
const VIEWER_JS: &str = include_str!("../assets/viewer.js");
const VIEWER_CSS: &str = include_str!("../assets/viewer.css");

/// Controls waiting for the match loop beyond this are dropped (a client flooding us).
const MAX_PENDING_CONTROLS: usize = 1024;
/// The largest message a client may send, bytes.
const MAX_CLIENT_MESSAGE: usize = 4096;
/// The top view's width, pixels.
const CAMERA_WIDTH: u32 = 640;

#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    #[error("cannot listen on {0}: {1}")]
    Bind(SocketAddr, std::io::Error),
    #[error("cannot start the viewer's server: {0}")]
    Start(std::io::Error),
}

/// What the server has seen, for tests and the closing report.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ViewerStats {
    /// Websocket clients connected now.
    pub clients: u64,
    /// Websocket connections ever accepted.
    pub connections: u64,
    /// Messages from clients that were not valid controls.
    pub bad_messages: u64,
    /// Valid controls received.
    pub controls: u64,
    /// Frames sent, all clients together.
    pub frames_sent: u64,
}

#[derive(Default)]
struct Counters {
    clients: AtomicU64,
    connections: AtomicU64,
    bad_messages: AtomicU64,
    controls: AtomicU64,
    frames_sent: AtomicU64,
}

struct CameraImage {
    number: u64,
    frame: CameraFrame,
    calibration: Calibration,
    extent: [f64; 4],
    png: Option<Arc<Vec<u8>>>,
}

struct Shared {
    scene: watch::Sender<Arc<str>>,
    frame: watch::Sender<Arc<str>>,
    controls: Mutex<VecDeque<Control>>,
    camera: Mutex<Option<CameraImage>>,
    counters: Counters,
}

/// A running viewer server; dropping it stops the server.
pub struct Viewer {
    shared: Arc<Shared>,
    addr: SocketAddr,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Viewer {
    /// Listens on `addr` (port 0 picks a free one, see [`Viewer::addr`]) and serves
    /// `scene` until dropped.
    pub fn start(addr: SocketAddr, scene: &Scene) -> Result<Viewer, ViewerError> {
        let listener = std::net::TcpListener::bind(addr).map_err(|e| ViewerError::Bind(addr, e))?;
        listener
            .set_nonblocking(true)
            .map_err(|e| ViewerError::Bind(addr, e))?;
        let local = listener
            .local_addr()
            .map_err(|e| ViewerError::Bind(addr, e))?;
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(ViewerError::Start)?;
        let shared = Arc::new(Shared {
            scene: watch::Sender::new(scene_text(scene)),
            frame: watch::Sender::new(Arc::from("")),
            controls: Mutex::new(VecDeque::new()),
            camera: Mutex::new(None),
            counters: Counters::default(),
        });
        let app = Router::new()
            .route(
                "/",
                get(|| async { page(INDEX_HTML, "text/html; charset=utf-8") }),
            )
            .route(
                "/viewer.js",
                get(|| async { page(VIEWER_JS, "text/javascript; charset=utf-8") }),
            )
            .route(
                "/viewer.css",
                get(|| async { page(VIEWER_CSS, "text/css; charset=utf-8") }),
            )
            .route("/frame.json", get(latest_frame))
            .route("/camera.png", get(camera_png))
            .route("/ws", get(websocket))
            .with_state(shared.clone());
        let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
        let thread = std::thread::Builder::new()
            .name("viewer".into())
            .spawn(move || {
                runtime.block_on(async move {
                    let Ok(listener) = tokio::net::TcpListener::from_std(listener) else {
                        return;
                    };
                    // Dropping the server (and then the runtime) ends every connection;
                    // a graceful shutdown would wait for websockets that never end.
                    tokio::select! {
                        _ = axum::serve(listener, app) => {}
                        _ = stopped => {}
                    }
                });
            })
            .map_err(ViewerError::Start)?;
        Ok(Viewer {
            shared,
            addr: local,
            stop: Some(stop),
            thread: Some(thread),
        })
    }

    /// Where the server listens.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Sends `scene` to every client (and to those that connect later).
    pub fn set_scene(&self, scene: &Scene) {
        self.shared.scene.send_replace(scene_text(scene));
    }

    /// Makes `frame` the newest frame.
    pub fn publish(&self, frame: &Frame) {
        let text = serde_json::to_string(&ServerMessage::Frame(frame.clone())).unwrap_or_default();
        self.shared.frame.send_replace(Arc::from(text));
    }

    /// The camera frame that frames numbered `number` refer to; its top view is made
    /// when a client asks for it.
    pub fn publish_camera(
        &self,
        number: u64,
        frame: &CameraFrame,
        calibration: &Calibration,
        extent: [f64; 4],
    ) {
        if let Ok(mut camera) = self.shared.camera.lock() {
            *camera = Some(CameraImage {
                number,
                frame: frame.clone(),
                calibration: *calibration,
                extent,
                png: None,
            });
        }
    }

    /// The controls received since the last call, oldest first.
    pub fn take_controls(&self) -> Vec<Control> {
        match self.shared.controls.lock() {
            Ok(mut queue) => queue.drain(..).collect(),
            Err(_) => Vec::new(),
        }
    }

    pub fn stats(&self) -> ViewerStats {
        let c = &self.shared.counters;
        ViewerStats {
            clients: c.clients.load(Ordering::Relaxed),
            connections: c.connections.load(Ordering::Relaxed),
            bad_messages: c.bad_messages.load(Ordering::Relaxed),
            controls: c.controls.load(Ordering::Relaxed),
            frames_sent: c.frames_sent.load(Ordering::Relaxed),
        }
    }
}

impl Drop for Viewer {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

fn scene_text(scene: &Scene) -> Arc<str> {
    Arc::from(serde_json::to_string(&ServerMessage::Scene(scene.clone())).unwrap_or_default())
}

fn page(body: &'static str, content_type: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, content_type),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        body,
    )
        .into_response()
}

async fn latest_frame(State(shared): State<Arc<Shared>>) -> Response {
    let text = shared.frame.borrow().clone();
    if text.is_empty() {
        return (StatusCode::SERVICE_UNAVAILABLE, "no frame yet").into_response();
    }
    // The frame message as the websocket sends it (tagged `"type": "frame"`).
    (
        [(header::CONTENT_TYPE, "application/json")],
        text.to_string(),
    )
        .into_response()
}

async fn camera_png(State(shared): State<Arc<Shared>>) -> Response {
    let png = {
        let Ok(mut camera) = shared.camera.lock() else {
            return StatusCode::INTERNAL_SERVER_ERROR.into_response();
        };
        match camera.as_mut() {
            None => None,
            Some(image) => {
                if image.png.is_none() {
                    image.png = Some(Arc::new(top_view_png(
                        &image.frame,
                        &image.calibration,
                        image.extent,
                        CAMERA_WIDTH,
                    )));
                }
                image.png.clone().map(|png| (image.number, png))
            }
        }
    };
    match png {
        Some((number, png)) => (
            [
                (header::CONTENT_TYPE, "image/png".to_string()),
                (header::CACHE_CONTROL, "no-store".to_string()),
                (
                    header::HeaderName::from_static("x-camera-frame"),
                    number.to_string(),
                ),
            ],
            png.as_ref().clone(),
        )
            .into_response(),
        None => (StatusCode::NOT_FOUND, "no camera in this match").into_response(),
    }
}

async fn websocket(ws: WebSocketUpgrade, State(shared): State<Arc<Shared>>) -> Response {
    ws.max_message_size(MAX_CLIENT_MESSAGE)
        .max_frame_size(MAX_CLIENT_MESSAGE)
        .on_upgrade(move |socket| client(socket, shared))
}

/// Counts a client in while it is connected.
struct Connected(Arc<Shared>);

impl Drop for Connected {
    fn drop(&mut self) {
        self.0.counters.clients.fetch_sub(1, Ordering::Relaxed);
    }
}

async fn client(mut socket: WebSocket, shared: Arc<Shared>) {
    shared.counters.connections.fetch_add(1, Ordering::Relaxed);
    shared.counters.clients.fetch_add(1, Ordering::Relaxed);
    let _connected = Connected(shared.clone());
    let mut scene = shared.scene.subscribe();
    let mut frame = shared.frame.subscribe();
    // The scene first, then the newest frame, whatever came before.
    scene.mark_changed();
    frame.mark_changed();
    loop {
        let text = tokio::select! {
            biased;
            changed = scene.changed() => {
                if changed.is_err() { return; }
                scene.borrow_and_update().clone()
            }
            changed = frame.changed() => {
                if changed.is_err() { return; }
                let text = frame.borrow_and_update().clone();
                if text.is_empty() { continue; }
                shared.counters.frames_sent.fetch_add(1, Ordering::Relaxed);
                text
            }
            received = socket.recv() => {
                match received {
                    // Gone, cleanly or not: only this connection ends.
                    None | Some(Err(_)) | Some(Ok(Message::Close(_))) => return,
                    Some(Ok(Message::Text(text))) => shared.accept(text.as_str()),
                    Some(Ok(Message::Binary(_))) => {
                        shared.counters.bad_messages.fetch_add(1, Ordering::Relaxed);
                    }
                    // Pings are answered by the websocket layer.
                    Some(Ok(_)) => {}
                }
                continue;
            }
        };
        if socket
            .send(Message::Text(text.to_string().into()))
            .await
            .is_err()
        {
            return;
        }
    }
}

impl Shared {
    fn accept(&self, text: &str) {
        let Some(control) = Control::parse(text) else {
            self.counters.bad_messages.fetch_add(1, Ordering::Relaxed);
            return;
        };
        self.counters.controls.fetch_add(1, Ordering::Relaxed);
        if let Ok(mut queue) = self.controls.lock() {
            if queue.len() < MAX_PENDING_CONTROLS {
                queue.push_back(control);
            }
        }
    }
}
