//! A piece's stones once built: each placed stone taken from its body, the report told
//! of them, and what they warn of — stones too close for a setter, settings thinner than
//! the process casts, a seat with too little metal behind it, a stone reaching into the
//! finger.

use glam::DVec3;

use crate::bodies::Body;
use crate::design::Design;
use crate::mesh::Mesh;
use crate::report::Report;
use crate::stone::SetStone;

/// The stones among `bodies`, scaled with the metal by `shrinkage`.
pub(super) fn set_stones(bodies: &[Body], shrinkage: f64) -> Vec<SetStone> {
    bodies
        .iter()
        .filter_map(|b| {
            let place = b.stone.as_ref()?;
            let mut mesh = b.mesh.clone();
            if shrinkage != 1.0 {
                for v in &mut mesh.vertices {
                    *v *= shrinkage;
                }
            }
            Some(SetStone {
                mesh,
                set: place.set.clone(),
                centre: place.centre,
                pattern: place.pattern,
                scale: place.scale,
                up: place.up,
            })
        })
        .collect()
}

/// The report told of the `stones` set in `design` (in `metal`), with what they warn of;
/// refused where a setting closed behind has no metal left behind its seat.
pub(super) fn with_stones(
    report: &mut Report,
    design: &Design,
    metal: &Mesh,
    stones: &[SetStone],
) -> Result<(), super::BuildError> {
    if !stones.is_empty() {
        let r = crate::stone::report::report(stones, metal, report.weight_g, design.shrinkage);
        report.warnings.extend(stone_warnings(design, &r));
        report
            .warnings
            .extend(seat_warnings(design, metal, stones)?);
        report.stones = Some(r);
    }
    Ok(())
}

/// Stones closer together than a setter can work, settings thinner than the process
/// casts.
fn stone_warnings(design: &Design, r: &crate::stone::report::StonesReport) -> Vec<String> {
    let mut out = Vec::new();
    let gap = design.min_gap_mm;
    if let (Some(g), Some([a, b])) = (r.min_gap_mm, r.min_gap_between) {
        if g < gap {
            out.push(format!(
                "stones {a} and {b} stand {g:.3} mm apart, closer than {} mm (a setter needs that much metal between them): space them further or set smaller stones",
                crate::stone::shown(gap)
            ));
        }
    }
    let finest = design.process.min_wall_mm;
    for p in &design.patterns {
        for s in p.item.stones() {
            let key = &s.written;
            if s.setting.kind == crate::stone::Kind::Prongs && s.setting.prong_mm < finest {
                out.push(format!(
                    "{key}.setting.prong_mm = {} is thinner than the {finest:.2} mm wire {} casts",
                    crate::stone::shown(s.setting.prong_mm),
                    design.process.name
                ));
            } else if s.setting.kind.walled() && s.setting.wall_mm < finest {
                out.push(format!(
                    "{key}.setting.wall_mm = {} is thinner than the {finest:.2} mm wall {} casts",
                    crate::stone::shown(s.setting.wall_mm),
                    design.process.name
                ));
            }
        }
    }
    out
}

/// What the stones' seats warn of: a stone reaching inside a band's bore (into the
/// finger), and a seat closed behind with less metal under it than the process casts —
/// measured on `metal` along each stone's axis, from its lowest point down. A seat
/// closed behind with none (it broke through the back or into the bore) is refused: the
/// setting cannot be made as written.
fn seat_warnings(
    design: &Design,
    metal: &Mesh,
    stones: &[SetStone],
) -> Result<Vec<String>, super::BuildError> {
    let mut out = Vec::new();
    let scale = design.shrinkage;
    let bore = 0.5 * design.piece.inner_diameter_mm() * scale;
    let finest = design.process.min_wall_mm;
    for (k, s) in stones.iter().enumerate() {
        let n = k + 1;
        if bore > 0.0 {
            let nearest = s
                .mesh
                .vertices
                .iter()
                .map(|v| v.truncate().length())
                .fold(f64::INFINITY, f64::min);
            if nearest < bore - 1e-6 {
                out.push(format!(
                    "stone {n} reaches {:.2} mm inside the bore, into the finger: set it higher (setting.lift_mm), set a smaller stone, or make the piece thicker",
                    (bore - nearest) / scale
                ));
            }
        }
        if !s.set.setting.back.closed() {
            continue;
        }
        // The seat's floor stands its clearance under the stone; metal met only further
        // off is the far side of the piece, past where the seat broke through.
        let floor = (s.set.setting.clearance_mm * s.scale + 0.1) * scale;
        let behind = metal_behind(metal, lowest(s, scale), -s.up)
            .and_then(|(at, t)| (at <= floor).then_some(t));
        match behind {
            None => {
                return Err(super::BuildError::Design(format!(
                    "{}.setting: stone {n}'s seat breaks through the back of the {}: its setting is closed behind, but no metal is left under it; set it higher (setting.lift_mm), set a smaller stone, make the piece thicker, or give back = \"open\"",
                    s.set.written,
                    design.piece.kind()
                )))
            }
            Some(t) if t / scale < finest - 1e-9 => out.push(format!(
                "only {:.2} mm of metal behind stone {n}'s seat, thinner than the {finest:.2} mm wall {} casts: set it higher (setting.lift_mm), set a smaller stone, or make the piece thicker",
                t / scale,
                design.process.name
            )),
            Some(_) => {}
        }
    }
    Ok(out)
}

/// The lowest point of set stone `s` on its axis (through its girdle's middle, along its
/// crown's way), its file scaled by `shrinkage`.
pub(super) fn lowest(s: &SetStone, shrinkage: f64) -> DVec3 {
    let centre = s.centre * shrinkage;
    let low = s
        .mesh
        .vertices
        .iter()
        .map(|v| (*v - centre).dot(s.up))
        .fold(f64::INFINITY, f64::min);
    centre + low * s.up
}

/// Where the ray from `from` (outside the metal) along the unit `dir` first enters
/// `metal`, and how much metal it passes through there before it leaves, mm; none where
/// it meets no metal.
pub(super) fn metal_behind(metal: &Mesh, from: DVec3, dir: DVec3) -> Option<(f64, f64)> {
    let mut hits: Vec<f64> = (0..metal.triangles.len())
        .filter_map(|t| {
            let [a, b, c] = metal.corners(t);
            // Möller and Trumbore's test: where the ray meets the triangle's plane, by
            // its barycentric weights.
            let (e1, e2) = (b - a, c - a);
            let p = dir.cross(e2);
            let det = e1.dot(p);
            if det.abs() < 1e-14 {
                return None;
            }
            let s = from - a;
            let u = s.dot(p) / det;
            let q = s.cross(e1);
            let v = dir.dot(q) / det;
            let along = e2.dot(q) / det;
            (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && along > 1e-9).then_some(along)
        })
        .collect();
    hits.sort_by(f64::total_cmp);
    // A ray through an edge or a corner meets each triangle there.
    hits.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    (hits.len() >= 2).then(|| (hits[0], hits[1] - hits[0]))
}
