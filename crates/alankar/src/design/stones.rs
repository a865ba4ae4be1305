//! A `set` pattern's `stone = { … }` and `setting = { … }`: their schema, and their
//! validation into a [`Set`], every error naming the key, the value and what is allowed.

use std::sync::Arc;

use serde::Deserialize;

use super::{Check, DesignError};
use crate::stone::{self, Set, Setting, Stone, StoneError};

/// A pattern's stone.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoneFile {
    /// The cut (`alankar stones` lists them).
    pub cut: String,
    /// The girdle's width, mm (a stone cut to a unit's outline takes the unit's size).
    pub size_mm: Option<f64>,
    /// A flat stone's outline: a unit (`{ name = "jau", size_mm = 6 }`), a kundan or
    /// polki cut to it.
    pub unit: Option<crate::units::UnitSpec>,
    /// The girdle's length, mm (default: the width times the cut's ratio).
    pub length_mm: Option<f64>,
    /// The material (default: the cut's own).
    pub material: Option<String>,
    /// A density of its own, g/cm³.
    pub density: Option<f64>,
    /// The table's width over the girdle's.
    pub table: Option<f64>,
    /// The crown's angle, degrees.
    pub crown_deg: Option<f64>,
    /// The pavilion's angle, degrees.
    pub pavilion_deg: Option<f64>,
    /// The girdle's thickness over its width.
    pub girdle: Option<f64>,
    /// A cabochon's or rose's height, or a flat cut's thickness, over its width.
    pub height: Option<f64>,
}

/// A pattern's setting.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettingFile {
    /// `"bezel"`.
    pub kind: String,
    /// The collar's wall, mm.
    pub wall_mm: Option<f64>,
    /// How far the collar stands over the girdle, mm.
    pub over_mm: Option<f64>,
    /// The gap between the stone and its seat, mm.
    pub clearance_mm: Option<f64>,
    /// How high the girdle's underside stands over the face, mm.
    pub lift_mm: Option<f64>,
    /// `"open"` (a light hole through the back) or `"closed"`.
    pub back: Option<String>,
    /// Prongs: how many (2 to 8).
    pub prongs: Option<i64>,
    /// Prongs: each one's diameter, mm.
    pub prong_mm: Option<f64>,
    /// Prongs: `"round"` tips or `"claw"`s.
    pub tip: Option<String>,
    /// Flush and pavé: how far the girdle's top lies under the face, mm.
    pub depth_mm: Option<f64>,
}

/// The settings a design may name.
const KINDS: &[&str] = &["bezel", "kundan", "prongs", "flush", "pave", "channel"];

/// Validates pattern key `key`'s stone and setting (`prefix` the pattern's key).
pub(super) fn set_of(
    c: &Check,
    prefix: &str,
    sf: &StoneFile,
    setting: Option<&SettingFile>,
) -> Result<Arc<Set>, DesignError> {
    let sk = |k: &str| format!("{prefix}.stone.{k}");
    let named = |e: StoneError| refused(c, prefix, e);
    let mut s = match (&sf.unit, sf.size_mm) {
        (Some(u), None) => {
            let outline = super::patterns::unit_profile(c, &sk("unit"), u)?
                .outline(crate::geom::Tolerance::new(0.005).unwrap_or_default())
                .points;
            let s = Stone::new(&sf.cut, u.size_mm.clamp(0.5, 40.0), None).map_err(named)?;
            s.cut_to(&u.name, outline).map_err(named)?
        }
        (None, Some(size)) => Stone::new(&sf.cut, size, sf.length_mm).map_err(named)?,
        (Some(_), Some(_)) => {
            return Err(c.bad(
                &sk("size_mm"),
                "given with unit",
                "a stone cut to a unit takes the unit's size_mm: give one or the other",
            ))
        }
        (None, None) => {
            return Err(c.bad(
                &sk("size_mm"),
                "missing",
                "give size_mm (the girdle's width, mm), or unit = { name = …, size_mm = … } for a kundan, polki or cabochon of a unit's outline",
            ))
        }
    };
    if let Some(m) = &sf.material {
        s = s.of(m).map_err(named)?;
    }
    if let Some(d) = sf.density {
        if sf.material.is_some() {
            return Err(c.bad(
                &sk("density"),
                "given with material",
                "give a material or a density of its own, not both",
            ));
        }
        s = s.of_density(d).map_err(named)?;
    }
    for (k, v) in [
        ("table", sf.table),
        ("crown_deg", sf.crown_deg),
        ("pavilion_deg", sf.pavilion_deg),
        ("girdle", sf.girdle),
        ("height", sf.height),
    ] {
        if let Some(v) = v {
            s = s.with(k, v).map_err(named)?;
        }
    }
    let Some(sf) = setting else {
        return Err(c.bad(
            &format!("{prefix}.setting"),
            "missing",
            "give setting = { kind = \"bezel\" } (or \"kundan\", \"prongs\"; and wall_mm, over_mm, clearance_mm, lift_mm, back as you want them)",
        ));
    };
    let setting = setting_of(c, prefix, &s, sf)?;
    Ok(Arc::new(Set {
        stone: s,
        setting,
        written: prefix.to_string(),
    }))
}

/// A walled setting's wall (a bezel's, a kundan's, a channel's), unless the design gives
/// it, as thin as the process casts (`min_wall_mm`, 0.6 mm at least).
pub(super) fn cast_wall(s: &mut Arc<Set>, setting: Option<&SettingFile>, min_wall_mm: f64) {
    if s.setting.kind.walled() && setting.is_some_and(|f| f.wall_mm.is_none()) {
        Arc::make_mut(s).setting.wall_mm = min_wall_mm.max(0.6);
    }
}

/// The least depth of an enamel recess behind a kundan's cup, mm.
const ENAMEL_MIN_MM: f64 = 0.2;

/// Refuses an enamelled back (`back = "enamel"`) where the piece has no flat back to cut
/// its recess in, or too little metal under the cup's floor for one `ENAMEL_MIN_MM` deep.
pub(super) fn enamel_room(
    c: &Check,
    s: &Set,
    piece: &crate::piece::Piece,
) -> Result<(), DesignError> {
    if s.setting.back != stone::Back::Enamel {
        return Ok(());
    }
    let key = format!("{}.setting.back", s.written);
    let crate::piece::Piece::Pendant(p) = piece else {
        return Err(c.bad(
            &key,
            "\"enamel\"",
            &format!(
                "an enamel recess is cut into the back of a pendant, tikka, plate or stud; a {}'s back is worn against the skin: give back = \"closed\"",
                piece.kind()
            ),
        ));
    };
    let set = &s.setting;
    // The recess's top, under the face: the cup's floor, as thick as its wall, under the
    // seat, which stands the clearance under the stone, lifted over the face.
    let under = (set.clearance_mm + set.wall_mm - set.lift_mm).max(0.1);
    let depth = p.thickness_mm - under;
    if depth < ENAMEL_MIN_MM - 1e-9 {
        return Err(c.bad(
            &key,
            "\"enamel\"",
            &format!(
                "the {} mm piece leaves {} behind the cup's {} mm floor, at least {ENAMEL_MIN_MM} mm is needed: make the piece {} mm thick, the setting's wall_mm thinner or its lift_mm higher, or give back = \"closed\"",
                stone::shown(p.thickness_mm),
                if depth > 0.0 {
                    format!("a recess only {} mm deep", stone::shown(depth))
                } else {
                    "no room for a recess".to_string()
                },
                stone::shown(set.wall_mm),
                stone::shown(under + ENAMEL_MIN_MM)
            ),
        ));
    }
    Ok(())
}

/// Refuses a cabochon of a unit's outline in a setting other than a bezel.
fn domed_in_a_bezel(
    c: &Check,
    prefix: &str,
    s: &Stone,
    sf: &SettingFile,
) -> Result<(), DesignError> {
    let unit = match (&s.outline, sf.kind.as_str()) {
        (Some((unit, _)), "prongs" | "flush" | "pave" | "channel")
            if s.cut.style == stone::Style::Cabochon =>
        {
            unit
        }
        _ => return Ok(()),
    };
    Err(c.bad(
        &format!("{prefix}.setting.kind"),
        format!("{:?}", sf.kind),
        &format!("a cabochon cut to the {unit}'s outline is held by a bezel pressed over its dome: give setting = {{ kind = \"bezel\" }}, or a round or oval cabochon of size_mm"),
    ))
}

/// Validates pattern `prefix`'s setting `sf` for `s`.
fn setting_of(
    c: &Check,
    prefix: &str,
    s: &Stone,
    sf: &SettingFile,
) -> Result<Setting, DesignError> {
    let named = |e: StoneError| refused(c, prefix, e);
    if !KINDS.contains(&sf.kind.as_str()) {
        return Err(c.bad(
            &format!("{prefix}.setting.kind"),
            format!("{:?}", sf.kind),
            "allowed: \"bezel\", \"kundan\", \"prongs\", \"flush\", \"pave\", \"channel\"",
        ));
    }
    domed_in_a_bezel(c, prefix, s, sf)?;
    let mut setting = if sf.kind == "kundan" {
        if s.cut.style != stone::Style::Flat {
            return Err(c.bad(
                &format!("{prefix}.setting.kind"),
                "\"kundan\"",
                &format!("a kundan setting holds a flat stone (cut = \"kundan\" or \"polki\"), not a {}; set it in a bezel", s.cut.name),
            ));
        }
        Setting::kundan(s)
    } else if sf.kind == "prongs" {
        if s.cut.style == stone::Style::Flat {
            return Err(c.bad(
                &format!("{prefix}.setting.kind"),
                "\"prongs\"",
                &format!("prongs hold a stone by its crown; a flat {} is held by a bezel or a kundan setting", s.cut.name),
            ));
        }
        Setting::prongs(s)
    } else if sf.kind == "flush" || sf.kind == "pave" || sf.kind == "channel" {
        if s.cut.style == stone::Style::Flat {
            return Err(c.bad(
                &format!("{prefix}.setting.kind"),
                format!("{:?}", sf.kind),
                &format!(
                    "a {} setting {}; a flat {} is held by a bezel or a kundan setting",
                    sf.kind,
                    if sf.kind == "channel" {
                        "holds a faceted or domed stone by its girdle"
                    } else {
                        "sinks a faceted or domed stone into the metal"
                    },
                    s.cut.name
                ),
            ));
        }
        match sf.kind.as_str() {
            "flush" => Setting::flush(s),
            "pave" => Setting::pave(s),
            _ => Setting::channel(s),
        }
    } else {
        Setting::bezel(s)
    };
    let only = |k: &str, given: bool, kinds: &str| {
        if given && !kinds.split(',').any(|x| x == sf.kind) {
            Err(c.bad(
                &format!("{prefix}.setting.{k}"),
                "given",
                &format!("a {} setting takes no {k}", sf.kind),
            ))
        } else {
            Ok(())
        }
    };
    only("wall_mm", sf.wall_mm.is_some(), "bezel,kundan,channel")?;
    only("prongs", sf.prongs.is_some(), "prongs")?;
    only("prong_mm", sf.prong_mm.is_some(), "prongs")?;
    only("tip", sf.tip.is_some(), "prongs")?;
    only(
        "over_mm",
        sf.over_mm.is_some(),
        "bezel,kundan,prongs,channel",
    )?;
    only(
        "lift_mm",
        sf.lift_mm.is_some(),
        "bezel,kundan,prongs,channel",
    )?;
    only("depth_mm", sf.depth_mm.is_some(), "flush,pave")?;
    if let Some(t) = &sf.tip {
        setting.tip = chosen(
            c,
            &format!("{prefix}.setting.tip"),
            t,
            &[("round", stone::Tip::Round), ("claw", stone::Tip::Claw)],
            "allowed: \"round\" (a ball as thick as the prong) or \"claw\" (tapering to a point on the crown)",
        )?;
    }
    for (k, v) in [
        ("wall_mm", sf.wall_mm),
        ("over_mm", sf.over_mm),
        ("clearance_mm", sf.clearance_mm),
        ("lift_mm", sf.lift_mm),
        ("prongs", sf.prongs.map(|n| n as f64)),
        ("prong_mm", sf.prong_mm),
        ("depth_mm", sf.depth_mm),
    ] {
        if let Some(v) = v {
            setting = setting.with(k, v, s).map_err(named)?;
        }
    }
    if let Some(b) = &sf.back {
        setting.back = back_of(c, prefix, b, &sf.kind)?;
    }
    Ok(setting)
}

/// A setting's `back` (`value`, at pattern `prefix`, on a `kind` setting): open, closed, or
/// enamelled behind a kundan's cup.
fn back_of(c: &Check, prefix: &str, value: &str, kind: &str) -> Result<stone::Back, DesignError> {
    let back = chosen(
        c,
        &format!("{prefix}.setting.back"),
        value,
        &[
            ("open", stone::Back::Open),
            ("closed", stone::Back::Closed),
            ("enamel", stone::Back::Enamel),
        ],
        "allowed: \"open\" (a light hole through the back), \"closed\", or for a kundan \"enamel\" (a recess in the back behind its cup, for meenakari)",
    )?;
    if back == stone::Back::Enamel && kind != "kundan" {
        return Err(c.bad(
            &format!("{prefix}.setting.back"),
            "\"enamel\"",
            &format!(
                "an enamelled back is a kundan's (the recess behind its cup); a {} setting's back is \"open\" or \"closed\"",
                kind
            ),
        ));
    }
    Ok(back)
}

/// `value`, one of `choices` (each by its name in a design file), or refused under `key`
/// with the value and what is `allowed`.
fn chosen<T: Copy>(
    c: &Check,
    key: &str,
    value: &str,
    choices: &[(&str, T)],
    allowed: &str,
) -> Result<T, DesignError> {
    choices
        .iter()
        .find(|(name, _)| *name == value)
        .map(|&(_, t)| t)
        .ok_or_else(|| c.bad(key, format!("{value:?}"), allowed))
}

/// A stone's refusal as a design's: under the pattern's key.
fn refused(c: &Check, prefix: &str, e: StoneError) -> DesignError {
    match e {
        StoneError::UnknownCut(name) => c.bad(
            &format!("{prefix}.stone.cut"),
            format!("{name:?}"),
            &format!(
                "known cuts: {}",
                stone::CUTS
                    .iter()
                    .map(|c| c.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ),
        StoneError::UnknownMaterial(name) => c.bad(
            &format!("{prefix}.stone.material"),
            format!("{name:?}"),
            &format!(
                "known materials: {}; or give density = g/cm³ instead",
                stone::MATERIALS
                    .iter()
                    .map(|m| m.key)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ),
        StoneError::Range {
            key,
            value,
            what,
            low,
            high,
        } => {
            let key = if key.starts_with("setting.") {
                format!("{prefix}.{key}")
            } else {
                format!("{prefix}.stone.{key}")
            };
            if low == high {
                c.bad(&key, value, what)
            } else {
                c.bad(&key, value, &format!("{what}, from {low} to {high}"))
            }
        }
        StoneError::Setting { key, value, why } => c.bad(&format!("{prefix}.{key}"), value, &why),
        StoneError::Impossible {
            cut,
            width,
            length,
            why,
        } => c.bad(
            &format!("{prefix}.stone"),
            format!("a {cut} of {width} × {length} mm"),
            &format!("cannot be cut so: {why}"),
        ),
    }
}
