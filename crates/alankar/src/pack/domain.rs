//! What bubbles are packed on: a domain of fixed vertices, boundary curves and at most one
//! face, each an entity bubbles stay on. Faces are parametric (a [`Surface`] trimmed by an
//! inside test) or the sphere, which no single chart covers without poles.

use std::f64::consts::{PI, TAU};

use glam::{DVec2, DVec3};

use crate::surface::{Domain as ParamBox, Surface};

/// A face bubbles relax over. A bubble's state is a `DVec3`: the parameters (u, v, 0) for
/// a parametric face, the unit vector for the sphere.
pub trait Face: Sync {
    /// The point of a state, mm.
    fn point(&self, s: DVec3) -> DVec3;
    /// The state moved by the small displacement `dx` (its tangential part), still on
    /// the face; None when the move would leave the face.
    fn moved(&self, s: DVec3, dx: DVec3) -> Option<DVec3>;
    /// The chart initial placement works in: a rectangle `chart_box`, closed on itself
    /// along the axes `periods` gives, with `area_density(c)` mm² of face per unit chart
    /// area.
    fn to_chart(&self, s: DVec3) -> DVec2;
    /// The state at chart point `c`, when it lies on the face.
    fn chart_to_state(&self, c: DVec2) -> Option<DVec3>;
    /// The chart's rectangle.
    fn chart_box(&self) -> (DVec2, DVec2);
    /// Chart periods along x and y, where the face closes on itself.
    fn periods(&self) -> (Option<f64>, Option<f64>);
    /// Face area per unit chart area at `c`.
    fn area_density(&self, c: DVec2) -> f64 {
        let m = self.chart_stretch(c);
        m.x * m.y
    }
    /// Face millimetres per chart unit along the chart's x and y at `c` (the chart's axes
    /// are square to each other on the face).
    fn chart_stretch(&self, c: DVec2) -> DVec2;
    /// The largest principal curvature's magnitude at a state, 1/mm.
    fn curvature(&self, s: DVec3) -> f64;
    /// The face's unit normal at a state.
    fn normal(&self, s: DVec3) -> DVec3;
    /// Whether the chart's bottom and top edges are single points on the face (the
    /// sphere's poles): such a face is triangulated by stereographic projection instead.
    fn closes_at_chart_ends(&self) -> bool {
        false
    }
}

/// A parametric face: a surface over its parameter box, trimmed by `inside` (the unit
/// disk in the square [−1, 1]², a pendant's outline, …).
pub struct ParamFace<S: Surface> {
    /// The surface.
    pub surface: S,
    /// Whether parameters (u, v) lie on the face.
    pub inside: Box<dyn Fn(DVec2) -> bool + Sync>,
    /// Chart units per parameter unit along u and v (about mm, so the chart is near
    /// isometric).
    pub scale: DVec2,
}

impl<S: Surface> ParamFace<S> {
    /// The whole parameter box, the chart scaled by the metric at its middle.
    pub fn whole(surface: S) -> Self {
        let d = surface.domain();
        let mid = DVec2::new(0.5 * (d.u.0 + d.u.1), 0.5 * (d.v.0 + d.v.1));
        let (su, sv) = surface.partials(mid);
        Self {
            surface,
            inside: Box::new(|_| true),
            scale: DVec2::new(su.length(), sv.length()),
        }
    }

    fn bounds(&self) -> ParamBox {
        self.surface.domain()
    }

    /// The parameters wrapped into the box along periodic directions, and whether they
    /// lie on the face.
    fn settle(&self, uv: DVec2) -> Option<DVec2> {
        let d = self.bounds();
        let wrap = |x: f64, (a, b): (f64, f64), periodic: bool| {
            if periodic {
                a + (x - a).rem_euclid(b - a)
            } else {
                x
            }
        };
        let uv = DVec2::new(wrap(uv.x, d.u, d.periodic_u), wrap(uv.y, d.v, d.periodic_v));
        let in_box = (d.periodic_u || (d.u.0..=d.u.1).contains(&uv.x))
            && (d.periodic_v || (d.v.0..=d.v.1).contains(&uv.y));
        (in_box && (self.inside)(uv)).then_some(uv)
    }
}

impl<S: Surface> Face for ParamFace<S> {
    fn point(&self, s: DVec3) -> DVec3 {
        self.surface.point(s.truncate())
    }

    fn moved(&self, s: DVec3, dx: DVec3) -> Option<DVec3> {
        let uv = s.truncate();
        let (su, sv) = self.surface.partials(uv);
        // Least squares: [su sv]·δ = dx.
        let (a, b, c) = (su.dot(su), su.dot(sv), sv.dot(sv));
        let (p, q) = (su.dot(dx), sv.dot(dx));
        let det = a * c - b * b;
        if det.is_nan() || det <= 0.0 {
            return None;
        }
        let delta = DVec2::new(c * p - b * q, a * q - b * p) / det;
        self.settle(uv + delta).map(|w| w.extend(0.0))
    }

    fn to_chart(&self, s: DVec3) -> DVec2 {
        s.truncate() * self.scale
    }

    fn chart_to_state(&self, c: DVec2) -> Option<DVec3> {
        self.settle(c / self.scale).map(|w| w.extend(0.0))
    }

    fn chart_box(&self) -> (DVec2, DVec2) {
        let d = self.bounds();
        (
            DVec2::new(d.u.0, d.v.0) * self.scale,
            DVec2::new(d.u.1, d.v.1) * self.scale,
        )
    }

    fn periods(&self) -> (Option<f64>, Option<f64>) {
        let d = self.bounds();
        (
            d.periodic_u.then_some((d.u.1 - d.u.0) * self.scale.x),
            d.periodic_v.then_some((d.v.1 - d.v.0) * self.scale.y),
        )
    }

    fn area_density(&self, c: DVec2) -> f64 {
        let (su, sv) = self.surface.partials(c / self.scale);
        su.cross(sv).length() / (self.scale.x * self.scale.y)
    }

    fn chart_stretch(&self, c: DVec2) -> DVec2 {
        let (su, sv) = self.surface.partials(c / self.scale);
        DVec2::new(su.length(), sv.length()) / self.scale
    }

    fn curvature(&self, s: DVec3) -> f64 {
        // Second differences along u, v and the diagonals, their normal parts over the
        // squared step lengths; the step, 1/100 of the parameter range (about the size
        // field's grid), smooths over the facet-scale kinks of a face built on a polygon
        // (a star-shaped pendant's dome creases faintly along each vertex's ray).
        let uv = s.truncate();
        let d = self.surface.domain();
        let h = 1e-2 * (d.u.1 - d.u.0).max(d.v.1 - d.v.0);
        let n = self.normal(s);
        let p0 = self.surface.point(uv);
        [DVec2::X, DVec2::Y, DVec2::ONE, DVec2::new(1.0, -1.0)]
            .iter()
            .map(|&dir| {
                let (a, b) = (
                    self.surface.point(uv + h * dir),
                    self.surface.point(uv - h * dir),
                );
                let step = 0.5 * a.distance(b);
                ((a + b - 2.0 * p0).dot(n) / (step * step)).abs()
            })
            .fold(0.0, f64::max)
    }

    fn normal(&self, s: DVec3) -> DVec3 {
        self.surface.normal(s.truncate())
    }
}

/// The unit sphere (or of `radius`), whole: states are unit vectors; the chart is the
/// equal-area cylindrical one (longitude, z), closed round the axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereFace {
    /// Radius, mm.
    pub radius: f64,
}

impl Face for SphereFace {
    fn point(&self, s: DVec3) -> DVec3 {
        self.radius * s
    }

    fn moved(&self, s: DVec3, dx: DVec3) -> Option<DVec3> {
        let t = dx - dx.dot(s) * s;
        Some((s + t / self.radius).normalize())
    }

    fn to_chart(&self, s: DVec3) -> DVec2 {
        DVec2::new(s.y.atan2(s.x).rem_euclid(TAU), s.z) * self.radius
    }

    fn chart_to_state(&self, c: DVec2) -> Option<DVec3> {
        let (phi, z) = (c.x / self.radius, (c.y / self.radius).clamp(-1.0, 1.0));
        let rho = (1.0 - z * z).max(0.0).sqrt();
        Some(DVec3::new(rho * phi.cos(), rho * phi.sin(), z))
    }

    fn chart_box(&self) -> (DVec2, DVec2) {
        (
            DVec2::new(0.0, -self.radius),
            DVec2::new(TAU * self.radius, self.radius),
        )
    }

    fn periods(&self) -> (Option<f64>, Option<f64>) {
        (Some(TAU * self.radius), None)
    }

    fn area_density(&self, _c: DVec2) -> f64 {
        1.0
    }

    fn chart_stretch(&self, c: DVec2) -> DVec2 {
        let z = (c.y / self.radius).clamp(-1.0, 1.0);
        let rho = (1.0 - z * z).max(1e-12).sqrt();
        DVec2::new(rho, 1.0 / rho)
    }

    fn curvature(&self, _s: DVec3) -> f64 {
        1.0 / self.radius
    }

    fn normal(&self, s: DVec3) -> DVec3 {
        s
    }

    fn closes_at_chart_ends(&self) -> bool {
        true
    }
}

/// A boundary curve of the domain, drawn in the face's states: `at(t)` for t in [0, 1];
/// an open curve runs between two of the domain's vertices (its ends are theirs).
pub struct Edge {
    /// The face state at t.
    pub at: Box<dyn Fn(f64) -> DVec3 + Sync>,
    /// Whether it closes on itself (a circle) rather than running vertex to vertex.
    pub closed: bool,
    /// The vertices an open curve runs from and to.
    pub ends: Option<(usize, usize)>,
}

impl Edge {
    /// The closed row v = `v` of a face periodic in u (a band's or cylinder's edge).
    pub fn row(v: f64) -> Self {
        Self {
            at: Box::new(move |t| DVec3::new(t, v, 0.0)),
            closed: true,
            ends: None,
        }
    }
}

/// A domain: vertices, boundary curves and a face, packed in that order.
pub struct Domain {
    /// What the domain is, for reports.
    pub name: String,
    /// Fixed points, as face states.
    pub vertices: Vec<DVec3>,
    /// Boundary curves.
    pub edges: Vec<Edge>,
    /// The face.
    pub face: Box<dyn Face>,
    /// The face's area, mm² (for expected counts).
    pub area: f64,
}

/// The plane z = 0 over a parameter box (x, y) = (u, v).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// The box.
    pub lo: DVec2,
    /// The box.
    pub hi: DVec2,
}

impl Surface for Plane {
    fn point(&self, uv: DVec2) -> DVec3 {
        uv.extend(0.0)
    }
    fn normal(&self, _uv: DVec2) -> DVec3 {
        DVec3::Z
    }
    fn partials(&self, _uv: DVec2) -> (DVec3, DVec3) {
        (DVec3::X, DVec3::Y)
    }
    fn domain(&self) -> ParamBox {
        ParamBox {
            u: (self.lo.x, self.hi.x),
            v: (self.lo.y, self.hi.y),
            periodic_u: false,
            periodic_v: false,
        }
    }
    fn min_curvature_radius(&self) -> f64 {
        f64::INFINITY
    }
}

/// A torus about z: major radius `major`, tube `minor`; u round the axis, v round the
/// tube, both periodic on [0, 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Torus {
    /// Major radius, mm.
    pub major: f64,
    /// Tube radius, mm.
    pub minor: f64,
}

impl Surface for Torus {
    fn point(&self, uv: DVec2) -> DVec3 {
        let (su, cu) = (TAU * uv.x).sin_cos();
        let (sv, cv) = (TAU * uv.y).sin_cos();
        let r = self.major + self.minor * cv;
        DVec3::new(r * cu, r * su, self.minor * sv)
    }
    fn normal(&self, uv: DVec2) -> DVec3 {
        let (su, cu) = (TAU * uv.x).sin_cos();
        let (sv, cv) = (TAU * uv.y).sin_cos();
        DVec3::new(cv * cu, cv * su, sv)
    }
    fn partials(&self, uv: DVec2) -> (DVec3, DVec3) {
        let (su, cu) = (TAU * uv.x).sin_cos();
        let (sv, cv) = (TAU * uv.y).sin_cos();
        let r = self.major + self.minor * cv;
        (
            TAU * r * DVec3::new(-su, cu, 0.0),
            TAU * self.minor * DVec3::new(-sv * cu, -sv * su, cv),
        )
    }
    fn domain(&self) -> ParamBox {
        ParamBox {
            u: (0.0, 1.0),
            v: (0.0, 1.0),
            periodic_u: true,
            periodic_v: true,
        }
    }
    fn min_curvature_radius(&self) -> f64 {
        self.minor
    }
}

/// The reference domains the packing is measured on (beside gmsh in the packing bench,
/// and by `alankar pack --surface`): `disk` (unit disk), `square` (unit square),
/// `cylinder` (radius 0.5, height 2, open), `sphere` (unit), `torus` (R 1, r 0.3).
pub fn reference_domain(name: &str) -> Option<Domain> {
    Some(match name {
        "disk" => Domain {
            name: "unit disk".into(),
            vertices: Vec::new(),
            edges: vec![Edge {
                at: Box::new(|t| {
                    let (s, c) = (TAU * t).sin_cos();
                    DVec3::new(c, s, 0.0)
                }),
                closed: true,
                ends: None,
            }],
            face: Box::new(ParamFace {
                surface: Plane {
                    lo: DVec2::splat(-1.0),
                    hi: DVec2::splat(1.0),
                },
                // The boundary circle itself is on the face (its bubbles sit there).
                inside: Box::new(|p| p.length_squared() <= 1.0 + 1e-12),
                scale: DVec2::ONE,
            }),
            area: PI,
        },
        "square" => {
            let c = [
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(1.0, 0.0, 0.0),
                DVec3::new(1.0, 1.0, 0.0),
                DVec3::new(0.0, 1.0, 0.0),
            ];
            Domain {
                name: "unit square".into(),
                vertices: c.to_vec(),
                edges: (0..4)
                    .map(|i| {
                        let (a, b) = (c[i], c[(i + 1) % 4]);
                        Edge {
                            at: Box::new(move |t| a.lerp(b, t)) as Box<dyn Fn(f64) -> DVec3 + Sync>,
                            closed: false,
                            ends: Some((i, (i + 1) % 4)),
                        }
                    })
                    .collect(),
                face: Box::new(ParamFace::whole(Plane {
                    lo: DVec2::ZERO,
                    hi: DVec2::ONE,
                })),
                area: 1.0,
            }
        }
        "cylinder" => Domain {
            name: "open cylinder r 0.5, h 2".into(),
            vertices: Vec::new(),
            edges: vec![Edge::row(0.0), Edge::row(1.0)],
            face: Box::new(ParamFace::whole(crate::surface::Cylinder {
                radius: 0.5,
                height: 2.0,
            })),
            area: TAU * 0.5 * 2.0,
        },
        "sphere" => Domain {
            name: "unit sphere".into(),
            vertices: Vec::new(),
            edges: Vec::new(),
            face: Box::new(SphereFace { radius: 1.0 }),
            area: 4.0 * PI,
        },
        "torus" => {
            let t = Torus {
                major: 1.0,
                minor: 0.3,
            };
            Domain {
                name: "torus R 1, r 0.3".into(),
                vertices: Vec::new(),
                edges: Vec::new(),
                face: Box::new(ParamFace {
                    surface: t,
                    inside: Box::new(|_| true),
                    // Chart in mm at the tube's mean radius.
                    scale: DVec2::new(TAU * t.major, TAU * t.minor),
                }),
                area: 4.0 * PI * PI * t.major * t.minor,
            }
        }
        _ => return None,
    })
}

/// The names [`reference_domain`] knows.
pub const REFERENCE_DOMAINS: &[&str] = &["disk", "square", "cylinder", "sphere", "torus"];
