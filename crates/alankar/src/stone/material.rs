//! What a stone is made of: its density, for its weight in carats.

/// A gem material: its key in a design, its name, its density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// How a design names it (`material = "ruby"`).
    pub key: &'static str,
    /// How it reads in a report.
    pub name: &'static str,
    /// Density, g/cm³.
    pub density: f64,
    /// Its body colour in a picture, sRGB.
    pub colour: [u8; 3],
}

/// Every material a design may name, by key.
pub const MATERIALS: &[Material] = &[
    Material {
        key: "diamond",
        name: "diamond",
        density: 3.52,
        colour: [236, 240, 246],
    },
    Material {
        key: "ruby",
        name: "ruby",
        density: 4.00,
        colour: [205, 18, 48],
    },
    Material {
        key: "sapphire",
        name: "sapphire",
        density: 4.00,
        colour: [30, 60, 175],
    },
    Material {
        key: "yellow-sapphire",
        name: "yellow sapphire",
        density: 4.00,
        colour: [240, 196, 40],
    },
    Material {
        key: "emerald",
        name: "emerald",
        density: 2.72,
        colour: [18, 150, 78],
    },
    Material {
        key: "spinel",
        name: "spinel",
        density: 3.60,
        colour: [215, 45, 95],
    },
    Material {
        key: "garnet",
        name: "garnet",
        density: 3.9,
        colour: [125, 16, 28],
    },
    Material {
        key: "topaz",
        name: "topaz",
        density: 3.53,
        colour: [238, 168, 52],
    },
    Material {
        key: "amethyst",
        name: "amethyst",
        density: 2.65,
        colour: [140, 70, 175],
    },
    Material {
        key: "coral",
        name: "coral",
        density: 2.65,
        colour: [238, 98, 78],
    },
    Material {
        key: "hessonite",
        name: "hessonite",
        density: 3.65,
        colour: [200, 105, 38],
    },
    Material {
        key: "cats-eye",
        name: "cat's eye chrysoberyl",
        density: 3.73,
        colour: [192, 172, 92],
    },
    Material {
        key: "cubic-zirconia",
        name: "cubic zirconia",
        density: 5.9,
        colour: [242, 244, 250],
    },
    Material {
        key: "kundan-glass",
        name: "kundan glass",
        density: 2.5,
        colour: [250, 212, 130],
    },
    Material {
        key: "pearl",
        name: "pearl",
        density: 2.7,
        colour: [240, 232, 218],
    },
];

/// The range a design's own `density` may take, g/cm³ (amber to cubic zirconia and past).
pub const DENSITY_RANGE: (f64, f64) = (1.0, 8.0);

/// The material named `key`.
pub fn material(key: &str) -> Option<&'static Material> {
    MATERIALS.iter().find(|m| m.key == key)
}

/// A carat, g.
pub const CARAT_G: f64 = 0.2;

/// The carats of `volume_mm3` of a material of `density` g/cm³.
pub fn carats(volume_mm3: f64, density: f64) -> f64 {
    volume_mm3 * 1e-3 * density / CARAT_G
}
