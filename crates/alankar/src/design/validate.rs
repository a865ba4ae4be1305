//! A parsed design file validated into a [`Design`]: its sketches read and parsed, its
//! piece, its metal and build settings, and each pattern (its operation, its element and
//! layout), the work it asks for estimated and held within the limits as it goes.

use super::estimate::{item_triangles_estimate, memory_mb};
use super::{
    patterns, pieces, Check, Design, DesignError, DesignFile, Estimate, Limits, Operation,
    SketchFiles,
};
use crate::geom::Tolerance;
use crate::metal;
use crate::piece::Piece;
use crate::surface::Surface;

/// Validates a parsed design file within `limits`, its sketches taken from `files`.
pub(crate) fn validate_with(
    raw: &DesignFile,
    file: &str,
    limits: Limits,
    files: &SketchFiles,
) -> Result<Design, DesignError> {
    let mut c = Check {
        file,
        limits,
        sketches: Default::default(),
    };
    for (i, r) in raw.sketch.iter().enumerate() {
        let key = format!("sketch[{i}]");
        if crate::units::lookup(&r.name).is_some() {
            return Err(c.bad(
                &format!("{key}.name"),
                format!("{:?}", r.name),
                "is a library unit's name; give the sketch a name of its own",
            ));
        }
        let read = files
            .read(&r.file)
            .map_err(|why| c.bad(&format!("{key}.file"), format!("{:?}", r.file), &why))?;
        let sketch = crate::sketch::Sketch::parse(&read.text, &read.shown).map_err(|e| {
            c.bad(
                &format!("{key}.file"),
                format!("{:?}", r.file),
                &e.to_string(),
            )
        })?;
        if c.sketches.insert(r.name.clone(), sketch).is_some() {
            return Err(c.bad(
                &format!("{key}.name"),
                format!("{:?}", r.name),
                "each sketch needs its own name",
            ));
        }
    }
    let c = c;
    let p = &raw.piece;
    if matches!(p.kind.as_str(), "plate" | "necklace-segment") {
        return validate_rest(&c, raw, pieces::plate(&c, p)?);
    }
    if matches!(p.kind.as_str(), "pendant" | "tikka") {
        return validate_rest(&c, raw, pieces::pendant(&c, p)?);
    }
    if matches!(p.kind.as_str(), "earring" | "jhumka" | "revolved") {
        return validate_rest(&c, raw, pieces::earring(&c, p)?);
    }
    if p.kind == "nurbs" {
        return validate_rest(&c, raw, pieces::patch(&c, p)?);
    }
    validate_rest(&c, raw, pieces::band(&c, p)?)
}

/// Validates everything after `[piece]`: metal, build settings, sketches' use, clusters
/// and patterns.
fn validate_rest(c: &Check, raw: &DesignFile, piece: Piece) -> Result<Design, DesignError> {
    let p = &raw.piece;
    // Engraving may go no deeper than the wall less 0.1 mm.
    let thickness = piece.wall_mm();
    let metal = match &p.metal {
        None => metal::metal("22k").ok_or_else(|| c.bad("piece.metal", "22k", "internal"))?,
        Some(m) => metal::metal(m).ok_or_else(|| {
            c.bad(
                "piece.metal",
                format!("{m:?}"),
                &format!("known metals: {}", metal::known_keys()),
            )
        })?,
    };
    let tolerance = match raw.build.tolerance_mm {
        None => Tolerance::default(),
        Some(t) => Tolerance::new(t).ok_or_else(|| {
            c.bad(
                "build.tolerance_mm",
                t,
                &format!(
                    "must be a number from {} to {} mm",
                    Tolerance::MIN_MM,
                    Tolerance::MAX_MM
                ),
            )
        })?,
    };
    let mut patterns = Vec::new();
    let mut features = 0usize;
    let mut triangles = piece.base_mesh_triangles(tolerance);
    c.within_work("build.tolerance_mm", &tolerance.mm().to_string(), triangles)?;
    let (process, shrinkage) = making(c, &raw.build, &metal)?;
    let clusters = super::clusters::clusters(c, &raw.cluster, process.min_wall_mm, tolerance)?;
    let curvature = piece.surface().min_curvature_radius();
    let mut openworks = Vec::new();
    for (i, pf) in raw.pattern.iter().enumerate() {
        let operation = operation(c, i, pf, thickness)?;
        let mut pattern = patterns::pattern(c, i, pf, &clusters, operation, &piece, tolerance)?;
        if let crate::cluster::Item::Element(crate::element::Element::Stone(s)) = &mut pattern.item
        {
            super::stones::cast_wall(s, pf.setting.as_ref(), process.min_wall_mm);
        }
        for s in pattern.item.stones() {
            super::stones::enamel_room(c, &s, &piece)?;
        }
        standing(&mut pattern);
        let n = pattern.count();
        features = features.saturating_add(n);
        if features > c.limits.motifs {
            return Err(c.bad(
                &format!("pattern[{i}]"),
                format!("{} × {} copies = {n} motifs", pattern.what, pattern.copies),
                &format!(
                    "the design would place {features} motifs in all; the limit is {} (raise it with --max-motifs)",
                    c.limits.motifs
                ),
            ));
        }
        let per_copy = item_triangles_estimate(&pattern.item, tolerance, curvature);
        triangles = triangles.saturating_add(pattern.copies.saturating_mul(per_copy));
        c.within_work(
            &format!("pattern[{i}]"),
            &format!("{} × {} copies = {n} motifs", pattern.what, pattern.copies),
            triangles,
        )?;
        if pf.cluster.is_some() && pf.operation.is_none() {
            laid_on_cluster(c, i, &mut pattern)?;
        }
        let openwork = super::wires::openwork(c, i, pf, &pattern)?;
        patterns.push(pattern);
        openworks.extend(openwork);
    }
    // Each wire's openwork after the patterns as written, so their numbers stay the
    // user's.
    patterns.extend(openworks);
    let min_gap_mm = match raw.build.min_gap_mm {
        None => crate::stone::MIN_GAP_MM,
        Some(v) => c.in_range("build.min_gap_mm", v, 0.0, 5.0)?,
    };
    Ok(Design {
        process,
        shrinkage,
        min_gap_mm,
        piece,
        metal,
        patterns,
        clusters_defined: raw.cluster.len(),
        tolerance,
        estimate: Estimate {
            motifs: features,
            triangles,
            memory_mb: memory_mb(triangles),
        },
    })
}

/// How high an element that is not an outline stands on the face, mm: a bead or a
/// wire its top; a setting to its collar's top, a sunk stone to its table's. `None` for
/// an outline, whose pattern's operation says.
fn stands_mm(e: &crate::element::Element) -> Option<f64> {
    use crate::element::Element;
    Some(match e {
        Element::Relief(_) => return None,
        Element::Bead(b) => b.height_mm(),
        Element::Wire(w) => w.height_mm(),
        Element::Stone(s) => {
            let top = s.setting.lift_mm + s.stone.girdle_mm();
            match s.setting.kind {
                crate::stone::Kind::Flush | crate::stone::Kind::Pave => {
                    (top + s.stone.crown_mm()).max(0.05)
                }
                _ => top + s.setting.over_mm,
            }
        }
    })
}

/// What a pattern of beads, wire or stones adds to the face: its operation an emboss as
/// high as they stand.
fn standing(pattern: &mut super::Pattern) {
    if let crate::cluster::Item::Element(e) = &pattern.item {
        if let Some(height_mm) = stands_mm(e) {
            pattern.operation = Operation::Emboss { height_mm };
        }
    }
}

/// A cluster pattern `i` given no operation: one of beads, wire and stones stands as high
/// as its highest; one with an outline must say what is done with it.
fn laid_on_cluster(c: &Check, i: usize, pattern: &mut super::Pattern) -> Result<(), DesignError> {
    let mut height = 0.0f64;
    for (e, _) in pattern.item.elements() {
        let Some(h) = stands_mm(&e) else {
            return Err(c.bad(
                &format!("pattern[{i}].operation"),
                "missing",
                "the cluster has outlines: give operation = \"emboss\", \"engrave\" or \"pierce\"",
            ));
        };
        height = height.max(h);
    }
    pattern.operation = Operation::Emboss { height_mm: height };
    Ok(())
}

/// Pattern `i`'s operation: emboss (its height), engrave (its depth, leaving 0.1 mm of
/// the `thickness` mm wall) or pierce; a bead takes none (its pattern's stands for what
/// it adds).
fn operation(
    c: &Check,
    i: usize,
    pf: &patterns::PatternFile,
    thickness: f64,
) -> Result<Operation, DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    // A bead or a wire (given alone: with a unit or a cluster it is refused below) adds
    // metal standing on the face.
    let laid_on = match (&pf.element, pf.unit.is_none() && pf.cluster.is_none()) {
        (Some(patterns::ElementFile::Bead { .. }), true) => Some(
            "a bead is a ball set on the face: it takes no operation, height_mm, depth_mm or taper_deg (its diameter_mm and seat say how it stands)",
        ),
        (Some(patterns::ElementFile::Wire(_)), true) => Some(
            "a wire is laid on the face: it takes no operation, height_mm, depth_mm or taper_deg (its section and diameter_mm say how it stands)",
        ),
        _ => None,
    };
    if let Some(op) = set_operation(c, i, pf)? {
        return Ok(op);
    }
    Ok(match (laid_on, pf.operation.as_deref()) {
        (Some(why), op) => {
            none_given(
                c,
                i,
                &[
                    ("operation", op.is_some()),
                    ("height_mm", pf.height_mm.is_some()),
                    ("depth_mm", pf.depth_mm.is_some()),
                    ("taper_deg", pf.taper_deg.is_some()),
                ],
                why,
            )?;
            Operation::Emboss { height_mm: 0.0 }
        }
        // A cluster of beads and stones needs none: told once its items are known.
        (None, None) if pf.cluster.is_some() => Operation::Emboss { height_mm: 0.0 },
        (None, None) => {
            return Err(c.bad(
                &key("operation"),
                "missing",
                "give operation = \"emboss\", \"engrave\" or \"pierce\"",
            ))
        }
        (None, Some("emboss")) => {
            if pf.depth_mm.is_some() {
                return Err(c.bad(
                    &key("depth_mm"),
                    "given",
                    "emboss takes height_mm, not depth_mm",
                ));
            }
            let h = pf
                .height_mm
                .ok_or_else(|| c.bad(&key("height_mm"), "missing", "emboss needs height_mm"))?;
            Operation::Emboss {
                height_mm: c.in_range(&key("height_mm"), h, 0.01, 10.0)?,
            }
        }
        (None, Some("engrave")) => {
            if pf.height_mm.is_some() {
                return Err(c.bad(
                    &key("height_mm"),
                    "given",
                    "engrave takes depth_mm, not height_mm",
                ));
            }
            let d = pf
                .depth_mm
                .ok_or_else(|| c.bad(&key("depth_mm"), "missing", "engrave needs depth_mm"))?;
            let d = c.in_range(&key("depth_mm"), d, 0.01, thickness)?;
            if d > thickness - 0.1 {
                return Err(c.bad(
                    &key("depth_mm"),
                    d,
                    &format!(
                        "must leave at least 0.1 mm of the {thickness} mm wall (use operation = \"pierce\" to cut through)"
                    ),
                ));
            }
            Operation::Engrave { depth_mm: d }
        }
        (None, Some("pierce")) => {
            if pf.height_mm.is_some() || pf.depth_mm.is_some() {
                return Err(c.bad(
                    &key("operation"),
                    "\"pierce\"",
                    "pierce cuts through the wall and takes neither height_mm nor depth_mm",
                ));
            }
            Operation::Pierce
        }
        (None, Some(other)) => {
            return Err(c.bad(
                &key("operation"),
                format!("{other:?}"),
                "allowed: \"emboss\", \"engrave\", \"pierce\", \"set\" (with a stone)",
            ))
        }
    })
}

/// Refuses the first of pattern `i`'s keys `given` that it was given, saying `why`.
fn none_given(c: &Check, i: usize, given: &[(&str, bool)], why: &str) -> Result<(), DesignError> {
    match given.iter().find(|(_, g)| *g) {
        Some((k, _)) => Err(c.bad(&format!("pattern[{i}].{k}"), "given", why)),
        None => Ok(()),
    }
}

/// Pattern `i`'s operation when it sets a stone (`"set"`, or none given); `None` for a
/// pattern without a stone, refusing `operation = "set"` there.
fn set_operation(
    c: &Check,
    i: usize,
    pf: &patterns::PatternFile,
) -> Result<Option<Operation>, DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    if pf.stone.is_some() {
        // A stone is set: its setting says how it stands.
        none_given(
            c,
            i,
            &[
                ("height_mm", pf.height_mm.is_some()),
                ("depth_mm", pf.depth_mm.is_some()),
                ("taper_deg", pf.taper_deg.is_some()),
            ],
            "a stone is set: it takes no height_mm, depth_mm or taper_deg (its setting's lift_mm and over_mm say how it stands)",
        )?;
        return match pf.operation.as_deref() {
            None | Some("set") => Ok(Some(Operation::Emboss { height_mm: 0.0 })),
            Some(other) => Err(c.bad(
                &key("operation"),
                format!("{other:?}"),
                "a stone takes operation = \"set\" (or none)",
            )),
        };
    }
    if pf.operation.as_deref() == Some("set") {
        return Err(c.bad(
            &key("stone"),
            "missing",
            "operation = \"set\" sets a stone: give stone = { cut = \"round\", size_mm = 3 } and setting = { kind = \"bezel\" }",
        ));
    }
    Ok(None)
}

/// How the piece is made: its process (by name, or the metal's default) with any limit
/// the design sets, and the shrinkage the written file is scaled by.
fn making(
    c: &Check,
    b: &super::BuildFile,
    metal: &crate::metal::Metal,
) -> Result<(crate::process::Process, f64), DesignError> {
    let mut process = match &b.process {
        None => crate::process::default_for(metal.key),
        Some(name) => crate::process::PROCESSES
            .iter()
            .copied()
            .find(|p| p.name == name)
            .ok_or_else(|| {
                c.bad(
                    "build.process",
                    format!("{name:?}"),
                    "allowed: \"resin\", \"gold-cast\", \"silver-cast\"",
                )
            })?,
    };
    if let Some(v) = b.min_wall_mm {
        process.min_wall_mm = c.in_range("build.min_wall_mm", v, 0.05, 10.0)?;
    }
    if let Some(v) = b.min_feature_mm {
        process.min_feature_mm = c.in_range("build.min_feature_mm", v, 0.05, 10.0)?;
    }
    if let Some(v) = b.min_relief_mm {
        process.min_relief_mm = c.in_range("build.min_relief_mm", v, 0.01, 10.0)?;
    }
    let shrinkage = match b.shrinkage {
        None => 1.0,
        Some(v) if v.is_finite() && (1.0..=1.03).contains(&v) => v,
        Some(v) => {
            return Err(c.bad(
                "build.shrinkage",
                v,
                "a scale from 1.00 to 1.03 (1.015 adds 1.5% for the casting to shrink back)",
            ))
        }
    };
    Ok((process, shrinkage))
}
