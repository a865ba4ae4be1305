//! Stones: the library of cuts (round brilliant to kundan), each an exact closed
//! polyhedron at a given size with its standard proportions, and the materials they are
//! cut from, for their weight in carats (issue 25; settings and placement come on top).
//!
//! A stone stands on its girdle's middle (z = 0), its crown up (+z), its table level; its
//! girdle is a star-shaped outline ([`girdle`]). Every surface above and below the girdle
//! is a height over that outline, so the solid is closed and embedded by construction;
//! the checker judges it like any other.
//!
//! Uses `geom`, `mesh`.

use glam::DVec3;

use crate::geom::Tolerance;
use crate::mesh::Mesh;

mod facets;
mod flat;
mod girdle;
mod material;
pub mod pave;
mod prongs;
pub mod report;
mod seat;
mod setting;

use facets::Builder;
pub use girdle::Shape;
pub use material::{carats, material, Material, CARAT_G, DENSITY_RANGE, MATERIALS};
pub use setting::{Back, Kind, Set, SetBodies, Setting, Tip, SETTING_PARAMETERS};

/// How a stone is faceted above and below its girdle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    /// A brilliant: a table, eight star, eight bezel (kite) and upper girdle facets on
    /// the crown; eight pavilion mains and lower girdle facets to a point culet.
    Brilliant,
    /// A step cut: rings of facets parallel to the girdle, three on the crown, three on
    /// the pavilion.
    Step,
    /// A smooth dome on a flat back.
    Cabochon,
    /// A rose: triangular facets rising to a point, on a flat back.
    Rose,
    /// A flat table with a narrow bevel round it, on a flat back: polki (flat uncut
    /// diamond) and kundan (foiled glass) alike, which differ in their material.
    Flat,
}

/// A cut in the library: its name, faceting, girdle, proportions and material by default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cut {
    /// How a design names it (`cut = "round"`).
    pub name: &'static str,
    /// What a jeweller calls it.
    pub title: &'static str,
    /// How it is faceted.
    pub style: Style,
    /// Its girdle's shape.
    pub shape: Shape,
    /// Length over width when only a width is given.
    pub ratio: f64,
    /// Its proportions unless given.
    pub proportions: Proportions,
    /// Its material unless given (a material key).
    pub material: &'static str,
}

/// A stone's proportions, as fractions of its girdle's width (the smaller side) and
/// angles in degrees: what a cutter sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Proportions {
    /// The table's width over the girdle's (brilliant, step and flat cuts).
    pub table: f64,
    /// The crown's angle to the girdle's plane, degrees (brilliant, step; a flat cut's
    /// bevel).
    pub crown_deg: f64,
    /// The pavilion's angle to the girdle's plane, degrees (brilliant, step).
    pub pavilion_deg: f64,
    /// The girdle's thickness over its width (for a cabochon, rose or flat cut: the
    /// upright wall above the flat back).
    pub girdle: f64,
    /// A cabochon's or rose's height above its girdle, or a flat cut's whole thickness,
    /// over its width.
    pub height: f64,
}

/// The parameters a design may set on a stone, with their ranges: (key, low, high, what).
pub const PARAMETERS: &[(&str, f64, f64, &str)] = &[
    ("table", 0.3, 0.95, "the table's width over the girdle's"),
    (
        "crown_deg",
        10.0,
        50.0,
        "the crown's (a flat cut's bevel's) angle, degrees",
    ),
    ("pavilion_deg", 30.0, 55.0, "the pavilion's angle, degrees"),
    (
        "girdle",
        0.005,
        0.15,
        "the girdle's thickness over its width",
    ),
    (
        "height",
        0.1,
        0.8,
        "a cabochon's or rose's height, or a flat cut's thickness, over its width",
    ),
];

/// The least gap between two stones a setter can work with, mm.
pub const MIN_GAP_MM: f64 = 0.15;

/// Sizes a stone's girdle may take, mm: a 0.5 mm melee to a 40 mm centre stone.
pub const SIZE_RANGE_MM: (f64, f64) = (0.5, 40.0);

/// Tolkowsky's table and angles, and the medium girdle (3% of the width) stones are cut
/// with in the trade (his own was a knife's edge): so a 6.5 mm round weighs the trade's
/// carat, and a 5 mm one its 0.46.
const TOLKOWSKY: Proportions = Proportions {
    table: 0.53,
    crown_deg: 34.5,
    pavilion_deg: 40.75,
    girdle: 0.03,
    height: 0.0,
};

const STEP: Proportions = Proportions {
    table: 0.6,
    crown_deg: 36.0,
    pavilion_deg: 42.0,
    girdle: 0.02,
    height: 0.0,
};

const FLAT: Proportions = Proportions {
    table: 0.85,
    crown_deg: 25.0,
    pavilion_deg: 0.0,
    girdle: 0.0,
    height: 0.25,
};

/// Every cut a design may name.
pub const CUTS: &[Cut] = &[
    Cut {
        name: "round",
        title: "round brilliant",
        style: Style::Brilliant,
        shape: Shape::Round,
        ratio: 1.0,
        proportions: TOLKOWSKY,
        material: "diamond",
    },
    Cut {
        name: "oval",
        title: "oval brilliant",
        style: Style::Brilliant,
        shape: Shape::Oval,
        ratio: 1.4,
        proportions: TOLKOWSKY,
        material: "diamond",
    },
    Cut {
        name: "pear",
        title: "pear brilliant",
        style: Style::Brilliant,
        shape: Shape::Pear,
        ratio: 1.6,
        proportions: TOLKOWSKY,
        material: "diamond",
    },
    Cut {
        name: "marquise",
        title: "marquise brilliant",
        style: Style::Brilliant,
        shape: Shape::Marquise,
        ratio: 2.0,
        proportions: TOLKOWSKY,
        material: "diamond",
    },
    Cut {
        name: "princess",
        title: "princess (square brilliant)",
        style: Style::Brilliant,
        shape: Shape::Rectangle,
        ratio: 1.0,
        proportions: Proportions {
            table: 0.7,
            ..TOLKOWSKY
        },
        material: "diamond",
    },
    Cut {
        name: "emerald",
        title: "emerald (step, cut corners)",
        style: Style::Step,
        shape: Shape::Octagon { corner: 0.15 },
        ratio: 1.4,
        proportions: STEP,
        material: "emerald",
    },
    Cut {
        name: "cushion",
        title: "cushion brilliant",
        style: Style::Brilliant,
        shape: Shape::Cushion,
        ratio: 1.0,
        proportions: Proportions {
            table: 0.6,
            ..TOLKOWSKY
        },
        material: "diamond",
    },
    Cut {
        name: "heart",
        title: "heart brilliant",
        style: Style::Brilliant,
        shape: Shape::Heart,
        ratio: 1.0,
        proportions: Proportions {
            table: 0.56,
            ..TOLKOWSKY
        },
        material: "diamond",
    },
    Cut {
        name: "trillion",
        title: "trillion brilliant",
        style: Style::Brilliant,
        shape: Shape::Trillion { corner: 0.08 },
        ratio: 0.87,
        proportions: Proportions {
            table: 0.6,
            ..TOLKOWSKY
        },
        material: "diamond",
    },
    Cut {
        name: "baguette",
        title: "baguette (step)",
        style: Style::Step,
        shape: Shape::Rectangle,
        ratio: 2.5,
        proportions: Proportions {
            table: 0.65,
            ..STEP
        },
        material: "diamond",
    },
    Cut {
        name: "cabochon",
        title: "round cabochon",
        style: Style::Cabochon,
        shape: Shape::Round,
        ratio: 1.0,
        proportions: Proportions {
            girdle: 0.05,
            height: 0.4,
            ..FLAT
        },
        material: "ruby",
    },
    Cut {
        name: "oval-cabochon",
        title: "oval cabochon",
        style: Style::Cabochon,
        shape: Shape::Oval,
        ratio: 1.35,
        proportions: Proportions {
            girdle: 0.05,
            height: 0.35,
            ..FLAT
        },
        material: "emerald",
    },
    Cut {
        name: "rose",
        title: "rose cut",
        style: Style::Rose,
        shape: Shape::Round,
        ratio: 1.0,
        proportions: Proportions {
            girdle: 0.04,
            height: 0.35,
            ..FLAT
        },
        material: "diamond",
    },
    Cut {
        name: "polki",
        title: "polki (flat uncut diamond)",
        style: Style::Flat,
        shape: Shape::Round,
        ratio: 1.0,
        proportions: Proportions {
            table: 0.8,
            crown_deg: 30.0,
            height: 0.18,
            ..FLAT
        },
        material: "diamond",
    },
    Cut {
        name: "kundan",
        title: "kundan (flat foiled stone)",
        style: Style::Flat,
        shape: Shape::Round,
        ratio: 1.0,
        proportions: FLAT,
        material: "kundan-glass",
    },
];

/// A stone as built into a piece: its body, what it is, where it stands.
#[derive(Clone, Debug)]
pub struct SetStone {
    /// Its closed mesh, placed.
    pub mesh: Mesh,
    /// The stone and its setting.
    pub set: std::sync::Arc<Set>,
    /// Its girdle's middle, mm (as designed, before any shrinkage scale).
    pub centre: DVec3,
    /// The pattern that placed it.
    pub pattern: usize,
    /// Its size over the stone's own (a bubble's stone is sized to its bubble).
    pub scale: f64,
    /// Its crown's way: the face's normal under it.
    pub up: DVec3,
}

/// The cut named `name`.
pub fn cut(name: &str) -> Option<&'static Cut> {
    CUTS.iter().find(|c| c.name == name)
}

/// A stone: a cut at a size, its proportions and material.
#[derive(Clone, Debug, PartialEq)]
pub struct Stone {
    /// Its cut.
    pub cut: Cut,
    /// Its girdle's width (along x), mm.
    pub width_mm: f64,
    /// Its girdle's length (along y), mm.
    pub length_mm: f64,
    /// Its proportions.
    pub proportions: Proportions,
    /// Its density, g/cm³.
    pub density: f64,
    /// Its material (none for a density of its own).
    pub material: Option<&'static Material>,
    /// A flat stone's or cabochon's own outline (a unit's: a jau kundan), counter-clockwise
    /// about its centre, instead of its cut's girdle; with the unit's name.
    pub outline: Option<(String, std::sync::Arc<Vec<glam::DVec2>>)>,
}

/// A stone that cannot be made as asked: what was wrong, and what is allowed.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum StoneError {
    /// A cut the library has not.
    #[error("unknown stone cut \"{0}\" (cuts: {list})", list = CUTS.iter().map(|c| c.name).collect::<Vec<_>>().join(", "))]
    UnknownCut(String),
    /// A material the library has not.
    #[error("unknown stone material \"{0}\" (materials: {list}; or give its own density)", list = MATERIALS.iter().map(|m| m.key).collect::<Vec<_>>().join(", "))]
    UnknownMaterial(String),
    /// A number out of its range.
    #[error("stone {key} = {value} is out of range: {what}, {low} to {high}")]
    Range {
        /// The key.
        key: String,
        /// The value given, as written.
        value: String,
        /// What it is.
        what: &'static str,
        /// Its least.
        low: f64,
        /// Its greatest.
        high: f64,
    },
    /// A setting's measure that does not suit its stone.
    #[error("{key} = {value}: {why}")]
    Setting {
        /// The key (`setting.over_mm`).
        key: String,
        /// The value given, as written.
        value: String,
        /// Why, and what is allowed.
        why: String,
    },
    /// The proportions leave no stone (a table wider than its girdle, say).
    #[error("a {cut} of {width} × {length} mm cannot be cut with these proportions: {why}")]
    Impossible {
        /// The cut's name.
        cut: &'static str,
        /// Width, mm, as written.
        width: String,
        /// Length, mm, as written.
        length: String,
        /// Why.
        why: String,
    },
}

/// A number as a user reads it: at most four decimals, no trailing zeros.
pub fn shown(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

pub(crate) fn in_range(
    key: &str,
    value: f64,
    what: &'static str,
    (low, high): (f64, f64),
) -> Result<(), StoneError> {
    if value.is_finite() && (low..=high).contains(&value) {
        Ok(())
    } else {
        Err(StoneError::Range {
            key: key.to_string(),
            value: if value.is_finite() {
                shown(value)
            } else {
                format!("{value}")
            },
            what,
            low,
            high,
        })
    }
}

impl Stone {
    /// The cut `name` of girdle `width_mm` (and `length_mm`, or the cut's own ratio), in
    /// its own proportions and material.
    pub fn new(name: &str, width_mm: f64, length_mm: Option<f64>) -> Result<Stone, StoneError> {
        let cut = *cut(name).ok_or_else(|| StoneError::UnknownCut(name.to_string()))?;
        in_range("size_mm", width_mm, "the girdle's width, mm", SIZE_RANGE_MM)?;
        let length_mm = match (cut.shape, length_mm) {
            (Shape::Round, _) => width_mm,
            (_, Some(l)) => {
                in_range("size_mm", l, "the girdle's length, mm", SIZE_RANGE_MM)?;
                l
            }
            (_, None) => width_mm * cut.ratio,
        };
        let made_of = material(cut.material);
        let density = made_of.map_or(3.52, |m| m.density);
        let stone = Stone {
            cut,
            width_mm,
            length_mm,
            proportions: cut.proportions,
            density,
            material: made_of,
            outline: None,
        };
        stone.possible()?;
        Ok(stone)
    }

    /// The same stone of `material`.
    pub fn of(mut self, key: &str) -> Result<Stone, StoneError> {
        let m = material(key).ok_or_else(|| StoneError::UnknownMaterial(key.to_string()))?;
        self.density = m.density;
        self.material = Some(m);
        Ok(self)
    }

    /// The same stone of a material of its own `density`, g/cm³.
    pub fn of_density(mut self, density: f64) -> Result<Stone, StoneError> {
        in_range(
            "density",
            density,
            "the stone's density, g/cm³",
            DENSITY_RANGE,
        )?;
        self.density = density;
        self.material = None;
        Ok(self)
    }

    /// The same flat stone (a kundan, a polki) or cabochon cut to `outline`
    /// (counter-clockwise about its centre, simple), the unit `name`'s: its width and
    /// length the outline's.
    pub fn cut_to(mut self, name: &str, outline: Vec<glam::DVec2>) -> Result<Stone, StoneError> {
        if !matches!(self.cut.style, Style::Flat | Style::Cabochon) {
            return Err(StoneError::Setting {
                key: "stone.unit".into(),
                value: format!("{name:?}"),
                why: format!(
                    "a unit's outline is cut as a kundan, a polki or a cabochon (cut = \"kundan\", \"polki\" or \"cabochon\"), not as a {}: give size_mm for a {}",
                    self.cut.name, self.cut.name
                ),
            });
        }
        // The outline as the 2D kernel leaves it (points repeated, or where it touches
        // itself at a cusp, made one), its largest part.
        let outline = flat::offset(&outline, 0.0, Tolerance::default())
            .into_iter()
            .next()
            .ok_or_else(|| StoneError::Setting {
                key: "stone.unit".into(),
                value: format!("{name:?}"),
                why: "its outline encloses nothing".into(),
            })?;
        let (lo, hi) = crate::geom::bounds(&outline);
        let size = hi - lo;
        in_range(
            "size_mm",
            size.x.min(size.y),
            "the outline's width, mm",
            SIZE_RANGE_MM,
        )?;
        self.width_mm = size.x;
        self.length_mm = size.y;
        self.outline = Some((name.to_string(), std::sync::Arc::new(outline)));
        self.possible()?;
        Ok(self)
    }

    /// Its girdle, the outline seen from above, counter-clockwise about its centre, its
    /// curves followed within `tol`.
    pub fn girdle(&self, tol: Tolerance) -> Vec<glam::DVec2> {
        match &self.outline {
            Some((_, o)) => o.to_vec(),
            None => self.cut.shape.points(self.width_mm, self.length_mm, tol),
        }
    }

    /// The width of a flat stone's bevel, from its girdle in to its table, mm.
    pub fn bevel_mm(&self) -> f64 {
        0.5 * (1.0 - self.proportions.table) * self.width()
    }

    /// Its colour in a picture: its material's (a stone of its own density, a clear one).
    pub fn colour(&self) -> [u8; 3] {
        self.material.map_or([232, 236, 240], |m| m.colour)
    }

    /// Whether it is cut in facets (a cabochon is smooth).
    pub fn faceted(&self) -> bool {
        self.cut.style != Style::Cabochon
    }

    /// The same stone with parameter `key` (one of [`PARAMETERS`]) set to `value`.
    pub fn with(mut self, key: &str, value: f64) -> Result<Stone, StoneError> {
        let &(_, low, high, what) =
            PARAMETERS
                .iter()
                .find(|p| p.0 == key)
                .ok_or_else(|| StoneError::Range {
                    key: key.to_string(),
                    value: shown(value),
                    what: "not a stone parameter (table, crown_deg, pavilion_deg, girdle, height)",
                    low: 0.0,
                    high: 0.0,
                })?;
        in_range(key, value, what, (low, high))?;
        let p = &mut self.proportions;
        match key {
            "table" => p.table = value,
            "crown_deg" => p.crown_deg = value,
            "pavilion_deg" => p.pavilion_deg = value,
            "girdle" => p.girdle = value,
            _ => p.height = value,
        }
        self.possible()?;
        Ok(self)
    }

    /// Refuses proportions that leave no stone.
    fn possible(&self) -> Result<(), StoneError> {
        let p = &self.proportions;
        let why = match self.cut.style {
            Style::Flat if p.table >= 1.0 => Some("the table must be narrower than the girdle"),
            Style::Flat if self.bevel_height() >= p.height * self.width() => {
                Some("the bevel is as deep as the stone: a wider table, a lower crown_deg or a greater height")
            }
            _ => None,
        };
        match why {
            Some(why) => Err(StoneError::Impossible {
                cut: self.cut.name,
                width: shown(self.width_mm),
                length: shown(self.length_mm),
                why: why.to_string(),
            }),
            None => Ok(()),
        }
    }

    /// The smaller of the girdle's sides, mm: what the proportions are fractions of.
    fn width(&self) -> f64 {
        self.width_mm.min(self.length_mm)
    }

    /// A flat cut's bevel's height, mm.
    fn bevel_height(&self) -> f64 {
        let p = &self.proportions;
        0.5 * (1.0 - p.table) * self.width() * p.crown_deg.to_radians().tan()
    }

    /// The stone's crown height over its girdle, mm.
    pub fn crown_mm(&self) -> f64 {
        let p = &self.proportions;
        let w = self.width();
        match self.cut.style {
            Style::Brilliant | Style::Step => {
                0.5 * (1.0 - p.table) * w * p.crown_deg.to_radians().tan()
            }
            Style::Cabochon | Style::Rose => p.height * w,
            Style::Flat => self.bevel_height(),
        }
    }

    /// The pavilion's depth under the girdle, mm (zero for a flat back).
    pub fn pavilion_mm(&self) -> f64 {
        match self.cut.style {
            Style::Brilliant | Style::Step => {
                0.5 * self.width() * self.proportions.pavilion_deg.to_radians().tan()
            }
            _ => 0.0,
        }
    }

    /// The girdle's (a flat-backed stone's upright wall's) thickness, mm.
    pub fn girdle_mm(&self) -> f64 {
        match self.cut.style {
            Style::Flat => self.proportions.height * self.width() - self.bevel_height(),
            _ => self.proportions.girdle * self.width(),
        }
    }

    /// The whole depth, table to culet (or back), mm.
    pub fn depth_mm(&self) -> f64 {
        self.crown_mm() + self.girdle_mm() + self.pavilion_mm()
    }

    /// The stone as a closed solid, its curves (a round girdle, a cabochon's dome)
    /// followed within `tol`; its girdle's middle at z = 0.
    pub fn mesh(&self, tol: Tolerance) -> Result<Mesh, StoneError> {
        let ring = self.girdle(tol);
        let impossible = |why: &str| StoneError::Impossible {
            cut: self.cut.name,
            width: shown(self.width_mm),
            length: shown(self.length_mm),
            why: why.to_string(),
        };
        if self.outline.is_some() && self.cut.style == Style::Cabochon {
            // A cabochon of a unit's outline: its dome rising from the girdle to the
            // points farthest in.
            let g = 0.5 * self.girdle_mm();
            return flat::domed(&ring, -g, g, self.crown_mm(), 0.0, tol)
                .ok_or_else(|| impossible("its outline encloses nothing"));
        }
        if self.outline.is_some() {
            // A flat stone of a unit's outline: its table the outline drawn in by the
            // bevel's width.
            let g = 0.5 * self.girdle_mm();
            let table = flat::offset(&ring, -self.bevel_mm(), tol);
            if table.is_empty() {
                return Err(impossible(
                    "its bevel leaves no table (the outline is nowhere twice the bevel's width across): a wider table",
                ));
            }
            return flat::bevelled(&ring, &table, -g, g, g + self.crown_mm())
                .ok_or_else(|| impossible("its outline crosses itself"));
        }
        let mains = match self.cut.style {
            Style::Rose => 6,
            _ => 8,
        };
        let (main, half) = girdle::ray_angles(mains);
        let angles: Vec<f64> = {
            let mut a: Vec<f64> = main.iter().chain(&half).copied().collect();
            a.sort_by(f64::total_cmp);
            a.dedup();
            a
        };
        let (ring, at) = girdle::with_rays(&ring, &angles)
            .ok_or_else(|| impossible("its girdle is not seen whole from its centre"))?;
        let find = |t: f64| at[angles.iter().position(|&a| a == t).unwrap_or(0)];
        let mains_at: Vec<usize> = main.iter().map(|&t| find(t)).collect();
        let halves_at: Vec<usize> = half.iter().map(|&t| find(t)).collect();
        let mut b = Builder::default();
        let g = 0.5 * self.girdle_mm();
        let top = b.ring(&ring, 1.0, g);
        let bottom = b.ring(&ring, 1.0, -g);
        b.band(&top, &bottom);
        let (crown, pavilion) = (self.crown_mm(), self.pavilion_mm());
        match self.cut.style {
            Style::Brilliant => {
                let p = &self.proportions;
                b.brilliant_crown(&ring, &top, &mains_at, &halves_at, p.table, g, crown);
                b.pointed(&ring, &bottom, &mains_at, &halves_at, 0.25, -g, -pavilion);
            }
            Style::Step => {
                let t = self.proportions.table;
                // Each step flatter than the one outside it: (the way in, the way up).
                let crown_steps: Vec<(f64, f64)> = [(0.35, 0.5), (0.7, 0.85), (1.0, 1.0)]
                    .iter()
                    .map(|&(k, h)| (1.0 - k * (1.0 - t), g + h * crown))
                    .collect();
                b.stepped(&ring, &top, &crown_steps, true);
                let pavilion_steps: Vec<(f64, f64)> =
                    [(0.4, 0.5), (0.7, 0.78), (0.9, 0.93), (1.0, 1.0)]
                        .iter()
                        .map(|&(k, h)| (1.0 - k, -g - h * pavilion))
                        .collect();
                b.stepped(&ring, &bottom, &pavilion_steps, false);
            }
            Style::Cabochon => {
                // An elliptic dome: at fraction f of the girdle, height √(1 − f²).
                let k = tol
                    .arc_segments(
                        0.5 * self.width_mm.max(self.length_mm),
                        std::f64::consts::FRAC_PI_2,
                    )
                    .max(6);
                let dome: Vec<(f64, f64)> = (1..=k)
                    .map(|i| {
                        let a = std::f64::consts::FRAC_PI_2 * i as f64 / k as f64;
                        (a.cos(), g + crown * a.sin())
                    })
                    .collect();
                b.stepped(&ring, &top, &dome, true);
                b.cap(&bottom, -g, false);
            }
            Style::Rose => {
                b.pointed(&ring, &top, &mains_at, &halves_at, 0.5, g, crown);
                b.cap(&bottom, -g, false);
            }
            Style::Flat => {
                b.stepped(&ring, &top, &[(self.proportions.table, g + crown)], true);
                b.cap(&bottom, -g, false);
            }
        }
        Ok(b.mesh)
    }

    /// Its volume, mm³ (of its polyhedron at `tol`).
    pub fn volume_mm3(&self, tol: Tolerance) -> Result<f64, StoneError> {
        Ok(self.mesh(tol)?.volume())
    }

    /// Its weight, carats.
    pub fn carats(&self, tol: Tolerance) -> Result<f64, StoneError> {
        Ok(carats(self.volume_mm3(tol)?, self.density))
    }
}

#[cfg(test)]
mod tests;
