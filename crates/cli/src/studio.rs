//! `alankar studio`: a local web app over the same design model. The page (shipped inside
//! the binary) composes a design file from its controls; the server validates and builds
//! it with the library exactly as `alankar build` does, keeps the last solids in a small
//! cache, and draws them with the library's renderer at whatever angle the page asks.
//!
//! Every request is validated like the command line's input: bodies are limited in size,
//! JSON and design errors are answered 4xx with the message, builds run on blocking
//! threads a few at a time with a time limit, and no file is written: downloads are
//! response bodies.

use std::collections::{HashMap, VecDeque};
use std::hash::{Hash, Hasher};
use std::net::SocketAddr;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::body::Bytes;
use axum::extract::{DefaultBodyLimit, Path, Query, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;
use serde_json::{json, Value};

use alankar::{design, export, flat, pipeline, render, units};

/// The page.
const PAGE: &str = include_str!("studio.html");
/// Request bodies larger than this are refused.
const MAX_BODY: usize = 256 * 1024;
/// Builds at once.
const BUILDS_AT_ONCE: usize = 2;
/// A build's time limit.
const BUILD_LIMIT: Duration = Duration::from_secs(60);
/// Solids kept for drawing.
const CACHE: usize = 32;
/// The chordal tolerance while editing, mm (downloads use the design's own).
const PREVIEW_MM: f64 = pipeline::PREVIEW_TOLERANCE_MM;

/// A built solid the page may draw.
struct Solid {
    mesh: alankar::solid::Mesh,
    metal: &'static str,
    view: render::View,
}

#[derive(Default)]
struct Cache {
    solids: HashMap<u64, Arc<Solid>>,
    order: VecDeque<u64>,
}

#[derive(Clone)]
struct App {
    cache: Arc<Mutex<Cache>>,
    builds: Arc<tokio::sync::Semaphore>,
}

impl App {
    /// One of the few build slots, waited for; refused once the server is shutting down.
    async fn build_slot(&self) -> Result<tokio::sync::SemaphorePermit<'_>, Refusal> {
        self.builds
            .acquire()
            .await
            .map_err(|_| Refusal(StatusCode::SERVICE_UNAVAILABLE, "shutting down".into()))
    }
}

/// A 4xx or 5xx answer with a message.
struct Refusal(StatusCode, String);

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

/// Serves the studio on `addr` until interrupted.
pub fn serve(addr: SocketAddr) -> anyhow::Result<()> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    runtime.block_on(async move {
        let app = App {
            cache: Arc::new(Mutex::new(Cache::default())),
            builds: Arc::new(tokio::sync::Semaphore::new(BUILDS_AT_ONCE)),
        };
        let router = Router::new()
            .route("/", get(page))
            .route("/api/meta", get(meta))
            .route("/api/unit/{name}", get(unit_svg))
            .route("/api/build", post(build))
            .route("/api/view/{key}", get(view))
            .route("/api/flat", post(flat_svg))
            .route("/api/download", post(download))
            .route("/api/gallery", post(gallery))
            .fallback(|| async { Refusal(StatusCode::NOT_FOUND, "no such page".into()) })
            .layer(DefaultBodyLimit::max(MAX_BODY))
            .with_state(app);
        let listener = tokio::net::TcpListener::bind(addr).await?;
        let bound = listener.local_addr()?;
        println!("alankar studio: http://{bound}/  (Ctrl-C to stop)");
        axum::serve(listener, router)
            .with_graceful_shutdown(async {
                let _ = tokio::signal::ctrl_c().await;
            })
            .await?;
        Ok(())
    })
}

async fn page() -> Response {
    (
        [
            (header::CONTENT_TYPE, "text/html; charset=utf-8"),
            (header::CACHE_CONTROL, "no-store"),
        ],
        PAGE,
    )
        .into_response()
}

async fn meta() -> Response {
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
    let bangle_sizes = chart(
        (2..=14)
            .step_by(2)
            .map(|s| format!("2-{s}"))
            .chain(["3-0".to_string()])
            .collect(),
        &alankar::piece::bangle_size_mm,
    );
    let ring_sizes = chart(
        (3..=13).map(|s| format!("US {s}")).collect(),
        &alankar::piece::ring_size_mm,
    );
    axum::Json(json!({
        "units": units,
        "metals": metals,
        "bangle_sizes": bangle_sizes,
        "ring_sizes": ring_sizes,
        "preview_mm": PREVIEW_MM,
    }))
    .into_response()
}

async fn unit_svg(Path(name): Path<String>) -> Result<Response, Refusal> {
    let def = units::lookup(&name)
        .ok_or_else(|| Refusal(StatusCode::NOT_FOUND, format!("no unit {name:?}")))?;
    let p = units::profile(&units::UnitSpec::new(def.name, 10.0))
        .map_err(|e| unprocessable(e.to_string()))?;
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

/// The design text of a JSON body `{ "design": "…", … }`, and the body.
fn body_design(body: &Bytes) -> Result<(String, Value), Refusal> {
    let v: Value = serde_json::from_slice(body).map_err(|e| bad(format!("malformed JSON: {e}")))?;
    let text = v
        .get("design")
        .and_then(Value::as_str)
        .ok_or_else(|| {
            bad("the body must be a JSON object with \"design\": the design file's text")
        })?
        .to_string();
    Ok((text, v))
}

fn key_of(text: &str, preview: bool) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    text.hash(&mut h);
    preview.hash(&mut h);
    h.finish()
}

/// Parses and builds `text` on a blocking thread, a few at a time, within the limit.
async fn build_design(
    app: &App,
    text: String,
    preview: bool,
) -> Result<(design::Design, pipeline::Built), Refusal> {
    let _permit = app.build_slot().await?;
    let job = tokio::task::spawn_blocking(move || {
        let mut d =
            design::parse(&text, "studio.toml").map_err(|e| unprocessable(e.to_string()))?;
        if preview {
            d = pipeline::for_preview(d);
        }
        let b = pipeline::build(&d).map_err(|e| unprocessable(e.to_string()))?;
        Ok::<_, Refusal>((d, b))
    });
    match tokio::time::timeout(BUILD_LIMIT, job).await {
        Ok(Ok(r)) => r,
        Ok(Err(_)) => Err(Refusal(
            StatusCode::INTERNAL_SERVER_ERROR,
            "the build failed".into(),
        )),
        Err(_) => Err(Refusal(
            StatusCode::SERVICE_UNAVAILABLE,
            format!("the build took longer than {} s", BUILD_LIMIT.as_secs()),
        )),
    }
}

fn remember(app: &App, key: u64, solid: Solid) {
    let mut c = app.cache.lock().unwrap_or_else(|p| p.into_inner());
    if c.solids.insert(key, Arc::new(solid)).is_none() {
        c.order.push_back(key);
    }
    while c.order.len() > CACHE {
        if let Some(old) = c.order.pop_front() {
            c.solids.remove(&old);
        }
    }
}

async fn build(State(app): State<App>, body: Bytes) -> Result<Response, Refusal> {
    let t = Instant::now();
    let (text, v) = body_design(&body)?;
    let preview = v.get("preview").and_then(Value::as_bool).unwrap_or(true);
    let key = key_of(&text, preview);
    let (d, b) = build_design(&app, text, preview).await?;
    let view = crate::piece_view(&d);
    let r = &b.report;
    let answer = json!({
        "key": format!("{key:016x}"),
        "report": r,
        "view": { "az": view.azimuth_deg, "el": view.elevation_deg },
        "preview_mm": d.tolerance.mm(),
        "ms": t.elapsed().as_secs_f64() * 1e3,
    });
    remember(
        &app,
        key,
        Solid {
            mesh: b.mesh,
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
            .ok_or_else(|| bad(format!("{key} = {s:?}: a number from {lo} to {hi}"))),
    }
}

async fn view(
    State(app): State<App>,
    Path(key): Path<String>,
    Query(q): Query<HashMap<String, String>>,
) -> Result<Response, Refusal> {
    let key = key.trim_end_matches(".png");
    let k = u64::from_str_radix(key, 16).map_err(|_| bad(format!("no solid {key:?}")))?;
    let size = number(&q, "size", 512.0, 64.0, 1024.0)? as u32;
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
                "metal {m:?}: allowed: {}",
                alankar::metal::known_keys()
            )));
        }
    }
    let solid = app
        .cache
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .solids
        .get(&k)
        .cloned()
        .ok_or_else(|| {
            Refusal(
                StatusCode::NOT_FOUND,
                "that solid is no longer kept; build it again".into(),
            )
        })?;
    let az = az.unwrap_or(solid.view.azimuth_deg);
    let el = el.unwrap_or(solid.view.elevation_deg);
    let metal = q
        .get("metal")
        .cloned()
        .unwrap_or_else(|| solid.metal.to_string());
    let png = tokio::task::spawn_blocking(move || {
        let o = render::Options {
            view: render::View {
                azimuth_deg: az,
                elevation_deg: el,
            },
            finish: render::Finish::of_metal(&metal),
            ..render::Options::square(size)
        };
        render::render(&solid.mesh, &o)
            .map_err(|e| e.to_string())?
            .png()
    })
    .await
    .map_err(|_| Refusal(StatusCode::INTERNAL_SERVER_ERROR, "drawing failed".into()))?
    .map_err(|e| Refusal(StatusCode::INTERNAL_SERVER_ERROR, e))?;
    Ok((
        [
            (header::CONTENT_TYPE, "image/png"),
            (header::CACHE_CONTROL, "no-store"),
        ],
        png,
    )
        .into_response())
}

async fn flat_svg(body: Bytes) -> Result<Response, Refusal> {
    let (text, _) = body_design(&body)?;
    let svg = tokio::task::spawn_blocking(move || {
        let d = design::parse(&text, "studio.toml").map_err(|e| unprocessable(e.to_string()))?;
        let drawing = flat::Flat::of(&d).map_err(unprocessable)?;
        Ok::<_, Refusal>(drawing.svg())
    })
    .await
    .map_err(|_| Refusal(StatusCode::INTERNAL_SERVER_ERROR, "drawing failed".into()))??;
    Ok(([(header::CONTENT_TYPE, "image/svg+xml")], svg).into_response())
}

async fn download(State(app): State<App>, body: Bytes) -> Result<Response, Refusal> {
    let (text, v) = body_design(&body)?;
    let format = v
        .get("format")
        .and_then(Value::as_str)
        .unwrap_or("stl")
        .to_string();
    let name: String = v
        .get("name")
        .and_then(Value::as_str)
        .unwrap_or("design")
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
        .take(64)
        .collect();
    let name = if name.is_empty() {
        "design".to_string()
    } else {
        name
    };
    if format == "toml" {
        design::parse(&text, "studio.toml").map_err(|e| unprocessable(e.to_string()))?;
        return Ok(attachment(
            &format!("{name}.toml"),
            "application/toml",
            text.into_bytes(),
        ));
    }
    let (mime, ext) = match format.as_str() {
        "stl" => ("model/stl", "stl"),
        "3mf" => ("model/3mf", "3mf"),
        "obj" => ("model/obj", "obj"),
        "png" => ("image/png", "png"),
        other => {
            return Err(bad(format!(
                "format {other:?}: allowed: \"stl\", \"3mf\", \"obj\", \"png\", \"toml\""
            )))
        }
    };
    let (d, b) = build_design(&app, text, false).await?;
    let file = format!("{name}.{ext}");
    let bytes = tokio::task::spawn_blocking(move || -> Result<Vec<u8>, String> {
        let r = &b.report;
        if ext == "png" {
            let o = render::Options {
                view: crate::piece_view(&d),
                finish: render::Finish::of_metal(r.metal),
                ..render::Options::square(1024)
            };
            return render::render(&b.mesh, &o)
                .map_err(|e| e.to_string())?
                .png();
        }
        let meta = export::Meta::new(
            &name,
            r.metal,
            &format!("{} of {:.2} g in {}", r.piece, r.weight_g, r.metal),
        );
        let format = match ext {
            "3mf" => export::Format::ThreeMf,
            "obj" => export::Format::Obj,
            _ => export::Format::Stl,
        };
        export::solid_bytes(&format!("{name}.{ext}"), format, &b.mesh, &r.checks, &meta)
            .map_err(|e| e.to_string())
    })
    .await
    .map_err(|_| Refusal(StatusCode::INTERNAL_SERVER_ERROR, "export failed".into()))?
    .map_err(|e| Refusal(StatusCode::INTERNAL_SERVER_ERROR, e))?;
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

async fn gallery(State(app): State<App>, body: Bytes) -> Result<Response, Refusal> {
    let (text, v) = body_design(&body)?;
    let count = v.get("count").and_then(Value::as_u64).unwrap_or(6);
    if !(1..=12).contains(&count) {
        return Err(bad(format!("count {count}: allowed 1 to 12 in the studio")));
    }
    let seed = v.get("seed").and_then(Value::as_u64).unwrap_or(1);
    let _permit = app.build_slot().await?;
    // Variations at the design's own tolerance: each is a file the page may download.
    let job = tokio::task::spawn_blocking(move || {
        alankar::gallery::variations(&text, "studio.toml", count as usize, seed, &|| {})
            .map_err(|e| unprocessable(e.to_string()))
    });
    let found = match tokio::time::timeout(4 * BUILD_LIMIT, job).await {
        Ok(Ok(r)) => r?,
        _ => {
            return Err(Refusal(
                StatusCode::SERVICE_UNAVAILABLE,
                "the gallery took too long".into(),
            ))
        }
    };
    let mut list = Vec::new();
    for var in found {
        let key = key_of(&var.text, false);
        list.push(json!({
            "index": var.index,
            "changes": var.changes,
            "design": var.text,
            "key": format!("{key:016x}"),
            "weight_g": var.built.report.weight_g,
            "metal": var.built.report.metal,
        }));
        let view = crate::piece_view(&var.design);
        remember(
            &app,
            key,
            Solid {
                mesh: var.built.mesh,
                metal: var.built.report.metal,
                view,
            },
        );
    }
    Ok(axum::Json(json!({ "variations": list })).into_response())
}
