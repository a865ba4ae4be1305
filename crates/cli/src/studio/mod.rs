//! `alankar studio`: a local web app over the same design model. The page (shipped inside
//! the binary) composes a design file from its controls; the server validates and builds
//! it with the library exactly as `alankar build` does, keeps the last solids in a cache
//! bounded by memory, and draws them with the library's renderer at whatever angle the
//! page asks.
//!
//! Every request is hostile until checked:
//! - [`guard`]: only the studio's own host and origin, JSON bodies, the safety headers;
//! - [`connections`]: a bounded number of connections, each with header and idle time
//!   limits, the longest idle closed to make room;
//! - here: bodies read within a size and a time limit; every parse, build, gallery and
//!   picture runs on a blocking thread in one of a few slots, held until that thread
//!   really ends, within a time limit after which (or once its client has gone) the build
//!   is asked to stop ([`pipeline::Cancel`]); the work a design may ask for is bounded as
//!   on the command line (`--max-motifs` …).
//!
//! No file a request names is read: sketches come with the request, or from the designs
//! folder the studio was started with (`--designs DIR`), confined to it
//! ([`design::SketchFiles`]). No file is written: downloads are response bodies.

mod connections;
mod examples;
mod guard;
mod handlers;

use handlers::{build, download, flat_svg, gallery, parse_toml, view};

use std::collections::{BTreeMap, HashMap, VecDeque};
use std::hash::{Hash, Hasher};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::body::Body;
use axum::extract::{Path, Query, Request, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;
use serde::Deserialize;
use serde_json::{json, Value};
use tokio::sync::Semaphore;

use alankar::{design, export, flat, pipeline, render, units};

/// The page, its script and its style.
const PAGE: &str = include_str!("page.html");
const SCRIPT: &str = include_str!("page.js");
const STYLE: &str = include_str!("page.css");
/// Request bodies larger than this are refused.
const MAX_BODY: usize = 256 * 1024;
/// How long a request's body may take to arrive.
const BODY_TIMEOUT: Duration = Duration::from_secs(10);
/// Sketches one request may bring.
const MAX_SKETCHES: usize = 16;
/// Parses, builds and galleries at once.
const BUILDS_AT_ONCE: usize = 2;
/// Pictures drawn at once.
const DRAWS_AT_ONCE: usize = 2;
/// A build's time limit, from its request's arrival (waiting for a slot included).
const BUILD_LIMIT: Duration = Duration::from_secs(60);
/// A gallery's time limit.
const GALLERY_LIMIT: Duration = Duration::from_secs(240);
/// A picture's time limit.
const DRAW_LIMIT: Duration = Duration::from_secs(20);
/// The largest picture side, pixels.
const MAX_VIEW_PX: f64 = 1024.0;
/// The memory the kept solids may take, bytes.
const CACHE_BYTES: usize = 512 << 20;
/// The chordal tolerance while editing, mm (downloads use the design's own).
const PREVIEW_MM: f64 = pipeline::PREVIEW_TOLERANCE_MM;
/// The name a studio design goes by in messages.
const FILE: &str = "design";

/// How the studio is started.
pub struct Config {
    /// The address to listen on.
    pub addr: SocketAddr,
    /// The work one design may ask for.
    pub limits: design::Limits,
    /// A folder whose sketches a design may name (`--designs`), if any.
    pub designs: Option<PathBuf>,
}

/// A built solid the page may draw: the metal and its stones.
struct Solid {
    built: Arc<pipeline::Built>,
    metal: &'static str,
    view: render::View,
}

impl Solid {
    fn bytes(&self) -> usize {
        let mesh = |m: &alankar::Mesh| m.vertices.len() * 24 + m.triangles.len() * 12;
        let stones: usize = self.built.stones.iter().map(|s| mesh(&s.mesh) + 128).sum();
        mesh(&self.built.mesh) + stones + 256
    }
}

#[derive(Default)]
struct Cache {
    solids: HashMap<u64, Arc<Solid>>,
    order: VecDeque<u64>,
    bytes: usize,
}

#[derive(Clone)]
struct App {
    cache: Arc<Mutex<Cache>>,
    builds: Arc<Semaphore>,
    draws: Arc<Semaphore>,
    limits: design::Limits,
    /// Where sketches come from besides the request: the designs folder, or nowhere.
    folder: Arc<design::SketchFiles>,
}

/// A 4xx or 5xx answer with a message.
pub(crate) struct Refusal(StatusCode, String);

impl IntoResponse for Refusal {
    fn into_response(self) -> Response {
        (self.0, axum::Json(json!({ "error": self.1 }))).into_response()
    }
}

fn bad(why: impl Into<String>) -> Refusal {
    Refusal(StatusCode::BAD_REQUEST, why.into())
}

fn unprocessable(why: impl Into<String>) -> Refusal {
    Refusal(StatusCode::UNPROCESSABLE_ENTITY, why.into())
}

fn unavailable(why: impl Into<String>) -> Refusal {
    Refusal(StatusCode::SERVICE_UNAVAILABLE, why.into())
}

fn failed(why: impl Into<String>) -> Refusal {
    Refusal(StatusCode::INTERNAL_SERVER_ERROR, why.into())
}

/// A build's failure as the page shows it.
fn build_refusal(e: pipeline::BuildError) -> Refusal {
    match e {
        pipeline::BuildError::Design(m) => unprocessable(m),
        pipeline::BuildError::Cancelled => unavailable("the build was stopped"),
        other => failed(format!("internal error: {other}")),
    }
}

/// Serves the studio as `config` says until interrupted.
pub fn serve(config: Config) -> anyhow::Result<()> {
    let folder = match &config.designs {
        Some(dir) => design::SketchFiles::within(dir)
            .map_err(|e| anyhow::anyhow!("--designs {}: {e}", dir.display()))?,
        None => design::SketchFiles::none(),
    };
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .max_blocking_threads(BUILDS_AT_ONCE + DRAWS_AT_ONCE + 2)
        .enable_all()
        .build()?;
    let served = runtime.block_on(async move {
        let app = App {
            cache: Arc::new(Mutex::new(Cache::default())),
            builds: Arc::new(Semaphore::new(BUILDS_AT_ONCE)),
            draws: Arc::new(Semaphore::new(DRAWS_AT_ONCE)),
            limits: config.limits,
            folder: Arc::new(folder),
        };
        let listener = tokio::net::TcpListener::bind(config.addr).await?;
        let hosts = Arc::new(guard::Hosts::of(listener.local_addr()?));
        let router = Router::new()
            .route("/", get(|| async { asset("text/html; charset=utf-8", PAGE) }))
            .route(
                "/studio.js",
                get(|| async { asset("text/javascript; charset=utf-8", SCRIPT) }),
            )
            .route(
                "/studio.css",
                get(|| async { asset("text/css; charset=utf-8", STYLE) }),
            )
            .route("/api/meta", get(meta))
            .route("/api/status", get(status))
            .route("/api/examples", get(list_examples))
            .route("/api/unit/{name}", get(unit_svg))
            .route("/api/build", post(build))
            .route("/api/parse", post(parse_toml))
            .route("/api/view/{key}", get(view))
            .route("/api/flat", post(flat_svg))
            .route("/api/download", post(download))
            .route("/api/gallery", post(gallery))
            .fallback(|| async { Refusal(StatusCode::NOT_FOUND, "no such page".into()) })
            .with_state(app)
            .layer(axum::middleware::from_fn_with_state(
                hosts.clone(),
                guard::guard,
            ));
        println!("alankar studio: {}  (Ctrl-C to stop)", hosts.url());
        if config.addr.ip().is_unspecified() {
            eprintln!(
                "warning: listening on every address: anyone who can reach this machine on port {} can use the studio",
                config.addr.port()
            );
        } else if !config.addr.ip().is_loopback() {
            eprintln!(
                "warning: listening on {}: other machines on that network can use the studio",
                config.addr.ip()
            );
        }
        connections::serve(listener, router, async {
            let _ = tokio::signal::ctrl_c().await;
        })
        .await;
        Ok::<_, anyhow::Error>(())
    });
    // Builds still running are asked to stop by their dropped requests; give them a
    // moment, not for ever.
    runtime.shutdown_timeout(Duration::from_secs(2));
    served
}

/// One of the page's own files, never cached (the binary's page is the page).
fn asset(mime: &'static str, body: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, mime),
            (header::CACHE_CONTROL, "no-store"),
        ],
        body,
    )
        .into_response()
}

async fn meta() -> Response {
    axum::Json(meta_json()).into_response()
}

fn meta_json() -> Value {
    let units: Vec<Value> = units::LIBRARY
        .iter()
        .map(|d| {
            let symmetry = units::profile(&units::UnitSpec::new(d.name, 10.0))
                .map(|p| p.symmetry.to_string())
                .unwrap_or_default();
            json!({ "name": d.name, "looks": d.looks, "symmetry": symmetry })
        })
        .collect();
    let metals: Vec<Value> = alankar::metal::METALS
        .iter()
        .map(|m| json!({ "key": m.key, "name": m.name }))
        .collect();
    // The size charts, each size with its inner diameter from the library's own tables.
    let chart = |sizes: Vec<String>, mm: &dyn Fn(&str) -> Option<f64>| -> Vec<Value> {
        sizes
            .into_iter()
            .filter_map(|s| mm(&s).map(|d| json!({ "size": s, "inner_mm": d })))
            .collect()
    };
    // Indian bangle sizes from a child's 1-8 to 3-0, each sixteenth of an inch.
    let bangle_sizes = chart(
        (24..=48)
            .map(|n| format!("{}-{}", n / 16, n % 16))
            .collect(),
        &alankar::piece::bangle_size_mm,
    );
    let ring = |sizes: Vec<String>| chart(sizes, &alankar::piece::ring_size_mm);
    let ring_charts = json!({
        "US": ring((6..=28).map(|h| format!("US {}", f64::from(h) / 2.0)).collect()),
        "UK": ring(
            ('F'..='Z')
                .flat_map(|c| [format!("UK {c}"), format!("UK {c}1/2")])
                .filter(|s| s != "UK Z1/2")
                .collect()
        ),
        "IN": ring((1..=36).map(|n| format!("IN {n}")).collect()),
        "ISO": ring((40..=76).map(|n| format!("ISO {n}")).collect()),
    });
    // The stones a pattern may set: each cut (whether flat, which settings hold it) and
    // each material.
    let cuts: Vec<Value> = alankar::stone::CUTS
        .iter()
        .map(|c| {
            let flat = c.style == alankar::stone::Style::Flat;
            json!({ "name": c.name, "title": c.title, "material": c.material, "flat": flat })
        })
        .collect();
    let materials: Vec<Value> = alankar::stone::MATERIALS
        .iter()
        .map(|m| json!({ "key": m.key, "name": m.name }))
        .collect();
    json!({
        "units": units,
        "metals": metals,
        "cuts": cuts,
        "materials": materials,
        "bangle_sizes": bangle_sizes,
        "ring_charts": ring_charts,
        "preview_mm": PREVIEW_MM,
        "limits": { "max_body_bytes": MAX_BODY, "max_sketches": MAX_SKETCHES },
    })
}

/// The bundled designs, each with the sketches it names.
async fn list_examples() -> Response {
    let list: Vec<Value> = examples::EXAMPLES
        .iter()
        .map(|(name, text)| {
            let sketches: serde_json::Map<String, Value> = examples::SKETCHES
                .iter()
                .filter(|(file, _)| text.contains(&format!("\"{file}\"")))
                .map(|(file, body)| (file.to_string(), Value::from(*body)))
                .collect();
            json!({ "name": name, "design": text, "sketches": sketches })
        })
        .collect();
    axum::Json(json!({ "examples": list })).into_response()
}

/// The slots in use, for the page and for tests that a build ended.
async fn status(State(app): State<App>) -> Response {
    let used = |s: &Semaphore, all: usize| all - s.available_permits();
    let (solids, bytes) = {
        let c = app.cache.lock().unwrap_or_else(|p| p.into_inner());
        (c.solids.len(), c.bytes)
    };
    axum::Json(json!({
        "builds": { "running": used(&app.builds, BUILDS_AT_ONCE), "slots": BUILDS_AT_ONCE },
        "draws": { "running": used(&app.draws, DRAWS_AT_ONCE), "slots": DRAWS_AT_ONCE },
        "cache": { "solids": solids, "bytes": bytes, "limit_bytes": CACHE_BYTES },
    }))
    .into_response()
}

/// A unit's drawing: `?tile` for the page's motif tiles (the shape alone, filled, as large
/// as its box), else the catalogue's labelled sheet with a scale.
async fn unit_svg(
    Path(name): Path<String>,
    Query(q): Query<HashMap<String, String>>,
) -> Result<Response, Refusal> {
    let def = units::lookup(&name).ok_or_else(|| {
        Refusal(
            StatusCode::NOT_FOUND,
            format!("no unit {:?}", name.chars().take(40).collect::<String>()),
        )
    })?;
    let p = units::profile(&units::UnitSpec::new(def.name, 10.0))
        .map_err(|e| unprocessable(e.to_string()))?;
    if q.contains_key("tile") {
        let (lo, hi) = p.bounds();
        let m = 0.06 * (hi - lo).max_element();
        let d = units::svg::path_data(&p, 0.0, 0.0, alankar::Tolerance::default());
        let doc = format!(
            r##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="{:.4} {:.4} {:.4} {:.4}"><path d="{d}" fill="#c9a13b" stroke="#6b4e12" stroke-width="{:.4}" fill-rule="evenodd"/></svg>"##,
            lo.x - m,
            -hi.y - m,
            hi.x - lo.x + 2.0 * m,
            hi.y - lo.y + 2.0 * m,
            0.2 * m
        );
        return Ok((
            [
                (header::CONTENT_TYPE, "image/svg+xml"),
                (header::CACHE_CONTROL, "max-age=3600"),
            ],
            doc,
        )
            .into_response());
    }
    let doc = units::svg::sheet(
        &[units::svg::Entry {
            profile: p,
            label: vec![def.name.to_string()],
        }],
        1,
        "",
    );
    Ok((
        [
            (header::CONTENT_TYPE, "image/svg+xml"),
            (header::CACHE_CONTROL, "max-age=3600"),
        ],
        doc,
    )
        .into_response())
}

/// What the page sends: the design's text, the sketch files that came with it (by the
/// name its `file` keys give), and what the endpoint needs besides.
#[derive(Deserialize)]
struct Ask {
    design: String,
    #[serde(default)]
    sketches: BTreeMap<String, String>,
    preview: Option<bool>,
    format: Option<String>,
    name: Option<String>,
    count: Option<u64>,
    seed: Option<u64>,
    az: Option<f64>,
    el: Option<f64>,
    /// A picture's scale, pixels per mm at [`MAX_VIEW_PX`], and its pan, mm.
    scale: Option<f64>,
    pan: Option<[f64; 2]>,
}

/// The cache key of a design with its sketches, built as a preview or not.
fn key_of(design: &str, sketches: &BTreeMap<String, String>, preview: bool) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    design.hash(&mut h);
    sketches.hash(&mut h);
    preview.hash(&mut h);
    h.finish()
}

/// The body of `request`, within [`MAX_BODY`] and [`BODY_TIMEOUT`], as an [`Ask`].
async fn ask(request: Request) -> Result<Ask, Refusal> {
    let body: Body = request.into_body();
    let bytes = match tokio::time::timeout(BODY_TIMEOUT, axum::body::to_bytes(body, MAX_BODY)).await
    {
        Err(_) => {
            return Err(Refusal(
                StatusCode::REQUEST_TIMEOUT,
                format!("the request's body took over {} s", BODY_TIMEOUT.as_secs()),
            ))
        }
        Ok(Err(_)) => {
            return Err(Refusal(
                StatusCode::PAYLOAD_TOO_LARGE,
                format!("a request's body may be at most {} KB", MAX_BODY / 1024),
            ))
        }
        Ok(Ok(b)) => b,
    };
    let ask: Ask = serde_json::from_slice(&bytes).map_err(|e| {
        bad(format!(
            "malformed request: {e} (the body is a JSON object with \"design\": the design file's text)"
        ))
    })?;
    if ask.sketches.len() > MAX_SKETCHES {
        return Err(bad(format!(
            "{} sketches sent: at most {MAX_SKETCHES} come with one design",
            ask.sketches.len()
        )));
    }
    Ok(ask)
}

/// Runs `job` on a blocking thread in one of `slots`, within `limit` from now. The slot is
/// held by the thread until it ends, whatever becomes of the request: a client that goes
/// away, or a limit that passes, asks the job to stop through its [`pipeline::Cancel`],
/// and the slot comes free only when it has.
async fn in_slot<T: Send + 'static>(
    slots: &Arc<Semaphore>,
    limit: Duration,
    what: &str,
    job: impl FnOnce(&pipeline::Cancel) -> Result<T, Refusal> + Send + 'static,
) -> Result<T, Refusal> {
    let cancel = pipeline::Cancel::new();
    // Dropped with the request's future (the client went away) or at the end: either way
    // a job still running is told to stop.
    struct StopOnDrop(pipeline::Cancel);
    impl Drop for StopOnDrop {
        fn drop(&mut self) {
            self.0.cancel();
        }
    }
    let _stop = StopOnDrop(cancel.clone());
    let run = async {
        let permit = slots
            .clone()
            .acquire_owned()
            .await
            .map_err(|_| unavailable("shutting down"))?;
        let c = cancel.clone();
        tokio::task::spawn_blocking(move || {
            let answer = job(&c);
            drop(permit);
            answer
        })
        .await
        .map_err(|_| failed(format!("internal error: the {what} failed")))?
    };
    match tokio::time::timeout(limit, run).await {
        Ok(answer) => answer,
        Err(_) => Err(unavailable(format!(
            "the {what} took longer than {} s; try fewer motifs or a coarser build.tolerance_mm",
            limit.as_secs()
        ))),
    }
}

impl App {
    /// The sketches `ask` may use: those it brought, then the designs folder.
    fn files(&self, ask: &Ask) -> design::SketchFiles {
        (*self.folder).clone().with_given(ask.sketches.clone())
    }

    /// Parses `ask`'s design within the studio's limits (on the calling thread: call it
    /// in a slot).
    fn parse(
        limits: design::Limits,
        files: &design::SketchFiles,
        text: &str,
    ) -> Result<design::Design, Refusal> {
        design::parse_with(text, FILE, limits, files).map_err(|e| unprocessable(e.to_string()))
    }

    /// Parses and builds `ask`'s design in a build slot.
    async fn build(
        &self,
        ask: &Ask,
        preview: bool,
    ) -> Result<(design::Design, pipeline::Built), Refusal> {
        let (limits, files, text) = (self.limits, self.files(ask), ask.design.clone());
        in_slot(&self.builds, BUILD_LIMIT, "build", move |cancel| {
            let mut d = App::parse(limits, &files, &text)?;
            if preview {
                d = pipeline::for_preview(d);
            }
            let b = pipeline::build_until(&d, cancel).map_err(build_refusal)?;
            Ok((d, b))
        })
        .await
    }

    /// Keeps `solid` under `key`, dropping the oldest while the cache holds more than
    /// [`CACHE_BYTES`].
    fn remember(&self, key: u64, solid: Solid) {
        let mut c = self.cache.lock().unwrap_or_else(|p| p.into_inner());
        let bytes = solid.bytes();
        if let Some(old) = c.solids.insert(key, Arc::new(solid)) {
            c.bytes -= old.bytes();
            c.order.retain(|k| *k != key);
        }
        c.order.push_back(key);
        c.bytes += bytes;
        while c.bytes > CACHE_BYTES && c.order.len() > 1 {
            if let Some(old) = c.order.pop_front() {
                if let Some(s) = c.solids.remove(&old) {
                    c.bytes -= s.bytes();
                }
            }
        }
    }

    fn kept(&self, key: u64) -> Option<Arc<Solid>> {
        self.cache
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .solids
            .get(&key)
            .cloned()
    }

    /// Draws `built`'s metal and stones as `options` say, in a drawing slot.
    async fn draw(
        &self,
        built: Arc<pipeline::Built>,
        options: render::Options,
    ) -> Result<Vec<u8>, Refusal> {
        in_slot(&self.draws, DRAW_LIMIT, "drawing", move |_| {
            built
                .picture(&options)
                .map_err(|e| e.to_string())
                .and_then(|p| p.png_quick())
                .map_err(|e| failed(format!("internal error: {e}")))
        })
        .await
    }
}
