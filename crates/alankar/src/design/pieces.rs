//! The `[piece]` table of each kind validated into a [`Piece`]: bands (bangles, kadas,
//! rings; flat, comfort, D or round sections, a raised top), plates, pendants (tikkas,
//! studs), earrings (jhumkas, revolved pieces) and NURBS panels.

use super::{patterns, Check, DesignError, PieceFile};
use crate::geom::Tolerance;
use crate::piece::{self, Bangle, Piece};
use crate::units::UnitSpec;

/// Refuses the first optional `[piece]` key given that is not in `takes`, with `what`
/// (the kind's own account of the keys it takes).
pub(super) fn takes_only(
    c: &Check,
    p: &PieceFile,
    takes: &[&str],
    what: &str,
) -> Result<(), DesignError> {
    let given = [
        ("size", p.size.is_some()),
        ("inner_diameter_mm", p.inner_diameter_mm.is_some()),
        ("width_mm", p.width_mm.is_some()),
        ("height_mm", p.height_mm.is_some()),
        ("section", p.section.is_some()),
        ("edge_mm", p.edge_mm.is_some()),
        ("comfort_mm", p.comfort_mm.is_some()),
        ("outline", p.outline.is_some()),
        ("dome_mm", p.dome_mm.is_some()),
        ("bail_mm", p.bail_mm.is_some()),
        ("style", p.style.is_some()),
        ("profile_mm", p.profile_mm.is_some()),
        ("top_mm", p.top_mm.is_some()),
        ("top_width_mm", p.top_width_mm.is_some()),
        ("control_mm", p.control_mm.is_some()),
        ("weights", p.weights.is_some()),
        ("degree", p.degree.is_some()),
    ];
    match given.iter().find(|(k, g)| *g && !takes.contains(k)) {
        Some((key, _)) => Err(c.bad(&format!("piece.{key}"), "given", what)),
        None => Ok(()),
    }
}

/// A plate or necklace segment: a flat (or gently domed) panel with a loop at each end.
pub(super) fn plate(c: &Check, p: &PieceFile) -> Result<Piece, DesignError> {
    takes_only(
        c,
        p,
        &["width_mm", "height_mm", "dome_mm", "bail_mm"],
        "a plate takes width_mm, height_mm, thickness_mm, dome_mm and bail_mm (its end loops)",
    )?;
    let w = c.in_range(
        "piece.width_mm",
        p.width_mm
            .ok_or_else(|| c.bad("piece.width_mm", "missing", "the plate's width in mm"))?,
        5.0,
        150.0,
    )?;
    let h = c.in_range(
        "piece.height_mm",
        p.height_mm
            .ok_or_else(|| c.bad("piece.height_mm", "missing", "the plate's height in mm"))?,
        3.0,
        100.0,
    )?;
    let thickness = c.in_range("piece.thickness_mm", p.thickness_mm, 0.3, 5.0)?;
    let dome = c.in_range("piece.dome_mm", p.dome_mm.unwrap_or(0.0), 0.0, h / 4.0)?;
    let bail = p.bail_mm.unwrap_or(2.0);
    if !(bail == 0.0 || (1.0..=8.0).contains(&bail)) {
        return Err(c.bad(
            "piece.bail_mm",
            bail,
            "0 (no loops) or an inner diameter from 1 to 8 mm",
        ));
    }
    let (x, y) = (w / 2.0, h / 2.0);
    let outline = crate::geom::Outline::new(vec![
        glam::DVec2::new(-x, -y),
        glam::DVec2::new(x, -y),
        glam::DVec2::new(x, y),
        glam::DVec2::new(-x, y),
    ]);
    Ok(Piece::Pendant(piece::Pendant {
        outline,
        thickness_mm: thickness,
        dome_mm: dome,
        bail_mm: bail,
        bail_wire_mm: 0.9,
        loops_at_ends: true,
        post_mm: 0.0,
        pole: None,
    }))
}

/// An earring: the jhumka bell.
pub(super) fn earring(c: &Check, p: &PieceFile) -> Result<Piece, DesignError> {
    match p.style.as_deref() {
        None | Some("jhumka") => {}
        Some("stud") => {
            // A stud: a small domed plate of any star-shaped outline, and a post behind.
            let mut stud = PieceFile {
                bail_mm: Some(p.bail_mm.unwrap_or(0.0)),
                style: None,
                ..p.clone()
            };
            stud.outline = Some(
                p.outline
                    .clone()
                    .unwrap_or_else(|| UnitSpec::new("circle", 8.0)),
            );
            let Piece::Pendant(mut plate) = pendant(c, &stud)? else {
                return Err(c.bad("piece.style", "\"stud\"", "internal: a stud is a plate"));
            };
            plate.post_mm = 10.0;
            return Ok(Piece::Pendant(plate));
        }
        Some(other) => {
            return Err(c.bad(
                "piece.style",
                format!("{other:?}"),
                "allowed: \"jhumka\", \"stud\"",
            ))
        }
    }
    takes_only(c, p, &["profile_mm", "style", "bail_mm"], "a jhumka takes profile_mm (its bell's outline), thickness_mm (its wall) and bail_mm (its loop)")?;
    let pts = p
        .profile_mm
        .clone()
        .unwrap_or_else(|| piece::Jhumka::DEFAULT_PROFILE.to_vec());
    let ok = (3..=200).contains(&pts.len())
        && pts.iter().all(|q| {
            q.iter().all(|v| v.is_finite()) && q[0] >= 0.0 && q[0] <= 60.0 && q[1].abs() <= 100.0
        })
        && pts[0][0] == 0.0
        && pts[1..].iter().all(|q| q[0] > 0.0);
    if !ok {
        return Err(c.bad(
            "piece.profile_mm",
            format!("{} points", pts.len()),
            "3 to 200 points [r, z] in mm, the first on the axis (r = 0), the rest off it (0 < r ≤ 60)",
        ));
    }
    let thickness = c.in_range("piece.thickness_mm", p.thickness_mm, 0.3, 5.0)?;
    // A user's own surface of revolution has no loop unless asked; a jhumka has one.
    let bail = p
        .bail_mm
        .unwrap_or(if p.kind == "revolved" { 0.0 } else { 2.0 });
    if !(bail == 0.0 || (1.0..=8.0).contains(&bail)) {
        return Err(c.bad(
            "piece.bail_mm",
            bail,
            "0 (no loop) or an inner diameter from 1 to 8 mm",
        ));
    }
    if p.kind == "revolved" && p.profile_mm.is_none() {
        return Err(c.bad(
            "piece.profile_mm",
            "missing",
            "a surface of revolution needs its profile: points [r, z] in mm from the axis outwards",
        ));
    }
    let bell = piece::Jhumka {
        profile: pts.iter().map(|q| glam::DVec2::new(q[0], q[1])).collect(),
        thickness_mm: thickness,
        loop_mm: bail,
        wire_mm: 0.9,
    };
    if bell.section(Tolerance::default()).is_none() {
        return Err(c.bad(
            "piece.thickness_mm",
            thickness,
            "the bell's wall folds over itself: the profile bends tighter than the wall is thick; use a thinner wall or a gentler profile",
        ));
    }
    Ok(Piece::Jhumka(bell))
}

/// A user's NURBS patch, thickened.
pub(super) fn patch(c: &Check, p: &PieceFile) -> Result<Piece, DesignError> {
    takes_only(
        c,
        p,
        &["control_mm", "weights", "degree"],
        "a NURBS patch takes control_mm (its net), weights, degree and thickness_mm",
    )?;
    let net: Vec<Vec<glam::DVec3>> = p
        .control_mm
        .as_ref()
        .ok_or_else(|| {
            c.bad(
                "piece.control_mm",
                "missing",
                "the control net: rows of points [x, y, z] in mm",
            )
        })?
        .iter()
        .map(|row| row.iter().map(|q| glam::DVec3::from_array(*q)).collect())
        .collect();
    let (rows, cols) = (net.len(), net.first().map_or(0, Vec::len));
    if net
        .iter()
        .flatten()
        .any(|q| !q.is_finite() || q.abs().max_element() > 500.0)
    {
        return Err(c.bad(
            "piece.control_mm",
            format!("{rows} × {cols} points"),
            "every coordinate a finite number within ±500 mm",
        ));
    }
    let [du, dv] = p
        .degree
        .unwrap_or([3.min(rows.max(2) - 1), 3.min(cols.max(2) - 1)]);
    let face = piece::PatchFace::new(&net, p.weights.as_deref(), (du, dv)).map_err(|why| {
        let key = if why.starts_with("degree") {
            "piece.degree"
        } else if why.contains("weight") {
            "piece.weights"
        } else {
            "piece.control_mm"
        };
        c.bad(key, format!("{rows} × {cols} points"), &why)
    })?;
    let max_wall = face.max_wall_mm().min(10.0);
    let thickness = c.in_range("piece.thickness_mm", p.thickness_mm, 0.3, 10.0)?;
    if thickness > max_wall {
        return Err(c.bad(
            "piece.thickness_mm",
            thickness,
            &format!(
                "at most {max_wall:.2} mm: the patch bends to a {:.2} mm radius, and a thicker wall's back would fold over itself",
                face.min_convex_radius()
            ),
        ));
    }
    Ok(Piece::Patch(piece::Patch {
        face,
        thickness_mm: thickness,
    }))
}

/// A pendant's or tikka's piece.
pub(super) fn pendant(c: &Check, p: &PieceFile) -> Result<Piece, DesignError> {
    takes_only(
        c,
        p,
        &["outline", "dome_mm", "bail_mm"],
        "a pendant takes outline (a unit and its size_mm), thickness_mm, dome_mm and bail_mm",
    )?;
    let spec = p
        .outline
        .clone()
        .unwrap_or_else(|| UnitSpec::new("circle", 20.0));
    // A library unit or one of the design's own sketches.
    let profile = patterns::unit_profile(c, "piece.outline", &spec)?;
    let size = spec.size_mm;
    if size < 5.0 {
        return Err(c.bad("piece.outline.size_mm", size, "a pendant from 5 to 100 mm"));
    }
    // Centred on its bounding box (a sketch may be drawn anywhere).
    let drawn = profile.outline(Tolerance::default());
    let (lo, hi) = drawn.bounds();
    let outline =
        crate::geom::Outline::new(drawn.points.iter().map(|q| *q - 0.5 * (lo + hi)).collect());
    // Star-shaped outlines dome along rays; others (a crescent, a bird) by their depth
    // inside the outline.
    let pole =
        (!piece::Pendant::is_star_shaped(&outline)).then(|| piece::Pendant::pole_of(&outline));
    let thickness = c.in_range("piece.thickness_mm", p.thickness_mm, 0.3, 5.0)?;
    let (default_dome, max_dome) = match pole {
        None => (0.08 * size, size / 3.0),
        Some((_, inradius)) => ((0.08 * size).min(0.5 * inradius), inradius),
    };
    let dome = c.in_range(
        "piece.dome_mm",
        p.dome_mm.unwrap_or(default_dome),
        0.0,
        max_dome,
    )?;
    let bail = p.bail_mm.unwrap_or(2.5);
    if !(bail == 0.0 || (1.0..=8.0).contains(&bail)) {
        return Err(c.bad(
            "piece.bail_mm",
            bail,
            "0 (no bail) or an inner diameter from 1 to 8 mm",
        ));
    }
    Ok(Piece::Pendant(piece::Pendant {
        outline,
        thickness_mm: thickness,
        dome_mm: dome,
        bail_mm: bail,
        bail_wire_mm: 0.9,
        loops_at_ends: false,
        post_mm: 0.0,
        pole,
    }))
}

/// A band: a bangle or kada (flat, comfort, D or round section) or a comfort-fit ring
/// (with an optional raised top), sized by an Indian or US size or its inner diameter.
pub(super) fn band(c: &Check, p: &PieceFile) -> Result<Piece, DesignError> {
    let is_ring = match p.kind.as_str() {
        "bangle" | "kada" => false,
        "ring" => true,
        other => {
            return Err(c.bad(
                "piece.kind",
                format!("{other:?}"),
                &match other {
                    "stud" | "jhumka" => format!("an earring: kind = \"earring\" with style = \"{other}\""),
                    _ => "allowed: \"bangle\", \"kada\", \"ring\", \"pendant\", \"tikka\", \"earring\", \"plate\", \"revolved\", \"nurbs\"".to_string(),
                },
            ))
        }
    };
    takes_only(c, p, &["size", "inner_diameter_mm", "width_mm", "section", "edge_mm", "comfort_mm", "top_mm", "top_width_mm"], "outline, dome_mm, bail_mm, profile_mm, style and height_mm shape pendants, plates and earrings, not bands")?;
    if !is_ring && (p.edge_mm.is_some() || p.comfort_mm.is_some()) {
        return Err(c.bad(
            if p.edge_mm.is_some() {
                "piece.edge_mm"
            } else {
                "piece.comfort_mm"
            },
            "given",
            "edge_mm and comfort_mm shape a ring's band; a bangle takes width_mm and thickness_mm",
        ));
    }
    if !is_ring && (p.top_mm.is_some() || p.top_width_mm.is_some()) {
        return Err(c.bad(
            "piece.top_mm",
            "given",
            "a raised top (top_mm, top_width_mm) is a ring's; a bangle's band is even all round",
        ));
    }
    let section = p.section.as_deref().unwrap_or("flat");
    if is_ring && p.section.is_some() {
        return Err(c.bad(
            "piece.section",
            format!("{section:?}"),
            "a ring's section is comfort-fit, shaped by edge_mm and comfort_mm",
        ));
    }
    if !["flat", "comfort", "d", "round"].contains(&section) {
        return Err(c.bad(
            "piece.section",
            format!("{section:?}"),
            "allowed: \"flat\", \"comfort\", \"d\", \"round\"",
        ));
    }
    let inner = match (&p.size, p.inner_diameter_mm) {
        (Some(_), Some(_)) => {
            return Err(c.bad(
                "piece.size",
                "given with inner_diameter_mm",
                "give one of size or inner_diameter_mm",
            ))
        }
        (None, None) => {
            return Err(c.bad(
                "piece.size",
                "missing",
                "give size (e.g. \"2-6\") or inner_diameter_mm",
            ))
        }
        (Some(s), None) if is_ring => piece::ring_size_mm(s)
            .ok_or_else(|| c.bad("piece.size", format!("{s:?}"), piece::RING_SIZES))?,
        (Some(s), None) => piece::bangle_size_mm(s)
            .ok_or_else(|| c.bad("piece.size", format!("{s:?}"), piece::BANGLE_SIZES))?,
        (None, Some(d)) if is_ring => c.in_range("piece.inner_diameter_mm", d, 10.0, 30.0)?,
        (None, Some(d)) => c.in_range("piece.inner_diameter_mm", d, 30.0, 120.0)?,
    };
    let (max_width, max_thickness) = if is_ring { (30.0, 5.0) } else { (80.0, 10.0) };
    let width = c.in_range(
        "piece.width_mm",
        p.width_mm
            .ok_or_else(|| c.bad("piece.width_mm", "missing", "the band's width in mm"))?,
        1.0,
        max_width,
    )?;
    let thickness = c.in_range("piece.thickness_mm", p.thickness_mm, 0.3, max_thickness)?;
    Ok(if is_ring || section == "comfort" || section == "d" {
        shaped(c, p, inner, width, thickness, is_ring)?
    } else if section == "round" {
        if (thickness - width).abs() > 1e-9 || p.edge_mm.is_some() || p.comfort_mm.is_some() {
            return Err(c.bad(
                "piece.thickness_mm",
                thickness,
                &format!("a round section is a circle: its thickness is its width ({width} mm), with no edge_mm or comfort_mm"),
            ));
        }
        Piece::ShapedBangle(piece::Ring {
            inner_diameter_mm: inner,
            width_mm: width,
            thickness_mm: thickness,
            edge_mm: thickness / 2.0,
            comfort_mm: thickness / 2.0,
            top: piece::RaisedTop::default(),
        })
    } else {
        Piece::Bangle(Bangle {
            inner_diameter_mm: inner,
            width_mm: width,
            thickness_mm: thickness,
        })
    })
}

/// A comfort-fit ring, or a bangle of comfort or D section: its edge and comfort (each
/// defaulting within what the band allows), and a ring's raised top.
fn shaped(
    c: &Check,
    p: &PieceFile,
    inner: f64,
    width: f64,
    thickness: f64,
    is_ring: bool,
) -> Result<Piece, DesignError> {
    let section = p.section.as_deref().unwrap_or("flat");
    let default_comfort = if section == "d" {
        0.0
    } else {
        0.15 * thickness
    };
    let edge = c.in_range(
        "piece.edge_mm",
        // The default, 0.6 of the thickness, no less than the least allowed (a band
        // 0.3 mm thick gets 0.2 mm, not an error naming a key it never gave).
        p.edge_mm.unwrap_or((0.6 * thickness).max(0.2)),
        0.2,
        thickness,
    )?;
    // The default stays within what the band allows (a ring 1.2 mm wide and 2.5 mm
    // thick gets 0.3 mm, not an error naming a key it never gave).
    let most_comfort = (edge - 0.1).max(0.0).min(width / 4.0);
    let comfort = c.in_range(
        "piece.comfort_mm",
        p.comfort_mm.unwrap_or(default_comfort.min(most_comfort)),
        0.0,
        most_comfort,
    )?;
    let mut band = piece::Ring {
        inner_diameter_mm: inner,
        width_mm: width,
        thickness_mm: thickness,
        edge_mm: edge,
        comfort_mm: comfort,
        top: piece::RaisedTop::default(),
    };
    if let Some(rise) = p.top_mm {
        let rise = c.in_range("piece.top_mm", rise, 0.2, (2.0 * thickness).min(4.0))?;
        let outer = inner / 2.0 + thickness;
        let wide = c.in_range(
            "piece.top_width_mm",
            p.top_width_mm.unwrap_or(8.0),
            2.0,
            std::f64::consts::PI * outer,
        )?;
        band.top = piece::RaisedTop {
            rise_mm: rise,
            power: piece::RaisedTop::power_for_width(wide, outer),
        };
    } else if p.top_width_mm.is_some() {
        return Err(c.bad(
            "piece.top_width_mm",
            "given without top_mm",
            "a raised top needs top_mm, how far its crown rises",
        ));
    }
    Ok(if is_ring {
        Piece::Ring(band)
    } else {
        Piece::ShapedBangle(band)
    })
}
