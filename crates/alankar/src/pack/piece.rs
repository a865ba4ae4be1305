//! Bubble packing on a piece's decorated face: the domain is the face (a band's width
//! less its margins, a pendant's outline drawn in by the margin), the centres are given
//! back on the pattern sheet in millimetres, each with its bubble's scale.

use glam::DVec2;

use super::domain::{Domain, Edge, ParamFace};
use super::{pack, Options, Packing, SizeField, Start};
use crate::pattern::Placement;
use crate::piece::Piece;
use crate::surface::{SheetChart, Surface};

/// What a `layout = "bubbles"` pattern asks for.
#[derive(Clone, Debug, PartialEq)]
pub struct PieceBubbles {
    /// The nominal spacing, mm: a motif's size_mm is its size at this spacing.
    pub spacing_mm: f64,
    /// Size by curvature (small where the face bends most) between `min_mm` and the
    /// spacing, instead of uniform.
    pub adaptive: bool,
    /// The smallest spacing for `adaptive`, mm.
    pub min_mm: f64,
    /// Kept clear of the face's edges, mm (boundary bubbles sit this far in).
    pub margin_mm: f64,
    /// The seed.
    pub seed: u64,
    /// A pavé's: its stones' girdles' undersides lie this far under the face, mm, and
    /// they are laid in the close packing the bubbles tend to ([`pave_on_piece`]).
    pub pave_depth_mm: Option<f64>,
}

/// A pavé's centres on the sheet: the hexagonal close packing a uniform packing of its
/// spacing tends to, laid exactly ([`crate::stone::pave::lattice`]) so that no two stones
/// stand closer than the spacing less their size (a setter's gap) and neighbours not much
/// further. The spacing holds where the stones are, `depth` under the face: the lattice
/// is laid where the sheet is stretched by how much the face (curving away) draws the
/// stones together there, at its most.
pub fn pave_on_piece(
    piece: &Piece,
    ask: &PieceBubbles,
    depth: f64,
) -> Result<Vec<Placement>, String> {
    let surface = piece.surface();
    let chart = SheetChart::of(&surface);
    let sheet = DVec2::new(chart.mm_per_u, chart.mm_per_v);
    let periodic = surface.domain().periodic_u;
    let (inset, lo, hi) = match region_of(piece, ask.margin_mm)? {
        Region::Band { low, high } => (None, DVec2::new(0.0, low), DVec2::new(sheet.x, high)),
        Region::Outline(p) => {
            let (lo, hi) = p.iter().fold(
                (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                |(a, b), q| (a.min(*q), b.max(*q)),
            );
            (Some(p), lo, hi)
        }
    };
    // How much shorter a millimetre of the sheet is `depth` under the face, along x and
    // along y: its least over the region.
    let under = |p: DVec2| {
        let uv = chart.to_uv(p);
        surface.point(uv) - depth * surface.normal(uv)
    };
    let (mut kx, mut ky) = (f64::INFINITY, f64::INFINITY);
    let step = 0.05;
    for i in 0..=4 {
        for j in 0..=4 {
            let p = lo + (hi - lo) * DVec2::new(i as f64, j as f64) / 4.0;
            let o = under(p);
            kx = kx.min(under(p + DVec2::new(step, 0.0)).distance(o) / step);
            ky = ky.min(under(p + DVec2::new(0.0, step)).distance(o) / step);
        }
    }
    let (kx, ky) = (kx.clamp(0.2, 1.0), ky.clamp(0.2, 1.0));
    let pitch = ask.spacing_mm;
    let points = crate::stone::pave::lattice(
        pitch,
        periodic.then_some(sheet.x * kx),
        (hi.x - lo.x) * kx,
        lo.y * ky,
        hi.y * ky,
    );
    let region = inset
        .as_ref()
        .map(|p| crate::geom::Inside::new(std::slice::from_ref(p)));
    Ok(points
        .into_iter()
        .map(|q| DVec2::new(q.x / kx + if periodic { 0.0 } else { lo.x }, q.y / ky))
        .filter(|p| {
            region
                .as_ref()
                .is_none_or(|r| r.contains(*p) || r.near(*p, 1e-9))
        })
        .map(|at| Placement {
            at,
            angle: 0.0,
            scale: 1.0,
        })
        .collect())
}

/// The bubbles' centres on the sheet, each with its scale (its diameter over the
/// nominal spacing), and the packing.
pub fn on_piece(piece: &Piece, ask: &PieceBubbles) -> Result<(Vec<Placement>, Packing), String> {
    let (domain, options) = domain_of(piece, ask)?;
    let periodic = piece.surface().domain().periodic_u;
    let sheet_x = SheetChart::of(&piece.surface()).mm_per_u;
    let packing = pack(&domain, &options).map_err(|e| e.to_string())?;
    let placements = packing
        .bubbles
        .iter()
        .map(|b| {
            let mut at = domain.face.to_chart(b.state);
            if periodic {
                at.x = at.x.rem_euclid(sheet_x);
            }
            Placement {
                at,
                angle: 0.0,
                scale: b.diameter / ask.spacing_mm,
            }
        })
        .collect();
    Ok((placements, packing))
}

/// A piece's face less its margin, on the sheet, mm.
enum Region {
    /// A band's or bell's face between two rows across it.
    Band { low: f64, high: f64 },
    /// A pendant's, plate's or patch's outline drawn in by the margin.
    Outline(Vec<DVec2>),
}

/// `piece`'s face drawn in by `margin` mm from its edges, or why nothing is left.
fn region_of(piece: &Piece, margin: f64) -> Result<Region, String> {
    let surface = piece.surface();
    let chart = SheetChart::of(&surface);
    let sheet = DVec2::new(chart.mm_per_u, chart.mm_per_v);
    let m = margin;
    match piece.sheet_domain() {
        None if surface.domain().periodic_u => {
            if 1.0 - m / sheet.y <= m / sheet.y {
                return Err(format!(
                    "a margin of {m} mm leaves nothing of the {:.2} mm wide face",
                    sheet.y
                ));
            }
            Ok(Region::Band {
                low: m,
                high: sheet.y - m,
            })
        }
        domain => {
            let outline = domain.unwrap_or_else(|| {
                vec![
                    DVec2::ZERO,
                    DVec2::new(sheet.x, 0.0),
                    sheet,
                    DVec2::new(0.0, sheet.y),
                ]
            });
            let inset = crate::geom::inset_largest(&outline, m);
            if inset.len() < 3 {
                return Err(format!("a margin of {m} mm leaves nothing of the face"));
            }
            Ok(Region::Outline(inset))
        }
    }
}

/// The piece's face as a packing domain, and the options `ask` gives.
pub fn domain_of(piece: &Piece, ask: &PieceBubbles) -> Result<(Domain, Options), String> {
    let surface = piece.surface();
    let chart = SheetChart::of(&surface);
    let sheet = DVec2::new(chart.mm_per_u, chart.mm_per_v);
    let m = ask.margin_mm;
    type Inside = Box<dyn Fn(DVec2) -> bool + Sync>;
    let (edges, inside, area): (Vec<Edge>, Inside, f64) = match region_of(piece, m)? {
        // A band or bell: the face between two rows `margin` in from its edges.
        Region::Band { .. } => {
            let (v0, v1) = (m / sheet.y, 1.0 - m / sheet.y);
            let rows = vec![Edge::row(v0), Edge::row(v1)];
            (
                rows,
                Box::new(move |uv: DVec2| uv.y >= v0 - 1e-12 && uv.y <= v1 + 1e-12),
                sheet.x * (sheet.y - 2.0 * m),
            )
        }
        // A pendant, plate or patch: its domain on the sheet, drawn in by the margin.
        Region::Outline(inset) => {
            let area = crate::geom::signed_area(&inset).abs();
            // The boundary by arc length along the polygon, in parameters.
            let mut cum = vec![0.0];
            for k in 0..inset.len() {
                let (a, b) = (inset[k], inset[(k + 1) % inset.len()]);
                cum.push(cum[k] + a.distance(b));
            }
            let poly = inset.clone();
            let at = move |t: f64| {
                let total = cum[cum.len() - 1];
                let s = t.rem_euclid(1.0) * total;
                let k = cum.partition_point(|&c| c <= s).clamp(1, poly.len()) - 1;
                let f = (s - cum[k]) / (cum[k + 1] - cum[k]).max(1e-300);
                let p = poly[k].lerp(poly[(k + 1) % poly.len()], f);
                chart.to_uv(p).extend(0.0)
            };
            let region = crate::geom::Inside::new(&[inset]);
            (
                vec![Edge {
                    at: Box::new(at),
                    closed: true,
                    ends: None,
                }],
                Box::new(move |uv: DVec2| {
                    let p = chart.to_sheet(uv);
                    region.contains(p) || region.near(p, 1e-9)
                }),
                area,
            )
        }
    };
    let face = ParamFace {
        surface,
        inside,
        scale: sheet,
    };
    let domain = Domain {
        name: piece.kind().to_string(),
        vertices: Vec::new(),
        edges,
        face: Box::new(face),
        area,
    };
    let h = ask.spacing_mm;
    let field = if ask.adaptive {
        SizeField::Curvature {
            // Each bubble spans about a fifth of a radian where the face bends most.
            angle: 0.2,
            min: ask.min_mm,
            max: h,
            gradation: 0.25,
        }
    } else {
        SizeField::Uniform(h)
    };
    let options = Options {
        field,
        seed: ask.seed,
        start: Start::Quadtree,
        ..Options::uniform(h)
    };
    Ok((domain, options))
}
