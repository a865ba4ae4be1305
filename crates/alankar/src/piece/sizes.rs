//! Ring sizes. The inner diameter (or circumference) is the truth; size systems are
//! conversions to it: US (and Canada), UK (and Australia), Indian and ISO 8653.

use std::f64::consts::PI;

/// The inner diameter in mm of a ring size written `"US 7"`, `"US 7.5"`, `"UK N1/2"`,
/// `"UK N"`, `"IN 14"` or `"ISO 54"`.
///
/// - US s: 11.63 + 0.8128·s mm (s from 0 to 16, in quarters);
/// - ISO n: n mm of inner circumference (40 to 76);
/// - UK letter L (A = 0 … Z = 25, ½ for a half size): a circumference of
///   37.8 + 1.25·L mm, so N½ ≈ US 7;
/// - IN n (the common Indian chart, 1 to 36): a circumference of 40.8 + (n − 1) mm, so
///   IN 14 ≈ US 7. Vendors' Indian charts differ by up to a size.
///
/// ```
/// let us7 = alankar::piece::ring_size_mm("US 7").unwrap();
/// assert!((us7 - 17.3196).abs() < 1e-9);
/// ```
pub fn ring_size_mm(size: &str) -> Option<f64> {
    let s = size.trim();
    let (system, value) = s.split_once(char::is_whitespace)?;
    let value = value.trim();
    match system.to_ascii_uppercase().as_str() {
        "US" => {
            let v: f64 = value.parse().ok()?;
            let quarters = v * 4.0;
            ((0.0..=16.0).contains(&v) && (quarters - quarters.round()).abs() < 1e-9)
                .then_some(11.63 + 0.8128 * v)
        }
        "ISO" => {
            let c: f64 = value.parse().ok()?;
            (40.0..=76.0).contains(&c).then_some(c / PI)
        }
        "UK" => {
            let mut chars = value.chars();
            let letter = chars.next()?.to_ascii_uppercase();
            if !letter.is_ascii_uppercase() {
                return None;
            }
            let rest: String = chars.collect();
            let half = match rest.trim() {
                "" => 0.0,
                "1/2" | "½" | ".5" => 0.5,
                _ => return None,
            };
            let index = f64::from(letter as u8 - b'A') + half;
            (index <= 25.0).then_some((37.8 + 1.25 * index) / PI)
        }
        "IN" => {
            let n: u32 = value.parse().ok()?;
            (1..=36)
                .contains(&n)
                .then(|| (40.8 + f64::from(n - 1)) / PI)
        }
        _ => None,
    }
}

/// The ring sizes accepted, for error messages.
pub const RING_SIZES: &str = "\"US 7\" (0 to 16 in quarters), \"UK N1/2\" (A to Z, half sizes), \"IN 14\" (1 to 36) or \"ISO 54\" (inner circumference 40 to 76 mm)";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ring_sizes_match_the_published_charts() {
        // (size, inner diameter mm) from common conversion charts; the charts round to
        // 0.1 mm and disagree by a few tenths between vendors.
        for (s, mm, within) in [
            ("US 3", 14.05, 0.02),
            ("US 5", 15.70, 0.02),
            ("US 7", 17.32, 0.005),
            ("US 9", 18.95, 0.02),
            ("US 7.25", 17.53, 0.02),
            ("ISO 54", 17.19, 0.01),
            ("ISO 44", 14.01, 0.01),
            ("UK N1/2", 17.4, 0.15),
            ("UK J", 15.7, 0.15),
            ("UK Q", 18.2, 0.25),
            ("IN 14", 17.1, 0.15),
            ("IN 8", 15.2, 0.15),
        ] {
            let d = ring_size_mm(s).unwrap_or_else(|| panic!("{s}"));
            assert!((d - mm).abs() <= within, "{s}: {d} vs {mm}");
        }
        // The systems agree with each other within a size where the charts pair them.
        let us7 = ring_size_mm("US 7").unwrap();
        for other in ["UK N1/2", "IN 14", "ISO 54"] {
            assert!((ring_size_mm(other).unwrap() - us7).abs() < 0.4, "{other}");
        }
        for bad in [
            "US", "US 7.1", "US 17", "UK N3/4", "UK 7", "IN 0", "ISO 30", "EU 54", "7",
        ] {
            assert!(ring_size_mm(bad).is_none(), "{bad}");
        }
    }
}
