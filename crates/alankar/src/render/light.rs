//! How a picture is lit and toned: the finish (each metal's colour at normal incidence,
//! Fresnel to white at grazing), the studio it reflects (ceiling, soft boxes, strip,
//! floor bounce; fixed to the camera), the backdrop, and linear light to sRGB with a soft
//! shoulder.

use glam::Vec3;

/// The surface finish a picture shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Finish {
    /// Yellow gold, by its carat (24, 22, 18, 14).
    Gold(u32),
    /// Rose gold.
    Rose,
    /// White gold, silver.
    Silver,
    /// Platinum.
    Platinum,
    /// Casting wax (not a metal: a matt blue-green).
    Wax,
    /// A stone of this body colour (sRGB) under a glassy reflection: faceted, each facet
    /// flat and showing its own part of the studio from inside, bright or dark; or smooth
    /// (a cabochon, a pearl).
    Gem {
        /// Its body colour, sRGB.
        colour: [u8; 3],
        /// Whether it is cut in facets (each drawn flat).
        faceted: bool,
    },
}

/// How a finish meets the light.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kind {
    /// A metal: the studio in reflection, tinted.
    Metal,
    /// A coloured dielectric (wax): diffuse colour under a faint reflection.
    Matt,
    /// A cut stone: light returned through each facet, coloured, under a reflection.
    Gem,
}

impl Finish {
    /// The finish of a metal key (`"22k"`, `"18k-rose"`, `"silver-925"`, …); yellow gold
    /// for one it does not know.
    pub fn of_metal(key: &str) -> Finish {
        let k = key.to_ascii_lowercase();
        if k.contains("rose") {
            Finish::Rose
        } else if k.contains("white") || k.contains("silver") || k.contains("925") {
            Finish::Silver
        } else if k.contains("platinum") {
            Finish::Platinum
        } else if k.contains("wax") {
            Finish::Wax
        } else if k.starts_with("24") {
            Finish::Gold(24)
        } else if k.starts_with("18") {
            Finish::Gold(18)
        } else if k.starts_with("14") {
            Finish::Gold(14)
        } else {
            Finish::Gold(22)
        }
    }

    /// A flat colour standing for the finish (a file's display colour), sRGB.
    pub fn display_colour(self) -> [u8; 3] {
        let (c, _) = self.base();
        let lit = match self {
            Finish::Wax => c * 2.0,
            Finish::Gem { .. } => c,
            _ => c * 0.85,
        };
        tone_flat(lit)
    }

    /// The angle within which neighbouring faces' normals are averaged, degrees: a
    /// metal's curved faces read smooth, a stone's facets each flat.
    pub(super) fn crease_deg(self) -> f64 {
        match self {
            Finish::Gem { faceted: true, .. } => 1.0,
            _ => 38.0,
        }
    }

    /// Reflectance at normal incidence (a stone's body colour), linear RGB, and how the
    /// finish meets the light.
    pub(super) fn base(self) -> (Vec3, Kind) {
        match self {
            Finish::Gold(24) => (Vec3::new(1.0, 0.60, 0.14), Kind::Metal),
            Finish::Gold(22) => (Vec3::new(1.0, 0.64, 0.19), Kind::Metal),
            Finish::Gold(18) => (Vec3::new(0.98, 0.70, 0.30), Kind::Metal),
            Finish::Gold(_) => (Vec3::new(0.95, 0.74, 0.40), Kind::Metal),
            Finish::Rose => (Vec3::new(0.97, 0.56, 0.42), Kind::Metal),
            Finish::Silver => (Vec3::new(0.95, 0.94, 0.91), Kind::Metal),
            Finish::Platinum => (Vec3::new(0.80, 0.78, 0.75), Kind::Metal),
            Finish::Wax => (Vec3::new(0.10, 0.32, 0.36), Kind::Matt),
            Finish::Gem { colour: c, .. } => (
                Vec3::new(linear(c[0]), linear(c[1]), linear(c[2])),
                Kind::Gem,
            ),
        }
    }
}

/// The backdrop: a soft grey gradient, lighter at the top.
pub(super) fn background(y: f32) -> Vec3 {
    let top = Vec3::new(0.86, 0.86, 0.87);
    let bottom = Vec3::new(0.62, 0.62, 0.64);
    top.lerp(bottom, y.clamp(0.0, 1.0))
}

pub(super) fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The studio, seen in direction `d` (camera space, y up, z towards the viewer): a bright
/// ceiling falling to a dark floor, a key and a fill soft box in front, a strip light
/// behind and a faint bounce from below.
pub(super) struct Studio {
    /// Each light: direction, cosines of its full and zero edges, power.
    lights: [(Vec3, f32, f32, f32); 4],
}

impl Studio {
    pub(super) fn new() -> Studio {
        let light = |d: Vec3, inner: f32, outer: f32, power: f32| {
            (
                d.normalize(),
                inner.to_radians().cos(),
                outer.to_radians().cos(),
                power,
            )
        };
        Studio {
            lights: [
                light(Vec3::new(-0.5, 0.7, 0.5), 12.0, 26.0, 5.0),
                light(Vec3::new(0.8, 0.2, 0.55), 9.0, 22.0, 2.4),
                light(Vec3::new(0.15, 0.45, -1.0), 16.0, 36.0, 3.0),
                light(Vec3::new(0.0, -0.3, 1.0), 20.0, 60.0, 0.35),
            ],
        }
    }

    pub(super) fn at(&self, d: Vec3) -> f32 {
        let mut l = 0.015 + 0.22 * smoothstep(-0.25, 0.9, d.y);
        for &(dir, inner, outer, power) in &self.lights {
            let c = d.dot(dir);
            if c > outer {
                l += power * smoothstep(outer, inner, c);
            }
        }
        l
    }

    /// The colour of a surface of normal `n` (camera space) seen along +z.
    pub(super) fn shade(&self, n: Vec3, f0: Vec3, kind: Kind) -> Vec3 {
        let cos = n.z.max(0.0);
        // Reflection of the view direction (0, 0, 1).
        let r = Vec3::new(2.0 * cos * n.x, 2.0 * cos * n.y, 2.0 * cos * n.z - 1.0);
        let fresnel = |f: Vec3| f + (Vec3::ONE - f) * (1.0 - cos).powi(5);
        let spec = self.at(r);
        // The studio seen by the surface round its normal (a broad, soft term).
        let diffuse = 0.5 * self.at(n) + 0.25 * self.at(Vec3::new(n.x, n.y.abs(), n.z));
        match kind {
            Kind::Metal => fresnel(f0) * spec + 0.12 * f0 * diffuse,
            Kind::Matt => f0 * diffuse * 1.6 + fresnel(Vec3::splat(0.04)) * spec,
            Kind::Gem => {
                // Light that entered the crown, met the pavilion and came back out through
                // this facet: the studio seen along the facet's normal bent far over (a
                // stone bends light steeply) and, crossed, its mirror: neighbouring facets
                // see different lights, so the stone reads as a mosaic of bright and dark.
                let bent = |x: f32, y: f32| Vec3::new(x, y, n.z.abs().max(0.15)).normalize();
                // Half of it mirrored by the back facets (or a kundan's foil) as they face.
                let back = 0.9 * self.at(bent(-2.6 * n.x, -2.6 * n.y))
                    + 0.5 * self.at(bent(2.6 * n.y, -2.6 * n.x))
                    + 0.3 * spec
                    + 0.03;
                f0 * back + fresnel(Vec3::splat(0.05)) * spec
            }
        }
    }
}

/// The linear value of an 8-bit sRGB channel.
fn linear(c: u8) -> f32 {
    let x = c as f32 / 255.0;
    if x <= 0.040_45 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear light to 8-bit sRGB, no shoulder.
pub(super) fn tone_flat(c: Vec3) -> [u8; 3] {
    let map = |x: f32| (srgb(x) * 255.0 + 0.5) as u8;
    [map(c.x), map(c.y), map(c.z)]
}

/// The sRGB encoding of linear `x` in [0, 1] (clamped).
pub(super) fn srgb(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// Linear light to 8-bit sRGB with a soft shoulder, so highlights do not clip hard: a
/// table over [0, 4) in steps of 1/1024 (above, white).
pub(super) struct Tone {
    table: Vec<u8>,
}

impl Tone {
    const STEPS: f32 = 1024.0;

    pub(super) fn new() -> Tone {
        let table = (0..4 * Self::STEPS as usize)
            .map(|k| {
                let x = 1.0 - (-1.3 * (k as f32 + 0.5) / Self::STEPS).exp();
                (srgb(x).clamp(0.0, 1.0) * 255.0 + 0.5) as u8
            })
            .collect();
        Tone { table }
    }

    pub(super) fn map(&self, c: Vec3) -> [u8; 3] {
        let at = |x: f32| {
            let k = (x.max(0.0) * Self::STEPS) as usize;
            self.table.get(k).copied().unwrap_or(255)
        };
        [at(c.x), at(c.y), at(c.z)]
    }
}
