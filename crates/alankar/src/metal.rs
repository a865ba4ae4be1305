//! Metals and their densities, for weights.

/// A casting metal (or wax) with its density.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Metal {
    /// The key written in a design (`metal = "22k"`).
    pub key: &'static str,
    /// A readable name.
    pub name: &'static str,
    /// Density, g/cm³.
    pub density_g_cm3: f64,
}

/// Every metal, in the order reports list them.
pub const METALS: &[Metal] = &[
    Metal {
        key: "24k",
        name: "24k gold",
        density_g_cm3: 19.32,
    },
    Metal {
        key: "22k",
        name: "22k gold",
        density_g_cm3: 17.8,
    },
    Metal {
        key: "18k-yellow",
        name: "18k yellow gold",
        density_g_cm3: 15.6,
    },
    Metal {
        key: "18k-white",
        name: "18k white gold",
        density_g_cm3: 14.6,
    },
    Metal {
        key: "18k-rose",
        name: "18k rose gold",
        density_g_cm3: 15.2,
    },
    Metal {
        key: "14k-yellow",
        name: "14k yellow gold",
        density_g_cm3: 13.1,
    },
    Metal {
        key: "14k-white",
        name: "14k white gold",
        density_g_cm3: 12.6,
    },
    Metal {
        key: "14k-rose",
        name: "14k rose gold",
        density_g_cm3: 13.3,
    },
    Metal {
        key: "silver-925",
        name: "sterling silver 925",
        density_g_cm3: 10.40,
    },
    Metal {
        key: "silver-999",
        name: "fine silver",
        density_g_cm3: 10.49,
    },
    Metal {
        key: "platinum-950",
        name: "platinum 950",
        density_g_cm3: 20.1,
    },
    Metal {
        key: "wax",
        name: "casting wax",
        density_g_cm3: 1.0,
    },
];

/// Other spellings accepted for a key.
const ALIASES: &[(&str, &str)] = &[
    ("18k", "18k-yellow"),
    ("14k", "14k-yellow"),
    ("sterling", "silver-925"),
    ("925", "silver-925"),
    ("fine-silver", "silver-999"),
    ("platinum", "platinum-950"),
];

/// The metal written as `key` (case-insensitive, aliases accepted).
pub fn metal(key: &str) -> Option<Metal> {
    let k = key.trim().to_ascii_lowercase();
    let k = ALIASES
        .iter()
        .find(|(a, _)| *a == k)
        .map_or(k.as_str(), |(_, to)| to);
    METALS.iter().copied().find(|m| m.key == k)
}

/// The accepted keys, for error messages.
pub fn known_keys() -> String {
    METALS.iter().map(|m| m.key).collect::<Vec<_>>().join(", ")
}

impl Metal {
    /// Weight in grams of `volume_mm3` of this metal.
    pub fn weight_g(&self, volume_mm3: f64) -> f64 {
        volume_mm3 / 1000.0 * self.density_g_cm3
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_aliases_and_weights() {
        assert_eq!(metal("22K").unwrap().density_g_cm3, 17.8);
        assert_eq!(metal("sterling").unwrap().key, "silver-925");
        assert!(metal("brass").is_none());
        // One cubic centimetre of 24k weighs 19.32 g.
        assert!((metal("24k").unwrap().weight_g(1000.0) - 19.32).abs() < 1e-12);
        assert!(known_keys().contains("platinum-950"));
    }
}
