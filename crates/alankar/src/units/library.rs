//! The units themselves: each a construction from circles, lines and the paper's heart
//! curve, with its named parameters. Each builder works in whatever frame suits its
//! construction; [`finish`] then scales the profile to `size_mm` tall and centres it.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};
use std::sync::Arc;

use glam::DVec2;

use super::profile::{Profile, Segment, Similarity, Symmetry};

/// One named dimensional parameter of a unit.
#[derive(Clone, Copy, Debug)]
pub struct ParamDef {
    /// The key in a design, e.g. `aspect`.
    pub name: &'static str,
    /// The value used when a design leaves it out.
    pub default: f64,
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// What it controls, for listings and errors.
    pub meaning: &'static str,
}

/// The validated parameter values a builder reads, by name.
pub(super) struct Values<'a> {
    defs: &'a [ParamDef],
    values: Vec<f64>,
}

impl<'a> Values<'a> {
    pub(super) fn new(defs: &'a [ParamDef], values: Vec<f64>) -> Self {
        Self { defs, values }
    }

    /// The value of `name`; NaN for a name the unit does not declare (a builder bug that
    /// the tests of every unit catch as a non-finite outline).
    fn get(&self, name: &str) -> f64 {
        self.defs
            .iter()
            .position(|d| d.name == name)
            .map_or(f64::NAN, |i| self.values[i])
    }
}

/// Makes a unit's boundary from its size and parameters, or says why they do not fit
/// together.
type Build = fn(f64, &Values) -> Result<Profile, String>;

/// One entry of the library.
pub struct UnitDef {
    /// The canonical name, as written in a design.
    pub name: &'static str,
    /// Other names accepted for it.
    pub aliases: &'static [&'static str],
    /// What it looks like.
    pub looks: &'static str,
    /// Its parameters besides `size_mm`.
    pub params: &'static [ParamDef],
    /// What `size_mm` measures.
    pub size_is: &'static str,
    /// Rules joining its parameters, beyond each one's range (refused when broken).
    pub rules: &'static [&'static str],
    pub(super) build: Build,
}

const fn param(
    name: &'static str,
    default: f64,
    min: f64,
    max: f64,
    meaning: &'static str,
) -> ParamDef {
    ParamDef {
        name,
        default,
        min,
        max,
        meaning,
    }
}

/// Every unit this build knows, in catalogue order: the twelve of the paper's Table 1
/// and Fig. 1, then the circle and five more from the tradition.
pub const LIBRARY: &[UnitDef] = &[
    UnitDef {
        name: "heart",
        aliases: &["pan"],
        looks: "heart / betel leaf: the paper's curve x = 16a sin³θ, y = a(13cosθ − 5cos2θ − 2cos3θ − cos4θ)",
        params: &[param("width_scale", 1.0, 0.6, 1.4, "width relative to the paper's heart")],
        size_is: "height, notch to point",
        rules: &[],
        build: heart,
    },
    UnitDef {
        name: "tikha-pyala",
        aliases: &[],
        looks: "cup with pointed rim: a round bowl whose sides flare out to two points, a dipped rim between them",
        params: &[
            param("aspect", 1.1, 0.95, 1.25, "rim width, point to point, ÷ height"),
            param("bowl", 0.75, 0.65, 0.9, "bowl diameter ÷ height"),
            param("dip", 0.16, 0.02, 0.2, "depth of the rim's dip ÷ rim width"),
        ],
        size_is: "height, bowl bottom to rim points",
        rules: &[],
        build: tikha_pyala,
    },
    UnitDef {
        name: "tikhi-choki",
        aliases: &[],
        looks: "square with four concave sides: four arcs meeting in four points (quarter arcs at tip 0°)",
        params: &[param("tip_deg", 0.0, 0.0, 60.0, "angle at each point, degrees (0 = the paper's quarter arcs, cusped)")],
        size_is: "point-to-point height",
        rules: &[],
        build: tikhi_choki,
    },
    UnitDef {
        name: "gole-chofuliya",
        aliases: &[],
        looks: "round four-petal floral: four round petals meeting in four notches",
        params: &[param("petal", 0.56, 0.52, 0.75, "petal radius ÷ overall radius")],
        size_is: "overall diameter",
        rules: &[],
        build: gole_chofuliya,
    },
    UnitDef {
        name: "gole-trikon",
        aliases: &[],
        looks: "rounded triangle: three arcs of 2π/3 joined by straight sides, one corner up",
        params: &[param("round", 0.4, 0.1, 0.9, "corner radius ÷ inradius (1 would be a circle)")],
        size_is: "height, top corner to base",
        rules: &[],
        build: gole_trikon,
    },
    UnitDef {
        name: "teda-chand",
        aliases: &[],
        looks: "tilted half-moon: a half disc hollowed by a shallow arc, turned",
        params: &[
            param("hollow", 0.3, 0.05, 0.85, "depth of the hollow ÷ radius"),
            param("tilt_deg", 30.0, -90.0, 90.0, "tilt of the opening from +x, degrees"),
        ],
        size_is: "horn-to-horn height before the tilt",
        rules: &[],
        build: teda_chand,
    },
    UnitDef {
        name: "chand",
        aliases: &[],
        looks: "crescent moon: a disc less a shifted disc, horns to +x",
        params: &[
            param("inner", 0.8, 0.3, 0.95, "radius of the removed disc ÷ outer radius"),
            param("offset", 0.45, 0.1, 0.9, "shift of the removed disc ÷ outer radius"),
        ],
        size_is: "outer diameter",
        rules: &["offset > 1 − inner (else the removed disc cuts nothing from the outer one)"],
        build: chand,
    },
    UnitDef {
        name: "khanch-koyali",
        aliases: &[],
        looks: "stylised koyal: four quarter arcs, a notch under each pointed end, turned by a half-turn",
        params: &[param("notch", 0.3, 0.2, 0.75, "notch radius ÷ body radius")],
        size_is: "tip-to-tip height",
        rules: &[],
        build: khanch_koyali,
    },
    UnitDef {
        name: "ful",
        aliases: &["phool"],
        looks: "flower in bloom: a pointed centre petal and two side petals on a round calyx",
        params: &[
            param("spread_deg", 42.0, 25.0, 60.0, "angle of the side petals from upright, degrees"),
            param("petal", 0.75, 0.5, 0.95, "side petal length ÷ centre petal length"),
        ],
        size_is: "height, calyx to petal tip",
        rules: &[],
        build: ful,
    },
    UnitDef {
        name: "chidi-patti",
        aliases: &[],
        looks: "club-like leaf: two round lobes, a top lobe drawn to an apex, a stem",
        params: &[
            param("apex", 2.0, 1.3, 3.0, "apex height above the top lobe's centre ÷ its radius"),
            param("stem", 0.5, 0.2, 1.0, "stem length ÷ overall lobe width"),
        ],
        size_is: "height, stem base to apex",
        rules: &[],
        build: chidi_patti,
    },
    UnitDef {
        name: "jau",
        aliases: &["barley"],
        looks: "barley grain: a pointed lens of two arcs",
        params: &[param("aspect", 0.45, 0.1, 0.95, "width ÷ height")],
        size_is: "tip-to-tip height",
        rules: &[],
        build: jau,
    },
    UnitDef {
        name: "bund",
        aliases: &["drop"],
        looks: "drop: a round bottom and two straight tangents to a point",
        params: &[param("round", 0.32, 0.1, 0.49, "bottom radius ÷ height")],
        size_is: "height, bottom to point",
        rules: &[],
        build: bund,
    },
    UnitDef {
        name: "circle",
        aliases: &["dot"],
        looks: "a plain disc",
        params: &[],
        size_is: "diameter",
        rules: &[],
        build: circle,
    },
    UnitDef {
        name: "keri",
        aliases: &["ambi", "paisley"],
        looks: "mango / paisley: a round body whose tail curls to a point",
        params: &[param("curl", 0.4, 0.2, 0.6, "radius of the curl's hollow ÷ body radius")],
        size_is: "height, body to tail point",
        rules: &[],
        build: keri,
    },
    UnitDef {
        name: "kamal",
        aliases: &["lotus-petal"],
        looks: "lotus petal: a round belly drawn up by two concave arcs into a flame point",
        params: &[param("aspect", 0.6, 0.3, 0.9, "width ÷ height")],
        size_is: "height, base to point",
        rules: &[],
        build: kamal,
    },
    UnitDef {
        name: "pipal-patti",
        aliases: &["pipal"],
        looks: "pipal leaf: two broad lobes with a notch at the stalk, a long drawn drip tip",
        params: &[
            param("aspect", 0.62, 0.4, 0.85, "width ÷ height"),
            param("notch", 0.3, 0.1, 0.6, "offset of the lobes ÷ their radius (depth of the notch)"),
        ],
        size_is: "height, lobes to tip",
        rules: &[],
        build: pipal_patti,
    },
    UnitDef {
        name: "laung",
        aliases: &["clove"],
        looks: "clove: a round head in two pointed sepals on a long tapering stem",
        params: &[param("head", 0.3, 0.2, 0.4, "head diameter ÷ height")],
        size_is: "height, stem end to head top",
        rules: &[],
        build: laung,
    },
    UnitDef {
        name: "champakali",
        aliases: &["champa-bud"],
        looks: "champa bud: a slender pointed arch on a round base",
        params: &[param("aspect", 0.34, 0.2, 0.6, "width ÷ height")],
        size_is: "height, base to point",
        rules: &[],
        build: champakali,
    },
];

// ----- construction helpers -------------------------------------------------------

fn line(from: DVec2, to: DVec2) -> Segment {
    Segment::Line { from, to }
}

/// The arc about `centre` from `from` to `to`, counter-clockwise or not; its radius is
/// `from`'s distance (the caller makes `to` lie on the same circle).
fn arc(centre: DVec2, from: DVec2, to: DVec2, ccw: bool) -> Segment {
    let a = (from - centre).to_angle();
    let b = (to - centre).to_angle();
    let sweep = if ccw {
        (b - a).rem_euclid(TAU)
    } else {
        -(a - b).rem_euclid(TAU)
    };
    Segment::Arc {
        centre,
        radius: from.distance(centre),
        start: a,
        sweep,
    }
}

fn full_circle(centre: DVec2, radius: f64) -> Segment {
    Segment::Arc {
        centre,
        radius,
        start: 0.0,
        sweep: TAU,
    }
}

fn mirror(p: DVec2) -> DVec2 {
    DVec2::new(-p.x, p.y)
}

/// A circle through `a` and `b` whose arc between them bulges `sagitta` to the left of
/// a→b (negative: to the right); returns (centre, radius).
fn circle_by_sagitta(a: DVec2, b: DVec2, sagitta: f64) -> (DVec2, f64) {
    let half = 0.5 * a.distance(b);
    let s = sagitta.abs();
    let radius = (half * half + s * s) / (2.0 * s);
    let left = (b - a).perp().normalize();
    let bulge = left * sagitta.signum();
    (0.5 * (a + b) - bulge * (radius - s), radius)
}

/// Where two circles cross, if they do.
fn circles_meet(c1: DVec2, r1: f64, c2: DVec2, r2: f64) -> Option<[DVec2; 2]> {
    let d = c1.distance(c2);
    if d == 0.0 || d > r1 + r2 || d < (r1 - r2).abs() {
        return None;
    }
    let a = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d);
    let h = (r1 * r1 - a * a).max(0.0).sqrt();
    let u = (c2 - c1) / d;
    let base = c1 + a * u;
    Some([base + h * u.perp(), base - h * u.perp()])
}

/// Where a tangent from `p` touches the circle: the touching point clockwise of the
/// direction to `p` as seen from the centre; `None` when `p` is not outside the circle.
fn tangent_point_right(p: DVec2, centre: DVec2, radius: f64) -> Option<DVec2> {
    let d = p - centre;
    let dist = d.length();
    if dist <= radius {
        return None;
    }
    let beta = (radius / dist).acos();
    Some(centre + radius * DVec2::from_angle(d.to_angle() - beta))
}

/// The first point where the segment a→b enters the circle, if it does.
fn line_enters_circle(a: DVec2, b: DVec2, centre: DVec2, radius: f64) -> Option<DVec2> {
    let d = b - a;
    let f = a - centre;
    let (qa, qb, qc) = (d.dot(d), 2.0 * f.dot(d), f.dot(f) - radius * radius);
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 || qc <= 0.0 {
        return None;
    }
    let t = (-qb - disc.sqrt()) / (2.0 * qa);
    (0.0..=1.0).contains(&t).then(|| a + t * d)
}

/// Scales `segments` so the profile stands `size` tall and centres it: on its bounds,
/// or (for units symmetric about a point) about the origin it was built around.
fn finish(
    name: &'static str,
    segments: Vec<Segment>,
    symmetry: Symmetry,
    size: f64,
    centre_on_bounds: bool,
) -> Result<Profile, String> {
    let raw = Profile {
        name: name.into(),
        segments,
        symmetry,
    };
    let (lo, hi) = raw.bounds();
    let height = hi.y - lo.y;
    if !(height.is_finite() && height > 0.0) {
        return Err("these parameters give no shape".into());
    }
    let scale = size / height;
    let centre = if centre_on_bounds {
        0.5 * (lo + hi)
    } else {
        DVec2::ZERO
    };
    Ok(raw.transformed(Similarity {
        scale,
        angle: 0.0,
        offset: -centre * scale,
    }))
}

// ----- the units --------------------------------------------------------------------

/// The paper's heart (pan): x = 16a·sin³θ, y = a(13cosθ − 5cos2θ − 2cos3θ − cos4θ),
/// θ over the whole turn, scaled so it stands `size` mm tall, centred on its bounds.
fn heart(size: f64, v: &Values) -> Result<Profile, String> {
    let widen = v.get("width_scale");
    // θ runs clockwise from the notch; t = −θ makes the boundary counter-clockwise.
    let f = move |t: f64| {
        let t = -t;
        DVec2::new(
            widen * 16.0 * t.sin().powi(3),
            13.0 * t.cos() - 5.0 * (2.0 * t).cos() - 2.0 * (3.0 * t).cos() - (4.0 * t).cos(),
        )
    };
    let curve = Segment::Curve {
        f: Arc::new(f),
        t0: 0.0,
        t1: TAU,
        spans: 16,
    };
    finish("heart", vec![curve], Symmetry::OneAxis, size, true)
}

fn circle(size: f64, _: &Values) -> Result<Profile, String> {
    Ok(Profile {
        name: "circle".into(),
        segments: vec![full_circle(DVec2::ZERO, size / 2.0)],
        symmetry: Symmetry::Circular,
    })
}

/// Jau: each arc passes through both tips (0, ±h) and one side (±w, 0); its centre sits
/// c = (h² − w²)/(2w) beyond the opposite side of the axis.
fn jau(size: f64, v: &Values) -> Result<Profile, String> {
    let (h, w) = (1.0, v.get("aspect"));
    let c = (h * h - w * w) / (2.0 * w);
    let (top, bottom) = (DVec2::new(0.0, h), DVec2::new(0.0, -h));
    let segments = vec![
        arc(DVec2::new(-c, 0.0), bottom, top, true),
        arc(DVec2::new(c, 0.0), top, bottom, true),
    ];
    finish("jau", segments, Symmetry::TwoAxes, size, true)
}

/// Bund: a circle of radius ρ at the bottom and the two tangents from the tip.
fn bund(size: f64, v: &Values) -> Result<Profile, String> {
    let rho = v.get("round");
    let centre = DVec2::new(0.0, rho);
    let tip = DVec2::new(0.0, 1.0);
    let right = tangent_point_right(tip, centre, rho).ok_or("the point lies inside the round")?;
    let left = mirror(right);
    let segments = vec![
        line(tip, left),
        arc(centre, left, right, true),
        line(right, tip),
    ];
    finish("bund", segments, Symmetry::OneAxis, size, true)
}

/// Chand: the outer circle less an inner one shifted along +x; two arcs between the
/// points where the circles cross.
fn chand(size: f64, v: &Values) -> Result<Profile, String> {
    let (inner, offset) = (v.get("inner"), v.get("offset"));
    if offset <= 1.0 - inner {
        return Err(format!(
            "offset {offset} must exceed 1 − inner = {}, or the inner disc cuts nothing away",
            1.0 - inner
        ));
    }
    let c_in = DVec2::new(offset, 0.0);
    let [top, bottom] = circles_meet(DVec2::ZERO, 1.0, c_in, inner)
        .ok_or("the two discs of the crescent do not cross")?;
    let (top, bottom) = if top.y > bottom.y {
        (top, bottom)
    } else {
        (bottom, top)
    };
    let segments = vec![
        arc(DVec2::ZERO, top, bottom, true),
        arc(c_in, bottom, top, false),
    ];
    finish(
        "chand",
        segments,
        Symmetry::CSphenoid { axis: 0.0 },
        size,
        true,
    )
}

/// TikhaPyala: a half-circle bowl, two concave flares tangent to it at its widest that
/// sweep out to the rim points, and a concave rim arc between the points.
fn tikha_pyala(size: f64, v: &Values) -> Result<Profile, String> {
    let (w, rb) = (v.get("aspect") / 2.0, v.get("bowl") / 2.0);
    let dip = v.get("dip") * 2.0 * w;
    let bowl = DVec2::new(0.0, -0.5 + rb);
    let widest = bowl + DVec2::new(rb, 0.0);
    let tip = DVec2::new(w, 0.5);
    // The flare's centre lies level with the bowl's centre, beyond its widest point, at
    // the distance that puts the rim point on the flare: ρ = |J − T|² / 2(w − r).
    let flare_r = widest.distance_squared(tip) / (2.0 * (w - rb));
    let flare = widest + DVec2::new(flare_r, 0.0);
    let rho = (w * w + dip * dip) / (2.0 * dip);
    let rim = DVec2::new(0.0, 0.5 - dip + rho);
    let segments = vec![
        arc(bowl, mirror(widest), widest, true),
        arc(flare, widest, tip, false),
        arc(rim, tip, mirror(tip), false),
        arc(mirror(flare), mirror(tip), mirror(widest), false),
    ];
    finish("tikha-pyala", segments, Symmetry::OneAxis, size, true)
}

/// TikhiChoki: points at (±1, 0) and (0, ±1); each side an arc about a centre (c, c) on
/// the diagonal, c = 1/(1 − tan(tip/2)). At tip 0 each is a quarter arc about a corner of
/// the square.
fn tikhi_choki(size: f64, v: &Values) -> Result<Profile, String> {
    let tip = v.get("tip_deg").to_radians();
    let c = 1.0 / (1.0 - (tip / 2.0).tan());
    let segments = (0..4)
        .map(|k| {
            let a = k as f64 * FRAC_PI_2;
            let (p, q) = (DVec2::from_angle(a), DVec2::from_angle(a + FRAC_PI_2));
            arc(c * (p + q), p, q, false)
        })
        .collect();
    finish("tikhi-choki", segments, Symmetry::TwoAxes, size, true)
}

/// GoleChofuliya: the union of four discs of radius p centred at 1 − p on the axes; the
/// notches lie on the diagonals where neighbouring petals cross.
fn gole_chofuliya(size: f64, v: &Values) -> Result<Profile, String> {
    let p = v.get("petal");
    let d = 1.0 - p;
    let s = (d + (2.0 * p * p - d * d).sqrt()) / 2f64.sqrt();
    let notch = |k: i32| s * DVec2::from_angle(f64::from(k) * FRAC_PI_2 + FRAC_PI_4);
    let segments = (0..4)
        .map(|k| {
            let c = d * DVec2::from_angle(f64::from(k) * FRAC_PI_2);
            arc(c, notch(k - 1), notch(k), true)
        })
        .collect();
    finish("gole-chofuliya", segments, Symmetry::TwoAxes, size, true)
}

/// GoleTrikon: corner arcs of radius r, each sweeping exactly 2π/3 (the paper's three
/// arcs), about the corners of an equilateral triangle, joined by their common tangents.
fn gole_trikon(size: f64, v: &Values) -> Result<Profile, String> {
    let r = v.get("round");
    let rc = 2.0 * (1.0 - r); // inradius 1 = rc/2 + r
    let corner = |k: usize| rc * DVec2::from_angle(FRAC_PI_2 + k as f64 * TAU / 3.0);
    let dir = |deg: f64| DVec2::from_angle(deg.to_radians());
    let mut segments = Vec::new();
    for k in 0..3 {
        let base = 120.0 * k as f64;
        let (c, next) = (corner(k), corner((k + 1) % 3));
        segments.push(arc(
            c,
            c + r * dir(30.0 + base),
            c + r * dir(150.0 + base),
            true,
        ));
        segments.push(line(
            c + r * dir(150.0 + base),
            next + r * dir(150.0 + base),
        ));
    }
    finish(
        "gole-trikon",
        segments,
        Symmetry::Rotational(3),
        size,
        false,
    )
}

/// Teda Chand: the left half of the unit disc, hollowed from (0, ±1) by an arc through
/// (−hollow, 0), centred on its bounds and then turned by the tilt.
fn teda_chand(size: f64, v: &Values) -> Result<Profile, String> {
    let h = v.get("hollow");
    let k = (1.0 - h * h) / (2.0 * h);
    let (top, bottom) = (DVec2::Y, -DVec2::Y);
    let segments = vec![
        arc(DVec2::ZERO, top, bottom, true),
        arc(DVec2::new(k, 0.0), bottom, top, false),
    ];
    let upright = finish(
        "teda-chand",
        segments,
        Symmetry::CSphenoid { axis: 0.0 },
        size,
        true,
    )?;
    Ok(upright.transformed(Similarity {
        scale: 1.0,
        angle: v.get("tilt_deg").to_radians(),
        offset: DVec2::ZERO,
    }))
}

/// KhanchKoyali: four quarter arcs, the paper's θ ranges. A body arc of radius 1 runs a
/// quarter turn to a point, a notch arc of radius k turns back inside it for a quarter,
/// and the half-turn of the pair closes the outline; tangent wherever it is smooth.
fn khanch_koyali(size: f64, v: &Values) -> Result<Profile, String> {
    let k = v.get("notch");
    let ca = DVec2::new(-(1.0 + k) / 2.0, -(1.0 - k) / 2.0);
    let cb = ca + DVec2::new(0.0, 1.0 - k);
    let at = |c: DVec2, r: f64, deg: f64| c + r * DVec2::from_angle(deg.to_radians());
    let half = [
        arc(ca, at(ca, 1.0, 0.0), at(ca, 1.0, 90.0), true),
        arc(cb, at(cb, k, 90.0), at(cb, k, 0.0), false),
    ];
    let turn = Similarity {
        scale: 1.0,
        angle: PI,
        offset: DVec2::ZERO,
    };
    let mut segments: Vec<Segment> = half.to_vec();
    segments.extend(half.iter().map(|s| s.transformed(turn)));
    // Stand it on end: the points from ±(1, −1) directions to ±y.
    let upright = Similarity {
        scale: 1.0,
        angle: -FRAC_PI_4,
        offset: DVec2::ZERO,
    };
    let segments = segments.iter().map(|s| s.transformed(upright)).collect();
    finish("khanch-koyali", segments, Symmetry::NSphenoid, size, false)
}

/// Ful: three lens petals from one base point (the centre upright, two spread) and a
/// round calyx over the base; the outline follows each part to where the next crosses it.
fn ful(size: f64, v: &Values) -> Result<Profile, String> {
    let (spread, len) = (v.get("spread_deg").to_radians(), v.get("petal"));
    let base = DVec2::ZERO;
    let tip_c = DVec2::new(0.0, 1.0);
    let tip_r = len * DVec2::new(spread.sin(), spread.cos());
    let (calyx, calyx_r) = (DVec2::new(0.0, -0.04), 0.16);
    // Centre petal, right side (bulging right of base→tip).
    let (cc, rc) = circle_by_sagitta(base, tip_c, -0.19);
    // Side petal: outer side bulges right of base→tip, inner side left.
    let (co, ro) = circle_by_sagitta(base, tip_r, -0.17 * len);
    let (ci, ri) = circle_by_sagitta(base, tip_r, 0.17 * len);
    let far_from_base = |pts: [DVec2; 2]| {
        if pts[0].length() > pts[1].length() {
            pts[0]
        } else {
            pts[1]
        }
    };
    let notch = far_from_base(
        circles_meet(cc, rc, ci, ri).ok_or("the side petal does not meet the centre petal")?,
    );
    let [j0, j1] =
        circles_meet(calyx, calyx_r, co, ro).ok_or("the side petal does not meet the calyx")?;
    let join = if j0.dot(tip_r) > j1.dot(tip_r) {
        j0
    } else {
        j1
    };
    let right = [
        arc(co, join, tip_r, true),
        arc(ci, tip_r, notch, true),
        arc(cc, notch, tip_c, true),
    ];
    let mut segments = vec![arc(calyx, mirror(join), join, true)];
    segments.extend(right.iter().cloned());
    segments.extend(right.iter().rev().map(Segment::mirrored));
    finish("ful", segments, Symmetry::Conjoined, size, true)
}

/// ChidiPatti: two side lobes and a top lobe (circles) that cross at notches, the top
/// one drawn by two tangents to an apex, and a tapering stem of two lines into the lobes.
fn chidi_patti(size: f64, v: &Values) -> Result<Profile, String> {
    let (apex_h, stem) = (v.get("apex"), v.get("stem"));
    let (side, side_r) = (DVec2::new(0.25, 0.0), 0.28);
    let (top, top_r) = (DVec2::new(0.0, 0.3), 0.25);
    let apex = top + DVec2::new(0.0, apex_h * top_r);
    let foot = DVec2::new(0.13, -0.3 - stem * 2.0 * (side.x + side_r) * 0.5);
    let aim = DVec2::new(0.03, 0.0);
    let join = line_enters_circle(foot, aim, side, side_r).ok_or("the stem misses the lobes")?;
    let [n0, n1] = circles_meet(side, side_r, top, top_r).ok_or("the lobes do not meet")?;
    let notch = if n0.length() > n1.length() { n0 } else { n1 };
    let touch = tangent_point_right(apex, top, top_r).ok_or("the apex lies inside its lobe")?;
    let right = [
        line(foot, join),
        arc(side, join, notch, true),
        arc(top, notch, touch, true),
        line(touch, apex),
    ];
    let mut segments = vec![line(mirror(foot), foot)];
    segments.extend(right.iter().cloned());
    segments.extend(right.iter().rev().map(Segment::mirrored));
    finish("chidi-patti", segments, Symmetry::Conjoined, size, true)
}

/// Keri: the magatama construction. A half circle of radius 1, a convex half circle of
/// radius 1 − b and a concave one of radius b along one diameter; the tail is the cusp
/// where the big and the concave circles touch. Stood with the tail up.
fn keri(size: f64, v: &Values) -> Result<Profile, String> {
    let b = v.get("curl");
    let a = 1.0 - b;
    let segments = [
        arc(
            DVec2::ZERO,
            DVec2::new(-1.0, 0.0),
            DVec2::new(1.0, 0.0),
            true,
        ),
        arc(
            DVec2::new(b, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(b - a, 0.0),
            true,
        ),
        arc(
            DVec2::new(b - 1.0, 0.0),
            DVec2::new(b - a, 0.0),
            DVec2::new(-1.0, 0.0),
            false,
        ),
    ];
    let up = Similarity {
        scale: 1.0,
        angle: -FRAC_PI_2,
        offset: DVec2::ZERO,
    };
    let segments = segments.iter().map(|s| s.transformed(up)).collect();
    finish("keri", segments, Symmetry::Asymmetric, size, true)
}

/// Kamal: a belly circle of radius w on the base, and two concave arcs tangent to it
/// whose centres lie level with the point, so both sides arrive upright: a flame point.
fn kamal(size: f64, v: &Values) -> Result<Profile, String> {
    let w = v.get("aspect") / 2.0;
    let belly = DVec2::new(0.0, w - 0.5);
    let tip = DVec2::new(0.0, 0.5);
    let rho = (1.0 - 2.0 * w) / (2.0 * w);
    let side = DVec2::new(rho, 0.5);
    let join = belly + w * (side - belly).normalize();
    let segments = vec![
        arc(mirror(side), tip, mirror(join), false),
        arc(belly, mirror(join), join, true),
        arc(side, join, tip, false),
    ];
    finish("kamal", segments, Symmetry::OneAxis, size, true)
}

/// PipalPatti: two lobe circles offset ±e that cross in a notch at the stalk, and two
/// concave arcs tangent to them with centres level with the tip (the drip tip).
fn pipal_patti(size: f64, v: &Values) -> Result<Profile, String> {
    let (aspect, n) = (v.get("aspect"), v.get("notch"));
    let q = aspect / (2.0 * (1.0 + n));
    let e = n * q;
    let lobe = DVec2::new(e, -0.5 + q);
    let tip = DVec2::new(0.0, 0.5);
    let d = tip.y - lobe.y;
    let rho = (e * e + d * d - q * q) / (2.0 * (e + q));
    let side = DVec2::new(rho, 0.5);
    let join = lobe + q * (side - lobe).normalize();
    let notch = DVec2::new(0.0, lobe.y - (q * q - e * e).sqrt());
    let segments = vec![
        arc(mirror(side), tip, mirror(join), false),
        arc(mirror(lobe), mirror(join), notch, true),
        arc(lobe, notch, join, true),
        arc(side, join, tip, false),
    ];
    finish("pipal-patti", segments, Symmetry::OneAxis, size, true)
}

/// Laung: a head circle (radius 1), two sepals (lines out to a point and back into the
/// head), and a stem of two tangents down to a small round end.
fn laung(size: f64, v: &Values) -> Result<Profile, String> {
    let head = v.get("head");
    let end_r = 0.12;
    let end = DVec2::new(0.0, -(2.0 / head - 1.0 - end_r));
    let into_head = DVec2::from_angle((-25f64).to_radians());
    let sepal = DVec2::new(1.3, -0.2);
    let neck = DVec2::new(0.3, -1.6);
    let touch = tangent_point_right(neck, end, end_r).ok_or("the stem end swallows the neck")?;
    let right = [line(touch, neck), line(neck, sepal), line(sepal, into_head)];
    let mut segments = vec![arc(end, mirror(touch), touch, true)];
    segments.extend(right.iter().cloned());
    segments.push(arc(DVec2::ZERO, into_head, mirror(into_head), true));
    segments.extend(right.iter().rev().map(Segment::mirrored));
    finish("laung", segments, Symmetry::OneAxis, size, true)
}

/// Champakali: a half circle base of radius b and two arcs tangent to it at its widest
/// points that meet in the tip (a pointed arch).
fn champakali(size: f64, v: &Values) -> Result<Profile, String> {
    let b = v.get("aspect") / 2.0;
    let base = DVec2::new(0.0, -0.5 + b);
    let tip = DVec2::new(0.0, 0.5);
    let d = tip.y - base.y;
    let rs = (b * b + d * d) / (2.0 * b);
    let side = base + DVec2::new(b - rs, 0.0);
    let widest = base + DVec2::new(b, 0.0);
    let segments = vec![
        arc(base, mirror(widest), widest, true),
        arc(side, widest, tip, true),
        arc(mirror(side), tip, mirror(widest), true),
    ];
    finish("champakali", segments, Symmetry::OneAxis, size, true)
}
