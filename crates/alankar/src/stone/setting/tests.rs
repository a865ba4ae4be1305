//! The settings' own tests: each holds its stone clear of the metal, as it should.
use super::*;
use crate::solid::Kernel;

/// The metal `b` holds its stone with, as the piece will have it (its metal joined, its
/// seat cut): each body valid, the metal one valid shell, none of the stone's volume
/// inside it (to 1e-6).
fn held(b: &SetBodies, what: &str) -> Mesh {
    for m in b.metal.iter().chain(&b.cut).chain([&b.stone]) {
        let c = crate::check(m);
        assert!(c.is_valid(), "{what}: {}", c.problems());
    }
    let metal = b
        .metal
        .iter()
        .map(|m| Kernel::import(m, "metal").unwrap())
        .collect();
    let mut k = Kernel::union_all(metal).unwrap().unwrap();
    for cutter in &b.cut {
        k = k
            .difference(&Kernel::import(cutter, "seat").unwrap())
            .unwrap();
    }
    let mesh = k.mesh();
    let c = crate::check(&mesh);
    assert!(c.is_valid() && c.shells == 1, "{what}: {}", c.problems());
    let stone = Kernel::import(&b.stone, "stone").unwrap();
    let clear = stone.difference(&k).unwrap().mesh().volume();
    let whole = b.stone.volume();
    assert!(
        (clear - whole).abs() < 1e-6 * whole,
        "{what}: the stone meets the metal: {clear} of {whole} mm³ clear"
    );
    mesh
}

/// A `cut` of the unit `unit`'s outline at `size` mm in the setting `setting` makes for
/// it, its bodies made, and the metal holding it ([`held`]) with how far that stands over
/// the girdle.
fn set_to_unit(
    cut: &str,
    unit: &str,
    size: f64,
    setting: fn(&Stone) -> Setting,
    tol: Tolerance,
) -> (Set, SetBodies, f64) {
    let outline = crate::units::profile(&crate::units::UnitSpec::new(unit, size))
        .unwrap()
        .outline(tol)
        .points;
    let stone = Stone::new(cut, size, None)
        .unwrap()
        .cut_to(unit, outline)
        .unwrap();
    let set = Set {
        written: String::new(),
        setting: setting(&stone),
        stone,
    };
    let b = set.bodies(0.3, 3.0, tol).unwrap();
    let (_, hi) = held(&b, unit).bounds().unwrap();
    let over = hi.z - 0.5 * set.stone.girdle_mm();
    (set, b, over)
}

#[test]
fn a_kundan_of_any_unit_outline_sits_in_its_cup_clear_of_the_metal_under_its_lip() {
    let tol = Tolerance::new(0.01).unwrap();
    for unit in ["jau", "chand", "keri", "kamal", "heart"] {
        let (set, b, over) = set_to_unit("kundan", unit, 6.0, Setting::kundan, tol);
        // The lip stands over the girdle, up the bevel.
        assert!(
            (over - set.setting.over_mm).abs() < 1e-9,
            "{unit}: over {over}"
        );
        // The stone's back is the unit's area (the outline as tessellated).
        let whole = b.stone.volume();
        let area = crate::geom::signed_area(&set.stone.girdle(tol));
        let (lo, _) = b.stone.bounds().unwrap();
        assert!((lo.z + 0.5 * set.stone.girdle_mm()).abs() < 1e-12, "{unit}");
        assert!(
            whole > area * set.stone.girdle_mm() && whole < area * set.stone.depth_mm(),
            "{unit}: {whole}"
        );
    }
}

#[test]
fn a_cabochon_of_any_unit_outline_sits_in_its_bezel_clear_of_the_metal_its_lip_over_the_dome() {
    let tol = Tolerance::new(0.01).unwrap();
    for unit in ["jau", "chand", "keri", "kamal", "heart"] {
        let (set, b, over) = set_to_unit("cabochon", unit, 8.0, Setting::bezel, tol);
        // The collar stands over the girdle by its height, over the dome's edge.
        assert!(
            (over - set.setting.over_mm).abs() < 1e-9,
            "{unit}: over {over}"
        );
        // The dome rises over the collar: its top the crown over the girdle.
        let (_, top) = b.stone.bounds().unwrap();
        let crown = top.z - 0.5 * set.stone.girdle_mm();
        assert!(
            crown > over && (crown - set.stone.crown_mm()).abs() < 0.01 * set.stone.crown_mm(),
            "{unit}: crown {crown}"
        );
    }
}

#[test]
fn prongs_hold_their_stone_clear_of_the_metal_their_tips_over_the_crown() {
    let tol = Tolerance::new(0.01).unwrap();
    for (cut, n) in [
        ("round", 4),
        ("round", 6),
        ("oval", 4),
        ("pear", 5),
        ("princess", 4),
        ("cabochon", 4),
    ] {
        let stone = Stone::new(cut, 6.0, None).unwrap();
        let setting = Setting::prongs(&stone)
            .with("prongs", n as f64, &stone)
            .unwrap();
        let set = Set {
            setting,
            stone,
            written: String::new(),
        };
        let b = set.bodies(0.3, 3.0, tol).unwrap();
        // Four bodies a prong (two rods, two balls) and the gallery.
        assert_eq!(b.metal.len(), 4 * n + 1, "{cut}");
        let prongs = held(&b, cut);
        // The tips' tops a prong's radius over the tips.
        let (_, hi) = prongs.bounds().unwrap();
        let tips = 0.5 * set.stone.girdle_mm() + set.setting.over_mm + 0.5 * set.setting.prong_mm;
        assert!(
            (hi.z - tips).abs() < 0.02,
            "{cut}: the tips stand {} not {tips}",
            hi.z
        );
    }
}

#[test]
fn claws_reach_further_over_the_crown_lower_than_round_tips_and_hold_the_stone_clear() {
    // Measured: a 6 mm round's claws reach 0.27 mm further in than balls and stand
    // 0.32 mm over the stone under them where balls stand 0.62 (a cabochon's 0.58
    // further in, 0.48 against 0.98).
    let tol = Tolerance::new(0.01).unwrap();
    for cut in ["round", "oval", "cushion", "cabochon"] {
        let stone = Stone::new(cut, 6.0, None).unwrap();
        let round = Set {
            written: String::new(),
            setting: Setting::prongs(&stone),
            stone: stone.clone(),
        };
        let claw = Set {
            written: String::new(),
            setting: Setting {
                tip: Tip::Claw,
                ..round.setting
            },
            stone,
        };
        let (rb, cb) = (
            round.bodies(0.3, 3.0, tol).unwrap(),
            claw.bodies(0.3, 3.0, tol).unwrap(),
        );
        let (r, c) = (held(&rb, cut), held(&cb, cut));
        // How near the stone's axis the metal reaches over the girdle's top, and how
        // far its highest point stands over the stone under it.
        let girdle = 0.5 * round.stone.girdle_mm();
        let reach = |m: &Mesh, b: &SetBodies| {
            let over: Vec<DVec3> = m
                .vertices
                .iter()
                .copied()
                .filter(|v| v.z > girdle)
                .collect();
            let inmost = over
                .iter()
                .map(|v| v.truncate().length())
                .fold(f64::INFINITY, f64::min);
            // Over the stone: its metal's height over the stone's top under it.
            let stands = over
                .iter()
                .filter_map(|v| {
                    super::super::prongs::top_of(&b.stone, v.truncate()).map(|u| v.z - u)
                })
                .fold(f64::NEG_INFINITY, f64::max);
            (inmost, stands)
        };
        let ((r_in, r_over), (c_in, c_over)) = (reach(&r, &rb), reach(&c, &cb));
        let wire = round.setting.prong_mm;
        assert!(
            c_in < r_in - 0.25 * wire,
            "{cut}: a claw reaches {c_in}, a ball {r_in}"
        );
        assert!(
            c_over < 0.6 * r_over,
            "{cut}: a claw stands {c_over} over the stone, a ball {r_over}"
        );
        // The claws bear on the crown: metal over the girdle's plane.
        let over = |m: &Mesh| {
            m.triangles
                .iter()
                .filter(|t| t.iter().all(|&i| m.vertices[i as usize].z > girdle))
                .count()
        };
        assert!(over(&c) > 0, "{cut}: the claws bear on the crown");
    }
}

#[test]
fn a_bezel_holds_its_stone_clear_of_the_metal_and_stands_over_its_girdle() {
    let tol = Tolerance::new(0.01).unwrap();
    for cut in ["round", "emerald", "pear", "heart", "cabochon", "kundan"] {
        let stone = Stone::new(cut, 6.0, None).unwrap();
        let set = Set {
            written: String::new(),
            setting: Setting::bezel(&stone),
            stone,
        };
        let b = set.bodies(0.3, 3.0, tol).unwrap();
        // The collar less the seat stands over_mm over the girdle's top.
        let collar = held(&b, cut);
        let (_, hi) = collar.bounds().unwrap();
        let over = hi.z - 0.5 * set.stone.girdle_mm();
        assert!(
            (over - set.setting.over_mm).abs() < 1e-9,
            "{cut}: over {over}"
        );
    }
}
