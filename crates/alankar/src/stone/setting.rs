//! A stone in its setting: the metal that holds it (a bezel's collar), the seat cut into
//! the piece and the setting for it (the girdle's opening, the pavilion's cone and a light
//! hole through the back), and the stone itself, all in the stone's own frame: its girdle's
//! middle at the origin, its crown up (+z), the face it stands on below.
//!
//! The metal is made as `(piece ∪ collar) − seat`: the seat holds the stone with
//! `clearance_mm` all round, so the stone never meets the metal, and the pavilion rests on
//! the seat's cone as it does on a setter's bur-cut bearing.

use glam::{DVec2, DVec3};

use super::{in_range, shown, Stone, StoneError, Style};
use crate::geom::Tolerance;
use crate::mesh::Mesh;

/// How a stone is held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// A collar round the girdle, standing over it, the stone on a seat inside.
    Bezel,
    /// A kundan's cup: a collar following the stone's outline, closed behind it, a foil's
    /// gap round it, its lip pressed up over the stone's bevel.
    Kundan,
    /// Round wires standing round the girdle, leaning in over the crown to their tips
    /// ([`Tip`]), a gallery ring under the girdle joining them.
    Prongs,
    /// Sunk into the metal, its girdle under the face, the opening over it drawn in by a
    /// lip the setter burnishes over the crown's edge (a gypsy or flush setting).
    Flush,
    /// One of a pavé: its girdle just under the face, held by beads raised from the metal
    /// between it and its neighbours, each bead shared by the stones round it.
    Pave,
    /// One of a row between two rails running along the row, their inner faces over the
    /// girdle's edges by a lip, the seat's groove cut in them; the rails run on from stone
    /// to stone.
    Channel,
}

/// How a prong ends over the crown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tip {
    /// A ball as thick as the wire.
    Round,
    /// A claw: the wire tapering from where it bends in to a point a third of its
    /// thickness, reaching further in and lying lower on the crown (it shows less metal
    /// over the stone; the setter presses it down).
    Claw,
}

impl Tip {
    /// Its name in a design file.
    pub fn name(self) -> &'static str {
        match self {
            Tip::Round => "round",
            Tip::Claw => "claw",
        }
    }
}

impl Kind {
    /// Whether its metal is a wall `wall_mm` thick (a bezel's collar, a kundan's cup, a
    /// channel's rails), which the process must cast.
    pub fn walled(self) -> bool {
        matches!(self, Kind::Bezel | Kind::Kundan | Kind::Channel)
    }

    /// Its name in a design file.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Bezel => "bezel",
            Kind::Kundan => "kundan",
            Kind::Prongs => "prongs",
            Kind::Flush => "flush",
            Kind::Pave => "pave",
            Kind::Channel => "channel",
        }
    }
}

/// What is behind the stone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Back {
    /// A light hole through to the back of the piece, under the pavilion.
    Open,
    /// Metal behind the stone (a foiled kundan's).
    Closed,
    /// A kundan's: its cup's floor, as thick as its wall, behind the stone, and under it a
    /// recess cut into the back of the piece to its outline, for meenakari enamel.
    Enamel,
}

impl Back {
    /// Whether metal closes the seat behind the stone.
    pub fn closed(self) -> bool {
        self != Back::Open
    }
}

/// A setting: its kind and its measures, mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    /// Its kind.
    pub kind: Kind,
    /// The collar's wall, mm.
    pub wall_mm: f64,
    /// How far the collar stands over the girdle's top, mm.
    pub over_mm: f64,
    /// The gap between the stone and its seat, mm.
    pub clearance_mm: f64,
    /// How high the girdle's underside stands over the face, mm.
    pub lift_mm: f64,
    /// Open or closed behind the stone.
    pub back: Back,
    /// How many prongs (none but for prongs).
    pub prongs: usize,
    /// A prong's diameter, mm.
    pub prong_mm: f64,
    /// How a prong ends (round but for prongs given claws).
    pub tip: Tip,
}

/// The keys a setting takes, with their ranges: (key, low, high, what).
pub const SETTING_PARAMETERS: &[(&str, f64, f64, &str)] = &[
    ("wall_mm", 0.3, 3.0, "the collar's wall, mm"),
    (
        "over_mm",
        0.0,
        5.0,
        "how far the collar stands over the girdle, mm",
    ),
    (
        "clearance_mm",
        0.0,
        0.3,
        "the gap between the stone and its seat, mm",
    ),
    (
        "lift_mm",
        0.0,
        10.0,
        "how high the girdle's underside stands over the face, mm",
    ),
    ("prongs", 2.0, 8.0, "how many prongs, a whole number"),
    ("prong_mm", 0.3, 3.0, "a prong's diameter, mm"),
    (
        "depth_mm",
        0.0,
        2.0,
        "how far the girdle's top lies under the face, mm",
    ),
];

/// A flush setting's lip: how far its opening is drawn in over the girdle, mm.
const FLUSH_LIP_MM: f64 = 0.1;

impl Setting {
    /// A bezel for `stone`, in the measures a setter would take unless given: a 0.6 mm
    /// wall standing over the girdle by a third of the crown (0.15 to 0.8 mm), 0.05 mm of
    /// clearance, the girdle lifted half its pavilion over the face (a flat back 0.4 mm,
    /// over a floor), open behind a faceted stone and closed behind a flat one.
    pub fn bezel(stone: &Stone) -> Setting {
        let flat = stone.pavilion_mm() == 0.0;
        Setting {
            kind: Kind::Bezel,
            wall_mm: 0.6,
            over_mm: (stone.crown_mm() / 3.0).clamp(0.15, 0.8),
            clearance_mm: 0.05,
            lift_mm: if flat { 0.4 } else { 0.5 * stone.pavilion_mm() },
            back: if flat { Back::Closed } else { Back::Open },
            prongs: 0,
            prong_mm: 0.0,
            tip: Tip::Round,
        }
    }

    /// Prongs for `stone` (a faceted or domed one), as a setter would make them unless
    /// given: four, each an eighth of the stone's width across (0.5 to 1.6 mm), their tips
    /// a third of the crown up over the girdle, the girdle lifted half its pavilion over
    /// the face, a light hole behind.
    pub fn prongs(stone: &Stone) -> Setting {
        Setting {
            kind: Kind::Prongs,
            wall_mm: 0.0,
            over_mm: stone.crown_mm() / 3.0,
            clearance_mm: 0.05,
            lift_mm: 0.5 * stone.pavilion_mm(),
            back: Back::Open,
            prongs: 4,
            prong_mm: (0.125 * stone.width_mm.min(stone.length_mm)).clamp(0.5, 1.6),
            tip: Tip::Round,
        }
    }

    /// A flush setting for `stone`: its girdle's top 0.15 mm under the face, 0.05 mm of
    /// clearance, a light hole behind.
    pub fn flush(stone: &Stone) -> Setting {
        Setting {
            kind: Kind::Flush,
            wall_mm: 0.0,
            over_mm: 0.0,
            clearance_mm: 0.05,
            lift_mm: -(stone.girdle_mm() + 0.15),
            back: Back::Open,
            prongs: 0,
            prong_mm: 0.0,
            tip: Tip::Round,
        }
    }

    /// A pavé stone's setting: its girdle's top 0.05 mm under the face, 0.05 mm of
    /// clearance, a light hole behind; its beads are its pattern's ([`crate::stone::pave`]).
    pub fn pave(stone: &Stone) -> Setting {
        Setting {
            kind: Kind::Pave,
            lift_mm: -(stone.girdle_mm() + 0.05),
            ..Setting::flush(stone)
        }
    }

    /// A channel for `stone`: rails as thick as a bezel's wall standing a third of the
    /// crown over the girdle, 0.05 mm of clearance, the girdle lifted half its pavilion
    /// over the face, a light hole behind.
    pub fn channel(stone: &Stone) -> Setting {
        Setting {
            kind: Kind::Channel,
            ..Setting::bezel(stone)
        }
    }

    /// How far a channel's rails reach in over the girdle, mm: a tenth of the stone's
    /// narrower side, 0.1 to 0.2 mm.
    pub fn lip_mm(stone: &Stone) -> f64 {
        (0.1 * stone.width_mm.min(stone.length_mm)).clamp(0.1, 0.2)
    }

    /// How far the girdle's top lies under the face (a flush or pavé stone's), mm; 0 for
    /// a stone standing over it.
    pub fn depth_mm(&self, stone: &Stone) -> f64 {
        (-self.lift_mm - stone.girdle_mm()).max(0.0)
    }

    /// How far the setting's metal reaches out past the girdle, mm.
    pub fn outset_mm(&self) -> f64 {
        match self.kind {
            Kind::Prongs => self.clearance_mm + 0.75 * self.prong_mm,
            Kind::Flush | Kind::Pave => self.clearance_mm,
            Kind::Channel => self.wall_mm,
            _ => self.clearance_mm + self.wall_mm,
        }
    }

    /// A kundan's cup for `stone` (a flat one): a 0.6 mm wall, 0.05 mm of room round the
    /// stone and under it (the foil lies behind it), the lip up three quarters of its
    /// bevel, the stone 0.3 mm over the face, closed behind.
    pub fn kundan(stone: &Stone) -> Setting {
        Setting {
            kind: Kind::Kundan,
            wall_mm: 0.6,
            over_mm: 0.75 * stone.crown_mm(),
            clearance_mm: 0.05,
            lift_mm: 0.3,
            back: Back::Closed,
            prongs: 0,
            prong_mm: 0.0,
            tip: Tip::Round,
        }
    }

    /// The same with `key` (one of [`SETTING_PARAMETERS`]) set to `value`, for `stone`.
    pub fn with(mut self, key: &str, value: f64, stone: &Stone) -> Result<Setting, StoneError> {
        let &(_, low, high, what) =
            SETTING_PARAMETERS
                .iter()
                .find(|p| p.0 == key)
                .ok_or_else(|| StoneError::Range {
                    key: format!("setting.{key}"),
                    value: shown(value),
                    what: "not a setting key (wall_mm, over_mm, clearance_mm, lift_mm, depth_mm)",
                    low: 0.0,
                    high: 0.0,
                })?;
        in_range(&format!("setting.{key}"), value, what, (low, high))?;
        match key {
            "wall_mm" => self.wall_mm = value,
            "over_mm" => {
                let crown = stone.crown_mm();
                if value > crown {
                    return Err(StoneError::Setting {
                        key: "setting.over_mm".into(),
                        value: shown(value),
                        why: format!(
                            "the collar would stand over the whole of the stone's {} mm crown and hide it; at most {}",
                            shown(crown),
                            shown(crown)
                        ),
                    });
                }
                self.over_mm = value
            }
            "clearance_mm" => self.clearance_mm = value,
            "prongs" if value.fract() != 0.0 => {
                return Err(StoneError::Setting {
                    key: "setting.prongs".into(),
                    value: shown(value),
                    why: "how many prongs: a whole number from 2 to 8".into(),
                })
            }
            "prongs" => self.prongs = value as usize,
            "prong_mm" => self.prong_mm = value,
            "depth_mm" => self.lift_mm = -(stone.girdle_mm() + value),
            _ => self.lift_mm = value,
        }
        Ok(self)
    }
}

/// A stone and its setting: what a `set` pattern places.
#[derive(Clone, Debug, PartialEq)]
pub struct Set {
    /// The stone.
    pub stone: Stone,
    /// Its setting.
    pub setting: Setting,
    /// Where the design wrote it (`pattern[2]`, `cluster[0].centre`), for messages.
    pub written: String,
}

/// What a set stone makes, in its own frame (z up from the girdle's middle).
#[derive(Clone, Debug)]
pub struct SetBodies {
    /// The stone.
    pub stone: Mesh,
    /// The metal joined to the piece: the collar, solid (the seat hollows it).
    pub metal: Vec<Mesh>,
    /// What is cut from the piece and the collar: the seat, the light hole.
    pub cut: Vec<Mesh>,
}

impl Set {
    /// The height of the face under the stone in its frame (negative: below the girdle).
    pub fn face_z(&self) -> f64 {
        -(0.5 * self.stone.girdle_mm() + self.setting.lift_mm)
    }

    /// How far the setting reaches from the stone's centre on the face: the collar's
    /// outline, its girdle grown by the clearance and the wall.
    pub fn reach_mm(&self) -> f64 {
        0.5 * self.stone.width_mm.max(self.stone.length_mm) + self.setting.outset_mm()
    }

    /// What must lie on the piece: the stone's girdle with its clearance, about its
    /// centre (its up along +y). A setting may reach past the piece's edge as a head
    /// stands wider than its shank.
    pub fn footprint(&self, tol: Tolerance) -> Vec<DVec2> {
        grown(&self.girdle(tol), self.setting.clearance_mm, tol)
    }

    fn girdle(&self, tol: Tolerance) -> Vec<DVec2> {
        self.stone.girdle(tol)
    }

    /// A flat stone's (a kundan's, a polki's, of any outline) or a cabochon's of a unit's
    /// outline collar, seat and light hole: slabs over its outline grown by the clearance
    /// and the wall, and the stone itself grown by the clearance every way (its outline
    /// out, its back down, its bevel and table or its dome up), a table's opening over it.
    fn flat_bodies(
        &self,
        stone: Mesh,
        sink_mm: f64,
        through_mm: f64,
        tol: Tolerance,
    ) -> Result<SetBodies, StoneError> {
        let st = &self.stone;
        let set = &self.setting;
        let (c, half, crown) = (set.clearance_mm, 0.5 * st.girdle_mm(), st.crown_mm());
        let top = half + set.over_mm;
        let g = self.girdle(tol);
        let failed = || StoneError::Impossible {
            cut: st.cut.name,
            width: shown(st.width_mm),
            length: shown(st.length_mm),
            why: "its setting's outline crosses itself".into(),
        };
        let largest = |by: f64| {
            super::flat::offset(&g, by, tol)
                .into_iter()
                .next()
                .ok_or_else(failed)
        };
        let collar = super::flat::slab(&largest(c + set.wall_mm)?, self.face_z() - sink_mm, top)
            .ok_or_else(failed)?;
        let mut cut = Vec::new();
        if st.cut.style == Style::Cabochon {
            // A domed stone: the seat its dome grown by the clearance, the collar's lip
            // following it; no opening, the dome rising out of the seat.
            cut.push(super::flat::domed(&g, -half, half, crown, c, tol).ok_or_else(failed)?);
        } else {
            let table = super::flat::offset(&g, c - st.bevel_mm(), tol);
            cut.push(
                super::flat::bevelled(&largest(c)?, &table, -half - c, half + c, half + crown + c)
                    .ok_or_else(failed)?,
            );
            for ring in &table {
                cut.push(
                    super::flat::slab(ring, half + crown, top.max(half + crown + c) + 1.0)
                        .ok_or_else(failed)?,
                );
            }
        }
        if set.back == Back::Enamel {
            // Up to the cup's floor, a wall under the seat, and never up out of the face.
            let floor = (-half - c - set.wall_mm).min(self.face_z() - 0.1);
            cut.push(
                super::flat::slab(&largest(c)?, self.face_z() - through_mm, floor)
                    .ok_or_else(failed)?,
            );
        }
        if set.back == Back::Open {
            // Under the table, or the middle of a dome.
            let inset = if st.cut.style == Style::Cabochon {
                0.2 * st.width_mm.min(st.length_mm)
            } else {
                st.bevel_mm() + 0.2
            };
            for ring in super::flat::offset(&g, -inset, tol) {
                cut.push(
                    super::flat::slab(&ring, self.face_z() - through_mm, 0.0).ok_or_else(failed)?,
                );
            }
        }
        Ok(SetBodies {
            stone,
            metal: vec![collar],
            cut,
        })
    }

    /// The stone, its collar reaching `sink_mm` below the face (into the piece, however
    /// it curves under the collar), its seat and light hole (through `through_mm` below
    /// the face), in the stone's frame.
    pub fn bodies(
        &self,
        sink_mm: f64,
        through_mm: f64,
        tol: Tolerance,
    ) -> Result<SetBodies, StoneError> {
        let stone = self.stone.mesh(tol)?;
        if self.stone.cut.style == Style::Flat || self.stone.outline.is_some() {
            return self.flat_bodies(stone, sink_mm, through_mm, tol);
        }
        let st = &self.stone;
        let set = &self.setting;
        let g = self.girdle(tol);
        let c = set.clearance_mm;
        let half = 0.5 * st.girdle_mm();
        let top = half + set.over_mm;
        let face = self.face_z();
        let (seat, opening, low) = seat(&stone, st, &g, c);
        // Prongs hold the stone over its crown: no opening over the girdle, the seat alone
        // cut from them, their tips taking the crown's shape.
        let (metal, mut cut) = match set.kind {
            Kind::Prongs => (
                super::prongs::metal(self, &g, &seat, sink_mm, tol),
                vec![seat],
            ),
            // Sunk: no collar. A flush stone's opening is its girdle drawn in by the lip,
            // up out of the face; a pavé stone's is its seat's girdle up to the face,
            // where its beads stand over it (the seat alone cut from them, as from a
            // claw).
            Kind::Flush => {
                let lip = inset(&g, FLUSH_LIP_MM, tol);
                (
                    Vec::new(),
                    vec![seat, prism(&lip, low, face + st.crown_mm() + 1.0)],
                )
            }
            Kind::Pave => (Vec::new(), vec![seat, prism(&opening, low, face)]),
            // A channel's rails are its row's, made by the bodies stage; the seat's groove
            // is cut in them.
            Kind::Channel => (Vec::new(), vec![seat]),
            _ => {
                let collar = prism(&grown(&g, c + set.wall_mm, tol), face - sink_mm, top);
                (vec![collar], vec![seat, prism(&opening, low, top + 1.0)])
            }
        };
        let bottom = -half - st.pavilion_mm();
        if set.back == Back::Open {
            let hole: Vec<DVec2> = g.iter().map(|&p| p * light_share(st)).collect();
            let depth = if st.pavilion_mm() > 0.0 {
                bottom + 0.5 * st.pavilion_mm()
            } else {
                -half
            };
            cut.push(prism(&hole, face - through_mm, depth));
        }
        Ok(SetBodies { stone, metal, cut })
    }
}

/// The seat of `stone` (`mesh`, its girdle `g`) `c` mm off it: the stone grown by `c`
/// every way where its girdle is convex ([`super::seat::grown_convex`]), else grown about the
/// middle of its depth until every facet stands `c` off (a facet's plane moves out by the
/// growth times its distance from that point); with the girdle's opening over it, as
/// wide as the seat's girdle, and how low that opening reaches.
fn seat(mesh: &Mesh, stone: &Stone, g: &[DVec2], c: f64) -> (Mesh, Vec<DVec2>, f64) {
    let half = 0.5 * stone.girdle_mm();
    let n = g.len();
    let convex = (0..n).all(|i| {
        let (a, b, c) = (g[i], g[(i + 1) % n], g[(i + 2) % n]);
        (b - a).perp_dot(c - b) >= -1e-12
    });
    if let Some(seat) = convex.then(|| super::seat::grown_convex(mesh, c)).flatten() {
        return (seat, mitred(g, c), -half);
    }
    let mid = DVec3::new(0.0, 0.0, 0.5 * (stone.crown_mm() - stone.pavilion_mm()));
    let nearest = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            let n = (b - a).cross(c - a);
            let len = n.length();
            if len > 0.0 {
                n.dot(a - mid) / len
            } else {
                f64::INFINITY
            }
        })
        .fold(f64::INFINITY, f64::min);
    let grow = 1.0 + c / nearest.max(1e-3);
    let mut seat = mesh.clone();
    for v in &mut seat.vertices {
        *v = mid + (*v - mid) * grow;
    }
    let opening = g.iter().map(|&p| p * grow).collect();
    (seat, opening, mid.z + (-half - mid.z) * grow)
}

/// `ring` (counter-clockwise, convex) with each edge moved out by `by` and the moved
/// edges' lines meeting again: the section of a convex stone grown by `by` every way.
fn mitred(ring: &[DVec2], by: f64) -> Vec<DVec2> {
    let n = ring.len();
    let line = |i: usize| {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let out = (b - a).perp().normalize_or_zero() * -1.0;
        (a + out * by, b - a)
    };
    (0..n)
        .map(|i| {
            let ((p, u), (q, w)) = (line((i + n - 1) % n), line(i));
            let det = u.perp_dot(w);
            if det.abs() < 1e-12 {
                q
            } else {
                p + u * ((q - p).perp_dot(w) / det)
            }
        })
        .collect()
}

/// The light hole's outline: the girdle drawn in to this share of itself.
fn light_share(stone: &Stone) -> f64 {
    match stone.cut.style {
        Style::Brilliant | Style::Step => 0.45,
        _ => 0.6,
    }
}

/// `ring` (counter-clockwise, star-shaped about the origin) grown outward by `by` mm,
/// its corners rounded to `tol`.
pub(super) fn grown(ring: &[DVec2], by: f64, tol: Tolerance) -> Vec<DVec2> {
    if by <= 0.0 {
        return ring.to_vec();
    }
    super::flat::offset(ring, by, tol)
        .into_iter()
        .next()
        .unwrap_or_else(|| ring.to_vec())
}

/// `ring` (counter-clockwise, star-shaped about the origin) drawn in by `by` mm, or
/// shrunk about the origin where an offset would leave nothing.
fn inset(ring: &[DVec2], by: f64, tol: Tolerance) -> Vec<DVec2> {
    super::flat::offset(ring, -by, tol)
        .into_iter()
        .next()
        .unwrap_or_else(|| ring.iter().map(|&p| p * 0.9).collect())
}

/// The closed prism over `ring` (counter-clockwise, star-shaped about the origin) from
/// `z0` up to `z1`: its caps fanned from the origin.
pub(crate) fn prism(ring: &[DVec2], z0: f64, z1: f64) -> Mesh {
    let lower: Vec<DVec3> = ring.iter().map(|p| p.extend(z0)).collect();
    let upper: Vec<DVec3> = ring.iter().map(|p| p.extend(z1)).collect();
    capped(
        DVec3::new(0.0, 0.0, z0),
        &lower,
        DVec3::new(0.0, 0.0, z1),
        &upper,
    )
}

/// The closed solid between two rings of as many points (`upper` over `lower`, both
/// counter-clockwise seen from above it), each capped by a fan from its centre.
pub(crate) fn capped(low: DVec3, lower: &[DVec3], high: DVec3, upper: &[DVec3]) -> Mesh {
    let n = lower.len() as u32;
    let mut m = Mesh::default();
    m.vertices.push(low);
    m.vertices.push(high);
    m.vertices.extend_from_slice(lower);
    m.vertices.extend_from_slice(upper);
    let (lo, hi) = (2, 2 + n);
    for i in 0..n {
        let j = (i + 1) % n;
        m.triangles.push([0, lo + j, lo + i]);
        m.triangles.push([1, hi + i, hi + j]);
        m.triangles.push([lo + i, lo + j, hi + j]);
        m.triangles.push([lo + i, hi + j, hi + i]);
    }
    m
}

#[cfg(test)]
mod tests;
