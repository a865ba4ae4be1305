//! Clusters: several units arranged into one motif group — circular (rings of units about
//! a centre, optionally a different unit at the centre, alternating units, several rings)
//! and rectangular (rows × columns with a pitch, staggered rows, mirrored columns).
//! Clusters mix units freely and nest.
//!
//! Uses [`crate::units`]. Everything here is plane geometry in the cluster's own frame,
//! mm, its "up" along +y; a pattern places the whole group.

use std::f64::consts::{FRAC_PI_2, TAU};
use std::sync::Arc;

use glam::DVec2;

use crate::element::Element;
use crate::geom::Outline;

/// Where an element sits in its cluster: mirrored in the y axis first (when `mirror`),
/// then turned by `angle` radians, then moved by `offset` mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Translation, mm.
    pub offset: DVec2,
    /// Rotation, radians counter-clockwise.
    pub angle: f64,
    /// Mirrored left–right before turning.
    pub mirror: bool,
}

impl Pose {
    /// No move at all.
    pub const IDENTITY: Pose = Pose {
        offset: DVec2::ZERO,
        angle: 0.0,
        mirror: false,
    };

    /// A pose at `offset`, turned by `angle`.
    pub fn at(offset: DVec2, angle: f64) -> Self {
        Self {
            offset,
            angle,
            mirror: false,
        }
    }

    /// Applies the pose to a point.
    pub fn apply(&self, p: DVec2) -> DVec2 {
        let q = if self.mirror {
            DVec2::new(-p.x, p.y)
        } else {
            p
        };
        DVec2::from_angle(self.angle).rotate(q) + self.offset
    }

    /// This pose followed by `outer`: `outer.apply(self.apply(p))`.
    pub fn then(&self, outer: &Pose) -> Pose {
        // A mirror turns later rotations round: M·R(a) = R(−a)·M.
        let angle = if outer.mirror {
            -self.angle
        } else {
            self.angle
        };
        Pose {
            offset: outer.apply(self.offset),
            angle: outer.angle + angle,
            mirror: self.mirror != outer.mirror,
        }
    }

    /// `outline` moved by the pose, still counter-clockwise.
    pub fn place(&self, outline: &Outline) -> Outline {
        Outline::new(outline.points.iter().map(|p| self.apply(*p)).collect())
    }
}

/// What a cluster places at each of its positions.
#[derive(Clone, Debug)]
pub enum Item {
    /// One element (a unit's outline, a bead).
    Element(Element),
    /// A whole cluster, as a unit.
    Cluster(Arc<Cluster>),
}

impl Item {
    /// The elements this item puts down, with their poses in the item's frame.
    pub fn elements(&self) -> Vec<(Element, Pose)> {
        match self {
            Item::Element(e) => vec![(e.clone(), Pose::IDENTITY)],
            Item::Cluster(c) => c.elements(),
        }
    }

    /// The stones it sets, each once.
    pub fn stones(&self) -> Vec<Arc<crate::stone::Set>> {
        let mut out: Vec<Arc<crate::stone::Set>> = Vec::new();
        for (e, _) in self.elements() {
            if let Element::Stone(s) = e {
                if !out.iter().any(|t| Arc::ptr_eq(t, &s)) {
                    out.push(s);
                }
            }
        }
        out
    }

    /// Whether it is a wire that runs the whole of its curve (laid on the sheet itself,
    /// not about each copy's place).
    pub fn runs_along(&self) -> bool {
        matches!(self, Item::Element(Element::Wire(w)) if w.along)
    }

    /// How many units the item puts down, without making them.
    pub fn count(&self) -> usize {
        match self {
            Item::Element(_) => 1,
            Item::Cluster(c) => c.count(),
        }
    }
}

/// One ring of a circular cluster.
#[derive(Clone, Debug)]
pub struct Ring {
    /// Positions on the ring, ≥ 1.
    pub count: usize,
    /// Radius of the circle the items' centres lie on, mm.
    pub radius_mm: f64,
    /// Items placed in turn (one item: all alike; two: alternating; …).
    pub items: Vec<Item>,
    /// Polar angle of the first position, radians (π/2 = straight up).
    pub start: f64,
    /// Each item turned so its up points away from the centre; else all upright.
    pub face_out: bool,
    /// Extra turn of every item, radians.
    pub rotate: f64,
}

/// How a cluster arranges its items.
#[derive(Clone, Debug)]
pub enum Arrangement {
    /// Rings about the centre, and optionally an item at the centre.
    Circular {
        /// The rings, innermost first (any order is drawn the same).
        rings: Vec<Ring>,
        /// An item at the centre.
        centre: Option<Item>,
    },
    /// Rows × columns centred on the origin.
    Rectangular {
        /// Rows (along y).
        rows: usize,
        /// Columns (along x).
        columns: usize,
        /// Column and row pitch, mm.
        pitch_mm: DVec2,
        /// Odd rows shifted by half a column pitch.
        stagger: bool,
        /// Odd columns mirrored left–right.
        mirror_columns: bool,
        /// Items placed in turn, row by row.
        items: Vec<Item>,
        /// Extra turn of every item, radians.
        rotate: f64,
    },
}

/// A named group of units.
#[derive(Clone, Debug)]
pub struct Cluster {
    /// Its name in the design.
    pub name: String,
    /// How it is arranged.
    pub arrangement: Arrangement,
}

impl Cluster {
    /// Every unit the cluster puts down (nested clusters flattened), with its pose in the
    /// cluster's frame.
    pub fn elements(&self) -> Vec<(Element, Pose)> {
        let mut out = Vec::with_capacity(self.count());
        let mut put = |item: &Item, pose: Pose| {
            for (p, inner) in item.elements() {
                out.push((p, inner.then(&pose)));
            }
        };
        match &self.arrangement {
            Arrangement::Circular { rings, centre } => {
                if let Some(c) = centre {
                    put(c, Pose::IDENTITY);
                }
                for ring in rings {
                    for k in 0..ring.count {
                        let theta = ring.start + TAU * k as f64 / ring.count as f64;
                        let facing = if ring.face_out {
                            theta - FRAC_PI_2
                        } else {
                            0.0
                        };
                        let pose = Pose::at(
                            ring.radius_mm * DVec2::from_angle(theta),
                            facing + ring.rotate,
                        );
                        put(&ring.items[k % ring.items.len()], pose);
                    }
                }
            }
            Arrangement::Rectangular {
                rows,
                columns,
                pitch_mm,
                stagger,
                mirror_columns,
                items,
                rotate,
            } => {
                let shift = if *stagger && *rows > 1 {
                    -pitch_mm.x / 4.0
                } else {
                    0.0
                };
                for r in 0..*rows {
                    for c in 0..*columns {
                        let half = if *stagger && r % 2 == 1 {
                            pitch_mm.x / 2.0
                        } else {
                            0.0
                        };
                        let offset = DVec2::new(
                            (c as f64 - (*columns as f64 - 1.0) / 2.0) * pitch_mm.x + half + shift,
                            (r as f64 - (*rows as f64 - 1.0) / 2.0) * pitch_mm.y,
                        );
                        let pose = Pose {
                            offset,
                            angle: *rotate,
                            mirror: *mirror_columns && c % 2 == 1,
                        };
                        put(&items[(r * columns + c) % items.len()], pose);
                    }
                }
            }
        }
        out
    }

    /// How many units [`Self::elements`] gives, counted without making them (saturating).
    pub fn count(&self) -> usize {
        match &self.arrangement {
            Arrangement::Circular { rings, centre } => {
                let mut n = centre.as_ref().map_or(0, Item::count);
                for ring in rings {
                    let per: Vec<usize> = ring.items.iter().map(Item::count).collect();
                    for k in 0..ring.count.min(per.len()) {
                        // Positions k, k + len, k + 2·len, … hold item k.
                        let times = (ring.count - k).div_ceil(per.len());
                        n = n.saturating_add(per[k].saturating_mul(times));
                    }
                }
                n
            }
            Arrangement::Rectangular {
                rows,
                columns,
                items,
                ..
            } => {
                let cells = rows.saturating_mul(*columns);
                let per: Vec<usize> = items.iter().map(Item::count).collect();
                (0..cells.min(per.len()))
                    .map(|k| per[k].saturating_mul((cells - k).div_ceil(per.len())))
                    .fold(0usize, usize::saturating_add)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::units::{profile, UnitSpec};

    fn unit(name: &str, size: f64) -> Item {
        Item::Element(Element::Relief(Arc::new(
            profile(&UnitSpec::new(name, size)).unwrap(),
        )))
    }

    fn ring(count: usize, radius_mm: f64, items: Vec<Item>) -> Ring {
        Ring {
            count,
            radius_mm,
            items,
            start: FRAC_PI_2,
            face_out: true,
            rotate: 0.0,
        }
    }

    #[test]
    fn circular_cluster_centres_lie_on_their_circle_at_equal_angles_facing_out() {
        let c = Cluster {
            name: "rosette".into(),
            arrangement: Arrangement::Circular {
                rings: vec![ring(8, 2.2, vec![unit("khanch-koyali", 1.6)])],
                centre: Some(unit("bund", 0.8)),
            },
        };
        let e = c.elements();
        assert_eq!((e.len(), c.count()), (9, 9));
        assert_eq!(e[0].0.name(), "bund");
        assert_eq!(e[0].1, Pose::IDENTITY);
        for (k, (p, pose)) in e[1..].iter().enumerate() {
            assert_eq!(p.name(), "khanch-koyali");
            assert!((pose.offset.length() - 2.2).abs() < 1e-12);
            let theta = FRAC_PI_2 + TAU * k as f64 / 8.0;
            assert!((pose.offset.to_angle() - DVec2::from_angle(theta).to_angle()).abs() < 1e-12);
            // The unit's up, turned by the pose, points straight out.
            let up = DVec2::from_angle(pose.angle).rotate(DVec2::Y);
            assert!(
                (up - DVec2::from_angle(theta)).length() < 1e-12,
                "{k}: {up}"
            );
        }
    }

    #[test]
    fn alternating_units_and_several_rings() {
        let c = Cluster {
            name: "double".into(),
            arrangement: Arrangement::Circular {
                rings: vec![
                    ring(6, 2.0, vec![unit("jau", 1.0), unit("bund", 1.0)]),
                    ring(12, 4.0, vec![unit("circle", 0.5)]),
                ],
                centre: None,
            },
        };
        let e = c.elements();
        assert_eq!((e.len(), c.count()), (18, 18));
        let names: Vec<String> = e[..6].iter().map(|(p, _)| p.name()).collect();
        assert_eq!(names, ["jau", "bund", "jau", "bund", "jau", "bund"]);
        assert!(e[6..]
            .iter()
            .all(|(_, p)| (p.offset.length() - 4.0).abs() < 1e-12));
    }

    #[test]
    fn rectangular_cluster_pitch_stagger_and_mirror() {
        let c = Cluster {
            name: "grid".into(),
            arrangement: Arrangement::Rectangular {
                rows: 2,
                columns: 3,
                pitch_mm: DVec2::new(2.0, 3.0),
                stagger: true,
                mirror_columns: true,
                items: vec![unit("keri", 1.5)],
                rotate: 0.0,
            },
        };
        let e = c.elements();
        assert_eq!(e.len(), 6);
        let xs: Vec<f64> = e.iter().map(|(_, p)| p.offset.x).collect();
        // Row 0 at −2.5, −0.5, 1.5; row 1 shifted half a pitch: −1.5, 0.5, 2.5.
        for (x, want) in xs.iter().zip([-2.5, -0.5, 1.5, -1.5, 0.5, 2.5]) {
            assert!((x - want).abs() < 1e-12, "{xs:?}");
        }
        assert!(e
            .iter()
            .all(|(_, p)| (p.offset.y.abs() - 1.5).abs() < 1e-12));
        let mirrored: Vec<bool> = e.iter().map(|(_, p)| p.mirror).collect();
        assert_eq!(mirrored, [false, true, false, false, true, false]);
        // A mirrored keri is the mirror image: its bounds flip about its centre, its area
        // stays, and it still runs counter-clockwise.
        let o = e[1].0.footprint(crate::geom::Tolerance::default());
        let m = e[1].1.place(&o);
        let ((lo, hi), (mlo, mhi)) = (o.bounds(), m.bounds());
        let c = e[1].1.offset;
        assert!((mlo.x - (c.x - hi.x)).abs() < 1e-12 && (mhi.x - (c.x - lo.x)).abs() < 1e-12);
        assert!((mlo.y - (c.y + lo.y)).abs() < 1e-12);
        assert!((m.area() - o.area()).abs() < 1e-9);
        assert!(crate::geom::signed_area(&m.points) > 0.0);
        // The keri is asymmetric, so the mirror is a different shape, not the same one.
        let unmirrored = Pose::at(c, 0.0).place(&o);
        assert!(unmirrored
            .points
            .iter()
            .zip(&m.points)
            .any(|(a, b)| a.distance(*b) > 0.1));
    }

    #[test]
    fn nested_clusters_compose_poses() {
        let petal = Arc::new(Cluster {
            name: "pair".into(),
            arrangement: Arrangement::Rectangular {
                rows: 1,
                columns: 2,
                pitch_mm: DVec2::new(1.0, 1.0),
                stagger: false,
                mirror_columns: true,
                items: vec![unit("keri", 0.8)],
                rotate: 0.0,
            },
        });
        let outer = Cluster {
            name: "wheel".into(),
            arrangement: Arrangement::Circular {
                rings: vec![ring(4, 3.0, vec![Item::Cluster(petal)])],
                centre: None,
            },
        };
        let e = outer.elements();
        assert_eq!((e.len(), outer.count()), (8, 8));
        // The pair at the top (θ = π/2) is unturned: its members at (±0.5, 3).
        assert!((e[0].1.offset - DVec2::new(-0.5, 3.0)).length() < 1e-12);
        assert!((e[1].1.offset - DVec2::new(0.5, 3.0)).length() < 1e-12);
        // The pair on the left (θ = π) is turned a quarter: members at (−3, ∓0.5).
        assert!((e[2].1.offset - DVec2::new(-3.0, -0.5)).length() < 1e-12);
        assert!((e[2].1.angle - PI / 2.0).abs() < 1e-12 && e[3].1.mirror);
        // Composition agrees with applying the poses one after the other.
        let inner = Pose {
            offset: DVec2::new(0.5, 0.0),
            angle: 0.3,
            mirror: true,
        };
        let outer_pose = Pose {
            offset: DVec2::new(1.0, 2.0),
            angle: 1.1,
            mirror: true,
        };
        let q = DVec2::new(0.7, -0.2);
        let both = inner.then(&outer_pose).apply(q);
        assert!((both - outer_pose.apply(inner.apply(q))).length() < 1e-12);
    }
}
