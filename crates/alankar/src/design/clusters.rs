//! The `[[cluster]]` tables: their schema and their resolution (in any order, nesting
//! allowed, cycles refused) into [`Cluster`]s, every key checked.

use std::collections::BTreeMap;
use std::sync::Arc;

use glam::DVec2;
use serde::Deserialize;

use super::patterns::{degrees, face, only_for, unit_item, whole};
use super::{Check, DesignError};
use crate::cluster::{Arrangement, Cluster, Item, Ring};
use crate::element::Element;
use crate::units::UnitSpec;

/// One `[[cluster]]`: a named group of units (or of other clusters).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClusterFile {
    /// Its name, for patterns and other clusters.
    pub name: String,
    /// `"circular"` or `"rectangular"`.
    pub arrangement: String,
    /// The item: one unit (or a stone in its setting) …
    pub unit: Option<ItemFile>,
    /// … or units placed in turn …
    pub units: Option<Vec<UnitSpec>>,
    /// … or another cluster, by name.
    pub cluster: Option<String>,
    /// Circular: positions on the first ring.
    pub count: Option<i64>,
    /// Circular: the first ring's radius, mm.
    pub radius_mm: Option<f64>,
    /// Circular: polar angle of the first position, degrees (default 90, straight up).
    pub start_deg: Option<f64>,
    /// Circular: `"out"` (default; each item's up points away from the centre) or `"up"`.
    pub face: Option<String>,
    /// Circular: a unit at the centre, or a stone in its setting (`{ stone = { … },
    /// setting = { … } }`).
    pub centre: Option<ItemFile>,
    /// Circular: a cluster at the centre, by name.
    pub centre_cluster: Option<String>,
    /// Circular: further rings.
    #[serde(default)]
    pub ring: Vec<RingFile>,
    /// Rectangular: rows.
    pub rows: Option<i64>,
    /// Rectangular: columns.
    pub columns: Option<i64>,
    /// Rectangular: column and row pitch, mm.
    pub pitch_mm: Option<[f64; 2]>,
    /// Rectangular: odd rows shifted half a pitch.
    pub stagger: Option<bool>,
    /// Rectangular: odd columns mirrored.
    pub mirror_columns: Option<bool>,
    /// Extra turn of every item, degrees.
    pub rotate_deg: Option<f64>,
}

/// A cluster's item, on its rings or at its centre: a unit (`{ name, size_mm, … }`) or
/// a stone in its setting (`{ stone = { cut, size_mm, … }, setting = { kind, … } }`),
/// told apart by the `stone` key.
#[derive(Debug, Clone)]
pub enum ItemFile {
    /// A unit's outline.
    Unit(UnitSpec),
    /// A stone in its setting.
    Stone(Box<StoneCentre>),
    /// A bead (`{ bead = { diameter_mm, seat, raised_mm } }`): granulation.
    Element(super::patterns::ElementFile),
}

/// A stone in a cluster.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoneCentre {
    /// The stone.
    pub stone: super::stones::StoneFile,
    /// Its setting.
    pub setting: Option<super::stones::SettingFile>,
}

impl<'de> Deserialize<'de> for ItemFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let v = toml::Value::deserialize(d)?;
        let stone = v.as_table().is_some_and(|t| t.contains_key("stone"));
        let element = v
            .as_table()
            .is_some_and(|t| t.contains_key("bead") || t.contains_key("wire"));
        if element {
            v.try_into()
                .map(ItemFile::Element)
                .map_err(D::Error::custom)
        } else if stone {
            v.try_into()
                .map(|s| ItemFile::Stone(Box::new(s)))
                .map_err(D::Error::custom)
        } else {
            v.try_into().map(ItemFile::Unit).map_err(D::Error::custom)
        }
    }
}

/// One `[[cluster.ring]]`: a further ring of a circular cluster.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RingFile {
    /// Positions.
    pub count: i64,
    /// Radius, mm.
    pub radius_mm: f64,
    /// Its item (default: the cluster's): a unit or a stone in its setting.
    pub unit: Option<ItemFile>,
    /// Its units in turn.
    pub units: Option<Vec<UnitSpec>>,
    /// Its cluster.
    pub cluster: Option<String>,
    /// First position's polar angle, degrees.
    pub start_deg: Option<f64>,
    /// `"out"` or `"up"`.
    pub face: Option<String>,
    /// Extra turn, degrees.
    pub rotate_deg: Option<f64>,
}

/// Resolves every `[[cluster]]` (in any order, nesting allowed, cycles refused).
pub(super) fn clusters(
    c: &Check,
    files: &[ClusterFile],
    min_wall_mm: f64,
    tol: crate::geom::Tolerance,
) -> Result<BTreeMap<String, Arc<Cluster>>, DesignError> {
    let mut index = BTreeMap::new();
    for (i, f) in files.iter().enumerate() {
        if f.name.trim().is_empty() {
            return Err(c.bad(&format!("cluster[{i}].name"), "\"\"", "a name"));
        }
        if index.insert(f.name.clone(), i).is_some() {
            return Err(c.bad(
                &format!("cluster[{i}].name"),
                format!("{:?}", f.name),
                "each cluster needs its own name",
            ));
        }
    }
    let mut r = Resolver {
        c,
        files,
        index: &index,
        stack: Vec::new(),
        done: BTreeMap::new(),
        min_wall_mm,
        tol,
    };
    for i in 0..files.len() {
        r.resolve(i)?;
    }
    Ok(r.done)
}

/// The `[[cluster]]`s resolved so far, and the chain being resolved (to refuse a cluster
/// that contains itself).
struct Resolver<'a, 'c> {
    c: &'a Check<'c>,
    files: &'a [ClusterFile],
    index: &'a BTreeMap<String, usize>,
    stack: Vec<usize>,
    done: BTreeMap<String, Arc<Cluster>>,
    /// The process's thinnest wall: a walled setting's, unless given.
    min_wall_mm: f64,
    /// The design's tolerance, which a wire's figure is followed to.
    tol: crate::geom::Tolerance,
}

impl Resolver<'_, '_> {
    /// Cluster `i`, resolved with every cluster it names.
    fn resolve(&mut self, i: usize) -> Result<Arc<Cluster>, DesignError> {
        let (c, files) = (self.c, self.files);
        let f = &files[i];
        if let Some(d) = self.done.get(&f.name) {
            return Ok(d.clone());
        }
        if self.stack.contains(&i) {
            let chain: Vec<&str> = self.stack.iter().map(|&k| files[k].name.as_str()).collect();
            return Err(c.bad(
                &format!("cluster[{i}]"),
                format!("{:?}", f.name),
                &format!(
                    "a cluster cannot contain itself ({} → {})",
                    chain.join(" → "),
                    f.name
                ),
            ));
        }
        self.stack.push(i);
        let key = format!("cluster[{i}]");
        let rotate = degrees(c, &format!("{key}.rotate_deg"), f.rotate_deg, 0.0)?;
        let arrangement = match f.arrangement.as_str() {
            "circular" => self.circular(&key, f, rotate)?,
            "rectangular" => self.rectangular(&key, f, rotate)?,
            other => {
                return Err(c.bad(
                    &format!("{key}.arrangement"),
                    format!("{other:?}"),
                    "allowed: \"circular\", \"rectangular\"",
                ))
            }
        };
        self.stack.pop();
        let cluster = Arc::new(Cluster {
            name: f.name.clone(),
            arrangement,
        });
        if cluster.count() > c.limits.motifs {
            return Err(c.bad(
                &key,
                format!("{:?} with {} units", f.name, cluster.count()),
                &format!(
                    "a design may place at most {} motifs in all (raise it with --max-motifs)",
                    c.limits.motifs
                ),
            ));
        }
        self.done.insert(f.name.clone(), cluster.clone());
        Ok(cluster)
    }

    /// The item `f` at key `k`: a unit's outline, or a stone in its setting (its wall, unless
    /// given, as thin as the process casts).
    fn item(&self, k: &str, f: &ItemFile) -> Result<Item, DesignError> {
        match f {
            ItemFile::Unit(u) => unit_item(self.c, k, u),
            ItemFile::Element(super::patterns::ElementFile::Wire(wf)) => {
                let key = format!("{k}.wire");
                if wf.openwork == Some(true) {
                    return Err(self.c.bad(
                        &format!("{key}.openwork"),
                        "true",
                        "a cluster's wire stands on the face: openwork is a pattern's (lay the figure by a [[pattern]] with openwork = true)",
                    ));
                }
                let Some(cf) = &wf.figure else {
                    return Err(self.c.bad(
                        &format!("{key}.figure"),
                        "missing",
                        "a wire in a cluster draws a figure at each place: figure = { kind = \"outline\" | \"spiral\" | \"scroll\", … }",
                    ));
                };
                let w = super::wires::wire(self.c, &key, wf)?;
                let w = super::wires::figure(self.c, &format!("{key}.figure"), w, cf, self.tol)?;
                Ok(Item::Element(Element::Wire(Arc::new(w))))
            }
            ItemFile::Element(e) => Ok(Item::Element(super::patterns::element(self.c, k, e)?)),
            ItemFile::Stone(s) => {
                let mut set = super::stones::set_of(self.c, k, &s.stone, s.setting.as_ref())?;
                super::stones::cast_wall(&mut set, s.setting.as_ref(), self.min_wall_mm);
                Ok(Item::Element(Element::Stone(set)))
            }
        }
    }

    /// The cluster named `name` (at key `k`), resolved.
    fn by_name(&mut self, k: &str, name: &str) -> Result<Item, DesignError> {
        let j = *self.index.get(name).ok_or_else(|| {
            self.c.bad(
                k,
                format!("{name:?}"),
                &format!(
                    "known clusters: {}",
                    self.index.keys().cloned().collect::<Vec<_>>().join(", ")
                ),
            )
        })?;
        Ok(Item::Cluster(self.resolve(j)?))
    }

    /// The items at key `k`: one unit, units placed in turn, or a cluster (none, where
    /// they are not `needed`).
    fn items(
        &mut self,
        k: &str,
        unit: &Option<ItemFile>,
        units: &Option<Vec<UnitSpec>>,
        cluster: &Option<String>,
        needed: bool,
    ) -> Result<Vec<Item>, DesignError> {
        let c = self.c;
        match (unit, units, cluster) {
            (Some(u), None, None) => Ok(vec![self.item(&format!("{k}.unit"), u)?]),
            (None, Some(list), None) if !list.is_empty() && list.len() <= 64 => list
                .iter()
                .enumerate()
                .map(|(j, u)| unit_item(c, &format!("{k}.units[{j}]"), u))
                .collect(),
            (None, None, Some(name)) => Ok(vec![self.by_name(&format!("{k}.cluster"), name)?]),
            (None, None, None) if !needed => Ok(vec![]),
            _ => Err(c.bad(
                k,
                "its items",
                "give exactly one of unit, units (a list of 1 to 64 units, placed in turn) or cluster",
            )),
        }
    }

    /// A circular cluster: its first ring, further rings, and what stands at its centre.
    fn circular(
        &mut self,
        key: &str,
        f: &ClusterFile,
        rotate: f64,
    ) -> Result<Arrangement, DesignError> {
        let c = self.c;
        only_for(
            c,
            key,
            &[
                ("rows", f.rows.is_some()),
                ("columns", f.columns.is_some()),
                ("pitch_mm", f.pitch_mm.is_some()),
                ("stagger", f.stagger.is_some()),
                ("mirror_columns", f.mirror_columns.is_some()),
            ],
            &[],
            "a circular cluster takes count, radius_mm, start_deg, face, centre, ring; not",
        )?;
        let base = self.items(key, &f.unit, &f.units, &f.cluster, false)?;
        let mut rings = Vec::new();
        if f.count.is_some() || f.radius_mm.is_some() {
            if base.is_empty() {
                return Err(c.bad(key, "no unit", "a ring needs unit, units or cluster"));
            }
            rings.push(Ring {
                count: whole(c, &format!("{key}.count"), f.count, 360)?,
                radius_mm: c.in_range(
                    &format!("{key}.radius_mm"),
                    f.radius_mm.unwrap_or(f64::NAN),
                    0.0,
                    500.0,
                )?,
                items: base.clone(),
                start: degrees(c, &format!("{key}.start_deg"), f.start_deg, 90.0)?,
                face_out: face(c, &format!("{key}.face"), &f.face)?,
                rotate,
            });
        }
        for (r, rf) in f.ring.iter().enumerate() {
            let k = format!("{key}.ring[{r}]");
            let mut its = self.items(&k, &rf.unit, &rf.units, &rf.cluster, false)?;
            if its.is_empty() {
                its = base.clone();
            }
            if its.is_empty() {
                return Err(c.bad(&k, "no unit", "a ring needs unit, units or cluster"));
            }
            rings.push(Ring {
                count: whole(c, &format!("{k}.count"), Some(rf.count), 360)?,
                radius_mm: c.in_range(&format!("{k}.radius_mm"), rf.radius_mm, 0.0, 500.0)?,
                items: its,
                start: degrees(c, &format!("{k}.start_deg"), rf.start_deg, 90.0)?,
                face_out: face(c, &format!("{k}.face"), &rf.face)?,
                rotate: degrees(c, &format!("{k}.rotate_deg"), rf.rotate_deg, 0.0)?,
            });
        }
        let centre = match (&f.centre, &f.centre_cluster) {
            (Some(u), None) => Some(self.item(&format!("{key}.centre"), u)?),
            (None, Some(n)) => Some(self.by_name(&format!("{key}.centre_cluster"), n)?),
            (None, None) => None,
            _ => {
                return Err(c.bad(
                    &format!("{key}.centre"),
                    "given with centre_cluster",
                    "give one of centre or centre_cluster",
                ))
            }
        };
        if rings.is_empty() {
            return Err(c.bad(
                &format!("{key}.count"),
                "missing",
                "a circular cluster needs count and radius_mm, or [[cluster.ring]] tables",
            ));
        }
        Ok(Arrangement::Circular { rings, centre })
    }

    /// A rectangular cluster: rows × columns at a pitch, staggered or mirrored.
    fn rectangular(
        &mut self,
        key: &str,
        f: &ClusterFile,
        rotate: f64,
    ) -> Result<Arrangement, DesignError> {
        let c = self.c;
        only_for(
            c,
            key,
            &[
                ("count", f.count.is_some()),
                ("radius_mm", f.radius_mm.is_some()),
                ("start_deg", f.start_deg.is_some()),
                ("face", f.face.is_some()),
                ("centre", f.centre.is_some()),
                ("centre_cluster", f.centre_cluster.is_some()),
                ("ring", !f.ring.is_empty()),
            ],
            &[],
            "a rectangular cluster takes rows, columns, pitch_mm, stagger, mirror_columns; not",
        )?;
        let pitch = f.pitch_mm.ok_or_else(|| {
            c.bad(
                &format!("{key}.pitch_mm"),
                "missing",
                "[column pitch, row pitch] in mm",
            )
        })?;
        if !pitch
            .iter()
            .all(|p| p.is_finite() && (0.0..=500.0).contains(p))
        {
            return Err(c.bad(
                &format!("{key}.pitch_mm"),
                format!("[{}, {}]", pitch[0], pitch[1]),
                "two numbers from 0 to 500 mm",
            ));
        }
        Ok(Arrangement::Rectangular {
            rows: whole(c, &format!("{key}.rows"), f.rows, 1000)?,
            columns: whole(c, &format!("{key}.columns"), f.columns, 1000)?,
            pitch_mm: DVec2::new(pitch[0], pitch[1]),
            stagger: f.stagger.unwrap_or(false),
            mirror_columns: f.mirror_columns.unwrap_or(false),
            items: self.items(key, &f.unit, &f.units, &f.cluster, true)?,
            rotate,
        })
    }
}
