use std::collections::BTreeMap;
use std::f64::consts::PI;

use super::*;
use crate::units::{profile, UnitSpec};

fn params(kv: &[(&str, f64)]) -> BTreeMap<String, f64> {
    kv.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

/// Largest distance from either profile's boundary samples to the other's exact boundary.
fn hausdorff(a: &Profile, b: &Profile) -> f64 {
    let one = |p: &Profile, q: &Profile| {
        p.samples(100)
            .into_iter()
            .map(|s| q.distance_to(s))
            .fold(0.0, f64::max)
    };
    one(a, b).max(one(b, a))
}

#[test]
fn library_sketches_re_solve_to_the_closed_form_units_across_their_ranges() {
    let cases: &[(&str, &str, &[f64])] = &[
        ("jau", "aspect", &[0.1, 0.3, 0.45, 0.7, 0.95]),
        ("gole-trikon", "round", &[0.1, 0.25, 0.4, 0.7, 0.9]),
        ("tikhi-choki", "tip_deg", &[0.0, 10.0, 30.0, 45.0, 60.0]),
        ("khanch-koyali", "notch", &[0.2, 0.3, 0.5, 0.75]),
    ];
    for (unit, key, values) in cases {
        let sketch = library(unit).unwrap_or_else(|| panic!("{unit} has a sketch"));
        for &v in *values {
            for size in [3.0, 10.0] {
                let solved = sketch
                    .solve(&params(&[("size_mm", size), (key, v)]))
                    .unwrap_or_else(|e| panic!("{unit} {key}={v}: {e}"));
                let r = &solved.report;
                assert_eq!(r.status, "well-constrained", "{unit} {key}={v}: {r:?}");
                assert_eq!(r.dof, 0);
                let exact = profile(&UnitSpec::new(unit, size).with(key, v)).unwrap();
                // Both sit on their centre of symmetry (bounds, or the point a rotation
                // turns about): they must coincide without moving either.
                let d = hausdorff(&solved.profile, &exact);
                assert!(
                    d < 1e-9,
                    "{unit} {key}={v} size {size}: {d} mm from the closed form"
                );
                assert!((solved.profile.area() - exact.area()).abs() < 1e-9 * exact.area());
                assert!(solved.profile.closure_gap() < 1e-12);
            }
        }
    }
}

fn sketch(text: &str) -> Sketch {
    Sketch::parse(text, "t.toml").unwrap_or_else(|e| panic!("{e}"))
}

/// A rounded rectangle: four lines and four quarter arcs, tangent at every joint.
const ROUNDED_RECT: &str = r#"
[parameters]
w = 8
h = 5
r = 1.2
[points]
a = [1, 0]
b = [7, 0]
cb = [7, 1]
b2 = [8, 1]
c = [8, 4]
cc = [7, 4]
c2 = [7, 5]
d = [1, 5]
cd = [1, 4]
d2 = [0, 4]
a2 = [0, 1]
ca = [1, 1]
[[line]]
name = "bottom"
from = "a"
to = "b"
[[arc]]
name = "br"
centre = "cb"
start = "b"
end = "b2"
[[line]]
name = "right"
from = "b2"
to = "c"
[[arc]]
name = "tr"
centre = "cc"
start = "c"
end = "c2"
[[line]]
name = "top"
from = "c2"
to = "d"
[[arc]]
name = "tl"
centre = "cd"
start = "d"
end = "d2"
[[line]]
name = "left"
from = "d2"
to = "a2"
[[arc]]
name = "bl"
centre = "ca"
start = "a2"
end = "a"
[[constraint]]
kind = "fix"
on = ["ca"]
at = [0, 0]
[[constraint]]
kind = "horizontal"
on = ["bottom"]
[[constraint]]
kind = "tangent"
on = ["bottom", "br"]
[[constraint]]
kind = "tangent"
on = ["right", "br"]
[[constraint]]
kind = "tangent"
on = ["right", "tr"]
[[constraint]]
kind = "tangent"
on = ["top", "tr"]
[[constraint]]
kind = "tangent"
on = ["top", "tl"]
[[constraint]]
kind = "tangent"
on = ["left", "tl"]
[[constraint]]
kind = "tangent"
on = ["left", "bl"]
[[constraint]]
kind = "tangent"
on = ["bottom", "bl"]
[[constraint]]
kind = "radius"
on = ["bl"]
value = "r"
[[constraint]]
kind = "equal_radius"
on = ["bl", "br"]
[[constraint]]
kind = "equal_radius"
on = ["br", "tr"]
[[constraint]]
kind = "equal_radius"
on = ["tr", "tl"]
[[constraint]]
kind = "vertical"
on = ["right"]
[[constraint]]
kind = "vertical"
on = ["left"]
[[constraint]]
kind = "horizontal"
on = ["top"]
[[constraint]]
kind = "distance"
on = ["d2", "right"]
value = "w"
[[constraint]]
kind = "distance"
on = ["a", "top"]
value = "h"
"#;

#[test]
fn a_rounded_rectangle_solves_to_its_closed_form() {
    let s = sketch(ROUNDED_RECT);
    for (w, h, r) in [(8.0, 5.0, 1.2), (12.0, 3.0, 0.5), (6.0, 6.0, 2.9)] {
        let solved = s.solve(&params(&[("w", w), ("h", h), ("r", r)])).unwrap();
        assert_eq!(
            solved.report.status, "well-constrained",
            "{:?}",
            solved.report
        );
        let p = &solved.profile;
        let (lo, hi) = p.bounds();
        assert!(((hi.x - lo.x) - w).abs() < 1e-9 && ((hi.y - lo.y) - h).abs() < 1e-9);
        // w·h less the four corners' (r² − πr²/4).
        let area = w * h - (4.0 - PI) * r * r;
        assert!((p.area() - area).abs() < 1e-9, "{} vs {area}", p.area());
        // The fixed corner centre: at the origin before centring.
        assert!(solved.points["ca"].length() < 1e-12);
    }
}

#[test]
fn a_tangent_arc_chain_solves_to_its_closed_form() {
    // An S of two half-circles, radius 2 then 1, tangent where they meet, closed by a
    // line: the second arc's end lies 2·2 + 2·1 = 6 mm from the first arc's start.
    let text = r#"
[points]
p0 = [0, 0]
c1 = [2, 0.1]
p1 = [4, 0]
c2 = [5, -0.1]
p2 = [6, 0]
[[arc]]
name = "big"
centre = "c1"
start = "p1"
end = "p0"
construction = true
[[arc]]
name = "small"
centre = "c2"
start = "p1"
end = "p2"
construction = true
[[constraint]]
kind = "fix"
on = ["p0"]
[[constraint]]
kind = "horizontal"
on = ["p0", "c1"]
[[constraint]]
kind = "radius"
on = ["big"]
value = 2
[[constraint]]
kind = "radius"
on = ["small"]
value = 1
[[constraint]]
kind = "tangent"
on = ["big", "small"]
[[constraint]]
kind = "horizontal"
on = ["c1", "c2"]
[[constraint]]
kind = "horizontal"
on = ["c2", "p2"]
[[circle]]
name = "dot"
centre = "c1"
radius = 0.5
[[constraint]]
kind = "radius"
on = ["dot"]
value = 0.5
"#;
    let solved = sketch(text).solve(&BTreeMap::new()).unwrap();
    assert_eq!(
        solved.report.status, "well-constrained",
        "{:?}",
        solved.report
    );
    let p = &solved.points;
    assert!((p["c1"] - DVec2::new(2.0, 0.0)).length() < 1e-9);
    assert!((p["p1"] - DVec2::new(4.0, 0.0)).length() < 1e-9);
    assert!((p["c2"] - DVec2::new(5.0, 0.0)).length() < 1e-9);
    assert!((p["p2"] - DVec2::new(6.0, 0.0)).length() < 1e-9);
    // The outline is the one circle left that is not construction: the dot.
    assert!((solved.profile.area() - PI * 0.25).abs() < 1e-12);
}

#[test]
fn an_equilateral_rounded_triangle_solves_to_its_closed_form() {
    let s = library("gole-trikon").unwrap();
    let solved = s
        .solve(&params(&[("size_mm", 6.0), ("round", 0.5)]))
        .unwrap();
    // Inradius ρ = H/(3 − round) = 2.4, corner radius 1.2, corner centres 2(ρ − r) = 2.4
    // from the middle: area = triangle of centres + r × its perimeter + πr².
    let (rho, r) = (6.0 / 2.5, 1.2);
    let rc = 2.0 * (rho - r);
    let side = rc * 3f64.sqrt();
    let area = 3f64.sqrt() / 4.0 * side * side + r * 3.0 * side + PI * r * r;
    assert!(
        (solved.profile.area() - area).abs() < 1e-9,
        "{}",
        solved.profile.area()
    );
    assert!(solved.points["c0"].distance(solved.points["o"]) - rc < 1e-9);
}

const TRIANGLE: &str = r#"
[points]
a = [0, 0]
b = [4, 0.2]
c = [2, 3]
[[line]]
name = "ab"
from = "a"
to = "b"
[[line]]
name = "bc"
from = "b"
to = "c"
[[line]]
name = "ca"
from = "c"
to = "a"
"#;

#[test]
fn under_constrained_sketches_say_what_can_still_move() {
    let text = format!("{TRIANGLE}[[constraint]]\nkind = \"fix\"\non = [\"a\"]\n[[constraint]]\nkind = \"horizontal\"\non = [\"ab\"]\n");
    let solved = sketch(&text).solve(&BTreeMap::new()).unwrap();
    let r = &solved.report;
    // 6 unknowns, 3 equations: b slides along its line, c anywhere.
    assert_eq!(
        (r.status.as_str(), r.dof),
        ("under-constrained", 3),
        "{r:?}"
    );
    assert_eq!(r.movable, ["b", "c"]);
    // Minimum change: c stays where it was drawn, b only drops to the line.
    assert!((solved.points["c"] - DVec2::new(2.0, 3.0)).length() < 1e-9);
    assert!((solved.points["b"].y).abs() < 1e-12 && (solved.points["b"].x - 4.0).abs() < 0.02);
}

#[test]
fn redundant_constraints_are_named_with_what_implies_them() {
    let text = format!(
        "{TRIANGLE}[[constraint]]\nkind = \"fix\"\non = [\"a\"]\n[[constraint]]\nkind = \"horizontal\"\non = [\"ab\"]\n\
         [[constraint]]\nkind = \"length\"\non = [\"ab\"]\nvalue = 4\n[[constraint]]\nkind = \"fix\"\non = [\"b\"]\nat = [4, 0]\n"
    );
    let solved = sketch(&text).solve(&BTreeMap::new()).unwrap();
    let r = &solved.report;
    assert_eq!(r.status, "over-constrained", "{r:?}");
    let all = r.redundant.join(" | ");
    assert!(all.contains("constraint[3] fix b"), "{all}");
    assert!(
        all.contains("implied by") && all.contains("constraint[2] length ab = 4"),
        "{all}"
    );
}

#[test]
fn conflicting_constraints_are_named_and_the_sketch_refused() {
    let text = format!(
        "{TRIANGLE}[[constraint]]\nkind = \"fix\"\non = [\"a\"]\n[[constraint]]\nkind = \"horizontal\"\non = [\"ab\"]\n\
         [[constraint]]\nkind = \"length\"\non = [\"ab\"]\nvalue = 4\n[[constraint]]\nkind = \"distance\"\non = [\"a\", \"b\"]\nvalue = 5\n"
    );
    let e = sketch(&text).solve(&BTreeMap::new()).unwrap_err();
    let SketchError::Unsolvable {
        message, report, ..
    } = &e
    else {
        panic!("{e}")
    };
    assert_eq!(report.status, "inconsistent");
    assert!(message.contains("cannot all hold"), "{message}");
    let c = report.conflicting.join(" | ");
    assert!(
        c.contains("constraint[2] length ab = 4") && c.contains("constraint[3] distance a b = 5"),
        "{c}"
    );
}

#[test]
fn an_open_outline_says_where() {
    let text = TRIANGLE.replace("[[line]]\nname = \"ca\"\nfrom = \"c\"\nto = \"a\"\n", "");
    let e = sketch(&text)
        .solve(&BTreeMap::new())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("point \"a\" at (0.0000, 0.0000) ends one curve and starts none"),
        "{e}"
    );
}

#[test]
fn bad_sketch_files_are_refused_naming_the_key() {
    for (text, want) in [
        (TRIANGLE.replace("to = \"b\"", "to = \"q\""), "line[0].to = \"q\": a point: a, b, c"),
        (format!("{TRIANGLE}[[constraint]]\nkind = \"glued\"\non = [\"a\"]\n"), "constraint[0].kind = \"glued\": allowed: coincident"),
        (format!("{TRIANGLE}[[constraint]]\nkind = \"tangent\"\non = [\"a\", \"ab\"]\n"), "constraint[0].on = [point, line]: tangent takes line, arc or circle"),
        (format!("{TRIANGLE}[[constraint]]\nkind = \"length\"\non = [\"ab\"]\nvalue = \"size * 2\"\n"), "unknown parameter \"size\""),
        (format!("{TRIANGLE}[[constraint]]\nkind = \"length\"\non = [\"ab\"]\n"), "length needs a value"),
        (format!("{TRIANGLE}[[constraint]]\nkind = \"vertical\"\non = [\"ab\"]\nvalue = 3\n"), "vertical takes no value"),
        (TRIANGLE.replace("[points]", "[points]\nab = [1, 1]"), "each point, line, arc and circle needs its own name"),
    ] {
        let e = match Sketch::parse(&text, "t.toml") {
            Err(e) => e.to_string(),
            Ok(s) => s.solve(&BTreeMap::new()).err().map(|e| e.to_string()).unwrap_or_default(),
        };
        assert!(e.contains(want), "want {want:?}, got {e}");
    }
    let e = library("jau")
        .unwrap()
        .solve(&params(&[("lobe", 1.0)]))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("parameters of this sketch: aspect, size_mm"),
        "{e}"
    );
}

#[test]
fn two_hundred_constraints_solve() {
    let s = Sketch::parse(
        include_str!("../../../../designs/sketches/stress-truss.toml"),
        "truss",
    )
    .unwrap();
    assert!(
        s.raw.constraints.len() >= 200,
        "{}",
        s.raw.constraints.len()
    );
    let solved = s.solve(&BTreeMap::new()).unwrap();
    let r = &solved.report;
    assert_eq!(r.status, "well-constrained", "{r:?}");
    // Equilateral triangles of side 2: every top point at height √3, one step apart.
    for i in 0..=50 {
        let t = solved.points[&format!("t{i}")];
        assert!((t.y - 3f64.sqrt()).abs() < 1e-9 && (t.x - (2 * i + 1) as f64).abs() < 1e-9);
    }
}

#[test]
fn every_constraint_kind_holds_at_the_solution() {
    let text = r#"
[points]
a = [0, 0]
b = [4.1, 0.2]
c = [4.2, 2.9]
d = [1.3, 3.1]
m = [2.1, 0.1]
p = [2.2, 3.2]
e1 = [5, 3.1]
e2 = [6, 2.8]
q = [2.3, 0.3]
s1 = [1.4, 1.6]
s2 = [2.6, 1.4]
z = [6.4, 2.9]
[[line]]
name = "ab"
from = "a"
to = "b"
[[line]]
name = "bc"
from = "b"
to = "c"
[[line]]
name = "cd"
from = "c"
to = "d"
[[line]]
name = "da"
from = "d"
to = "a"
[[line]]
name = "ad"
from = "a"
to = "d"
construction = true
[[line]]
name = "ext"
from = "e1"
to = "e2"
construction = true
[[line]]
name = "axis"
from = "m"
to = "p"
construction = true
[[circle]]
name = "k1"
centre = "m"
radius = 0.5
construction = true
[[circle]]
name = "k2"
centre = "q"
radius = 0.2
construction = true
[[constraint]]
kind = "fix"
on = ["a"]
at = [0, 0]
[[constraint]]
kind = "horizontal"
on = ["ab"]
[[constraint]]
kind = "length"
on = ["ab"]
value = 4
[[constraint]]
kind = "perpendicular"
on = ["ab", "bc"]
[[constraint]]
kind = "length"
on = ["bc"]
value = 3
[[constraint]]
kind = "parallel"
on = ["cd", "ab"]
[[constraint]]
kind = "angle"
on = ["ab", "ad"]
value = 70
[[constraint]]
kind = "midpoint"
on = ["m", "ab"]
[[constraint]]
kind = "point_on_line"
on = ["p", "cd"]
[[constraint]]
kind = "vertical"
on = ["m", "p"]
[[constraint]]
kind = "collinear"
on = ["cd", "ext"]
[[constraint]]
kind = "distance"
on = ["c", "e1"]
value = 1
[[constraint]]
kind = "length"
on = ["ext"]
value = 1.5
[[constraint]]
kind = "diameter"
on = ["k1"]
value = 1.2
[[constraint]]
kind = "concentric"
on = ["k1", "k2"]
[[constraint]]
kind = "radius"
on = ["k2"]
value = 0.3
[[constraint]]
kind = "point_on_circle"
on = ["s1", "k1"]
[[constraint]]
kind = "horizontal"
on = ["m", "s1"]
[[constraint]]
kind = "symmetric"
on = ["s1", "s2", "axis"]
[[constraint]]
kind = "coincident"
on = ["z", "e2"]
"#;
    let solved = sketch(text).solve(&BTreeMap::new()).unwrap();
    let r = &solved.report;
    assert_eq!(r.status, "well-constrained", "{r:?}");
    let p = &solved.points;
    let near = |a: DVec2, b: (f64, f64)| (a - DVec2::new(b.0, b.1)).length() < 1e-9;
    let d_x = 3.0 / 70f64.to_radians().tan();
    for (name, want) in [
        ("b", (4.0, 0.0)),
        ("c", (4.0, 3.0)),
        ("d", (d_x, 3.0)),
        ("m", (2.0, 0.0)),
        ("p", (2.0, 3.0)),
        ("e1", (5.0, 3.0)),
        ("e2", (6.5, 3.0)),
        ("q", (2.0, 0.0)),
        ("s1", (1.4, 0.0)),
        ("s2", (2.6, 0.0)),
        ("z", (6.5, 3.0)),
    ] {
        assert!(near(p[name], want), "{name} at {}, want {want:?}", p[name]);
    }
    let radius = |n: &str| solved.arcs.iter().find(|a| a.0 == n).map(|a| a.2).unwrap();
    assert!((radius("k1") - 0.6).abs() < 1e-12 && (radius("k2") - 0.3).abs() < 1e-12);
    // The outline is the quadrilateral: a trapezium of parallel sides 4 and 4 − d_x, height 3.
    let area = 0.5 * (4.0 + (4.0 - d_x)) * 3.0;
    assert!(
        (solved.profile.area() - area).abs() < 1e-9,
        "{}",
        solved.profile.area()
    );
}
