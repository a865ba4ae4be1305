//! The studio's handlers that build, draw and hand out a design: each reads a bounded
//! request ([`super::ask`]), runs its work in a bounded slot, and answers.

use super::*;

/// The design's text as JSON, for the page to set its controls from: TOML's tables,
/// arrays and values as they are written (nothing validated; a build says what is wrong).
pub(super) async fn parse_toml(request: Request) -> Result<Response, Refusal> {
    let ask = ask(request).await?;
    // Keys come sorted; the page writes them back in the order a design file has them.
    let model: Value = toml::from_str(&ask.design)
        .map_err(|e: toml::de::Error| unprocessable(format!("{FILE}: {e}")))?;
    Ok(axum::Json(json!({ "model": model })).into_response())
}

pub(super) async fn build(State(app): State<App>, request: Request) -> Result<Response, Refusal> {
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
            metal: r.metal,
            view,
            built: Arc::new(b),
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

pub(super) async fn view(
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
    let png = app.draw(solid.built.clone(), options).await?;
    Ok((
        [
            (header::CONTENT_TYPE, "image/png"),
            (header::CACHE_CONTROL, "no-store"),
        ],
        png,
    )
        .into_response())
}

pub(super) async fn flat_svg(
    State(app): State<App>,
    request: Request,
) -> Result<Response, Refusal> {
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

pub(super) async fn download(
    State(app): State<App>,
    request: Request,
) -> Result<Response, Refusal> {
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
            app.draw(Arc::new(b), options).await?
        }
        Some(format) => {
            let meta = export::Meta::new(
                &name,
                r.metal,
                &format!("{} of {:.2} g in {}", r.piece, r.weight_g, r.metal),
            )
            .seen_from(crate::piece_view(&d));
            // Laid out (a 3MF's thumbnail drawn) on a drawing slot, not the server's thread;
            // a piece's stones beside its metal in a 3MF or an OBJ, as `alankar build`
            // writes them.
            let (file, checks) = (file.clone(), r.checks.clone());
            in_slot(&app.draws, DRAW_LIMIT, "export", move |_| {
                let beside = crate::commands::build::stones_beside(&b);
                export::piece_bytes(&file, format, &b.mesh, &checks, &meta, &beside)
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

pub(super) async fn gallery(State(app): State<App>, request: Request) -> Result<Response, Refusal> {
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
                metal: var.built.report.metal,
                view,
                built: Arc::new(var.built),
            },
        );
    }
    Ok(axum::Json(json!({ "variations": list })).into_response())
}
