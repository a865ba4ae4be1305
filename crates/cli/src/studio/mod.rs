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

/// A built solid the page may draw.
struct Solid {
    mesh: Arc<alankar::Mesh>,
    metal: &'static str,
    view: render::View,
}

impl Solid {
    fn bytes(&self) -> usize {
        self.mesh.vertices.len() * 24 + self.mesh.triangles.len() * 12 + 256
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
    json!({
        "units": units,
        "metals": metals,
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

    /// Draws `mesh` as `options` say, in a drawing slot.
    async fn draw(
        &self,
        mesh: Arc<alankar::Mesh>,
        options: render::Options,
    ) -> Result<Vec<u8>, Refusal> {
        in_slot(&self.draws, DRAW_LIMIT, "drawing", move |_| {
            render::render(&mesh, &options)
                .map_err(|e| e.to_string())
                .and_then(|p| p.png_quick())
                .map_err(|e| failed(format!("internal error: {e}")))
        })
        .await
    }
}

/// The design's text as JSON, for the page to set its controls from: TOML's tables,
/// arrays and values as they are written (nothing validated; a build says what is wrong).
async fn parse_toml(request: Request) -> Result<Response, Refusal> {
    let ask = ask(request).await?;
    // Keys come sorted; the page writes them back in the order a design file has them.
    let model: Value = toml::from_str(&ask.design)
        .map_err(|e: toml::de::Error| unprocessable(format!("{FILE}: {e}")))?;
    Ok(axum::Json(json!({ "model": model })).into_response())
}

async fn build(State(app): State<App>, request: Request) -> Result<Response, Refusal> {
    let t = Instant::now();
    let ask = ask(request).await?;
    let preview = ask.preview.unwrap_or(true);
    let key = key_of(&ask.design, &ask.sketches, preview);
    let (d, b) = app.build(&ask, preview).await?;
    let view = crate::piece_view(&d);
    let r = &b.report;
    let answer = json!({
        "key": format!("{key:016x}"),
        "report": r,
        "view": { "az": view.azimuth_deg, "el": view.elevation_deg },
        "preview_mm": d.tolerance.mm(),
        "ms": t.elapsed().as_secs_f64() * 1e3,
    });
    app.remember(
        key,
        Solid {
            mesh: Arc::new(b.mesh),
            metal: r.metal,
            view,
        },
    );
    Ok(axum::Json(answer).into_response())
}

fn number(
    q: &HashMap<String, String>,
    key: &str,
    default: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, Refusal> {
    match q.get(key) {
        None => Ok(default),
        Some(s) => s
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite() && (lo..=hi).contains(x))
            .ok_or_else(|| {
                bad(format!(
                    "{key} = {:?}: a number from {lo} to {hi}",
                    s.chars().take(20).collect::<String>()
                ))
            }),
    }
}

/// An angle the page sent, in range, or the piece's own.
fn angle(given: Option<f64>, lo: f64, hi: f64, what: &str) -> Result<Option<f64>, Refusal> {
    match given {
        Some(a) if !(a.is_finite() && (lo..=hi).contains(&a)) => {
            Err(bad(format!("{what} = {a}: a number from {lo} to {hi}")))
        }
        other => Ok(other),
    }
}

async fn view(
    State(app): State<App>,
    Path(key): Path<String>,
    Query(q): Query<HashMap<String, String>>,
) -> Result<Response, Refusal> {
    let key = key.trim_end_matches(".png");
    let k = u64::from_str_radix(key, 16).map_err(|_| bad("no such solid"))?;
    let size = number(&q, "size", 512.0, 64.0, MAX_VIEW_PX)? as u32;
    let az = q
        .get("az")
        .map(|_| number(&q, "az", 0.0, -3600.0, 3600.0))
        .transpose()?;
    let el = q
        .get("el")
        .map(|_| number(&q, "el", 0.0, -90.0, 90.0))
        .transpose()?;
    if let Some(m) = q.get("metal") {
        if alankar::metal::metal(m).is_none() {
            return Err(bad(format!(
                "metal {:?}: allowed: {}",
                m.chars().take(20).collect::<String>(),
                alankar::metal::known_keys()
            )));
        }
    }
    let solid = app.kept(k).ok_or_else(|| {
        Refusal(
            StatusCode::NOT_FOUND,
            "that solid is no longer kept; build it again".into(),
        )
    })?;
    let metal = q
        .get("metal")
        .cloned()
        .unwrap_or_else(|| solid.metal.to_string());
    let framing = match q.get("scale") {
        None => render::Framing::Fit,
        Some(_) => render::Framing::Scale {
            px_per_mm: number(&q, "scale", 1.0, 0.01, 2000.0)?,
            pan_mm: [
                number(&q, "pan_x", 0.0, -1000.0, 1000.0)?,
                number(&q, "pan_y", 0.0, -1000.0, 1000.0)?,
            ],
        },
    };
    let options = render::Options {
        view: render::View {
            azimuth_deg: az.unwrap_or(solid.view.azimuth_deg),
            elevation_deg: el.unwrap_or(solid.view.elevation_deg),
        },
        finish: render::Finish::of_metal(&metal),
        framing,
        ..render::Options::square(size)
    };
    let png = app.draw(solid.mesh.clone(), options).await?;
    Ok((
        [
            (header::CONTENT_TYPE, "image/png"),
            (header::CACHE_CONTROL, "no-store"),
        ],
        png,
    )
        .into_response())
}

async fn flat_svg(State(app): State<App>, request: Request) -> Result<Response, Refusal> {
    let ask = ask(request).await?;
    let (limits, files, text) = (app.limits, app.files(&ask), ask.design);
    let svg = in_slot(&app.builds, BUILD_LIMIT, "flat drawing", move |_| {
        let d = App::parse(limits, &files, &text)?;
        let drawing = flat::Flat::of(&d).map_err(unprocessable)?;
        Ok(drawing.svg())
    })
    .await?;
    Ok(([(header::CONTENT_TYPE, "image/svg+xml")], svg).into_response())
}

/// The download's file name: the name the page gave, in safe characters.
fn file_stem(name: Option<&str>) -> String {
    let name: String = name
        .unwrap_or("design")
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
        .take(64)
        .collect();
    if name.is_empty() {
        "design".to_string()
    } else {
        name
    }
}

async fn download(State(app): State<App>, request: Request) -> Result<Response, Refusal> {
    let ask = ask(request).await?;
    let name = file_stem(ask.name.as_deref());
    let format = ask.format.clone().unwrap_or_else(|| "stl".into());
    if format == "toml" {
        let (limits, files, text) = (app.limits, app.files(&ask), ask.design.clone());
        in_slot(&app.builds, BUILD_LIMIT, "check", move |_| {
            App::parse(limits, &files, &text).map(|_| ())
        })
        .await?;
        return Ok(attachment(
            &format!("{name}.toml"),
            "application/toml",
            ask.design.into_bytes(),
        ));
    }
    let (mime, ext, kind) = match format.as_str() {
        "stl" => ("model/stl", "stl", Some(export::Format::Stl)),
        "3mf" => ("model/3mf", "3mf", Some(export::Format::ThreeMf)),
        "obj" => ("model/obj", "obj", Some(export::Format::Obj)),
        "png" => ("image/png", "png", None),
        other => {
            return Err(bad(format!(
                "format {:?}: allowed: \"stl\", \"3mf\", \"obj\", \"png\", \"toml\"",
                other.chars().take(20).collect::<String>()
            )))
        }
    };
    let az = angle(ask.az, -3600.0, 3600.0, "az")?;
    let el = angle(ask.el, -90.0, 90.0, "el")?;
    let framing = match (ask.scale, ask.pan) {
        (None, _) => render::Framing::Fit,
        (Some(px_per_mm), pan) => {
            let pan_mm = pan.unwrap_or([0.0, 0.0]);
            let fine = px_per_mm.is_finite()
                && (0.01..=2000.0).contains(&px_per_mm)
                && pan_mm.iter().all(|p| p.is_finite() && p.abs() <= 1000.0);
            if !fine {
                return Err(bad(
                    "scale: a number from 0.01 to 2000 pixels per mm; pan: two numbers from -1000 to 1000 mm",
                ));
            }
            render::Framing::Scale { px_per_mm, pan_mm }
        }
    };
    let (d, b) = app.build(&ask, false).await?;
    let file = format!("{name}.{ext}");
    let r = &b.report;
    let bytes = match kind {
        None => {
            let own = crate::piece_view(&d);
            let options = render::Options {
                view: render::View {
                    azimuth_deg: az.unwrap_or(own.azimuth_deg),
                    elevation_deg: el.unwrap_or(own.elevation_deg),
                },
                finish: render::Finish::of_metal(r.metal),
                framing,
                ..render::Options::square(MAX_VIEW_PX as u32)
            };
            app.draw(Arc::new(b.mesh), options).await?
        }
        Some(format) => {
            let meta = export::Meta::new(
                &name,
                r.metal,
                &format!("{} of {:.2} g in {}", r.piece, r.weight_g, r.metal),
            )
            .seen_from(crate::piece_view(&d));
            // Laid out (a 3MF's thumbnail drawn) on a drawing slot, not the server's thread.
            let (file, checks, mesh) = (file.clone(), r.checks.clone(), b.mesh);
            in_slot(&app.draws, DRAW_LIMIT, "export", move |_| {
                export::solid_bytes(&file, format, &mesh, &checks, &meta)
                    .map_err(|e| failed(format!("internal error: {e}")))
            })
            .await?
        }
    };
    Ok(attachment(&file, mime, bytes))
}

fn attachment(file: &str, mime: &str, bytes: Vec<u8>) -> Response {
    (
        [
            (header::CONTENT_TYPE, mime.to_string()),
            (
                header::CONTENT_DISPOSITION,
                format!("attachment; filename=\"{file}\""),
            ),
        ],
        bytes,
    )
        .into_response()
}

async fn gallery(State(app): State<App>, request: Request) -> Result<Response, Refusal> {
    let ask = ask(request).await?;
    let count = ask.count.unwrap_or(6);
    if !(1..=12).contains(&count) {
        return Err(bad(format!("count {count}: allowed 1 to 12 in the studio")));
    }
    let seed = ask.seed.unwrap_or(1);
    let (limits, files, text) = (app.limits, app.files(&ask), ask.design.clone());
    // Variations at the design's own tolerance: each is a file the page may download.
    let found = in_slot(&app.builds, GALLERY_LIMIT, "gallery", move |cancel| {
        let within = alankar::gallery::Within {
            files: &files,
            limits,
            cancel,
        };
        alankar::gallery::variations_within(&text, FILE, count as usize, seed, &|| {}, &within)
            .map_err(|e| match e {
                alankar::gallery::GalleryError::Cancelled => unavailable("the gallery was stopped"),
                other => unprocessable(other.to_string()),
            })
    })
    .await?;
    let mut list = Vec::new();
    for var in found {
        let key = key_of(&var.text, &ask.sketches, false);
        list.push(json!({
            "index": var.index,
            "changes": var.changes,
            "design": var.text,
            "key": format!("{key:016x}"),
            "weight_g": var.built.report.weight_g,
            "metal": var.built.report.metal,
        }));
        let view = crate::piece_view(&var.design);
        app.remember(
            key,
            Solid {
                mesh: Arc::new(var.built.mesh),
                metal: var.built.report.metal,
                view,
            },
        );
    }
    Ok(axum::Json(json!({ "variations": list })).into_response())
}
