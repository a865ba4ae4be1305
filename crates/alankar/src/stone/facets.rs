//! A stone's facets put together: rings of its girdle scaled about its centre, and the
//! facets between them, each wound to face out.

use glam::{DVec2, DVec3};

use crate::mesh::Mesh;

/// Where the tips on half ray `k` are measured from: the girdle's point on it, drawn in
/// to be no farther out than the mains either side (a heart's lobes reach farther out
/// than its cleft: a tip out by the lobe would fold its kite over the cleft).
pub(super) fn tip_ray(ring: &[DVec2], mains: &[usize], halves: &[usize], k: usize) -> DVec2 {
    let h = ring[halves[k]];
    let reach = ring[mains[k]]
        .length()
        .min(ring[mains[(k + 1) % mains.len()]].length());
    h * (reach / h.length()).min(1.0)
}

/// A stone's mesh as it is put together: rings of the girdle scaled about the centre,
/// and the facets between them, each wound to face out (up for the crown, down for the
/// pavilion: every surface is a height over the girdle).
#[derive(Default)]
pub(super) struct Builder {
    pub(super) mesh: Mesh,
}

impl Builder {
    pub(super) fn point(&mut self, p: DVec3) -> u32 {
        self.mesh.vertices.push(p);
        (self.mesh.vertices.len() - 1) as u32
    }

    /// The girdle `ring` scaled by `f` about the centre, at height `z`.
    pub(super) fn ring(&mut self, ring: &[DVec2], f: f64, z: f64) -> Vec<u32> {
        ring.iter()
            .map(|p| self.point((f * *p).extend(z)))
            .collect()
    }

    /// Triangle `a b c` wound to face up (`up`) or down, by its shadow on the girdle's plane.
    pub(super) fn facet(&mut self, [a, b, c]: [u32; 3], up: bool) {
        let v = &self.mesh.vertices;
        let (p, q, r) = (v[a as usize], v[b as usize], v[c as usize]);
        let ccw = (q - p).truncate().perp_dot((r - p).truncate()) > 0.0;
        self.mesh
            .triangles
            .push(if ccw == up { [a, b, c] } else { [a, c, b] });
    }

    /// The upright band between the ring `top` and the ring `bottom` below it.
    pub(super) fn band(&mut self, top: &[u32], bottom: &[u32]) {
        let n = top.len();
        for i in 0..n {
            let j = (i + 1) % n;
            self.mesh.triangles.push([top[i], bottom[i], bottom[j]]);
            self.mesh.triangles.push([top[i], bottom[j], top[j]]);
        }
    }

    /// Quads between two rings of one count, facing `up` or down.
    pub(super) fn loft(&mut self, outer: &[u32], inner: &[u32], up: bool) {
        let n = outer.len();
        for i in 0..n {
            let j = (i + 1) % n;
            self.facet([outer[i], outer[j], inner[j]], up);
            self.facet([outer[i], inner[j], inner[i]], up);
        }
    }

    /// A fan from the centre at height `z` to `ring`.
    pub(super) fn cap(&mut self, ring: &[u32], z: f64, up: bool) {
        let c = self.point(DVec3::new(0.0, 0.0, z));
        let n = ring.len();
        for i in 0..n {
            self.facet([c, ring[i], ring[(i + 1) % n]], up);
        }
    }

    /// Rings from the girdle's `edge` inward, each (fraction of the girdle, height), the
    /// last closed by a level fan (a table, or a dome's or culet's point where its
    /// fraction is zero); facing up above the girdle, down below it.
    pub(super) fn stepped(&mut self, ring: &[DVec2], edge: &[u32], steps: &[(f64, f64)], up: bool) {
        let mut last = edge.to_vec();
        for &(f, z) in steps {
            if f <= 1e-9 {
                let c = self.point(DVec3::new(0.0, 0.0, z));
                let n = last.len();
                for i in 0..n {
                    self.facet([last[i], last[(i + 1) % n], c], up);
                }
                return;
            }
            let next = self.ring(ring, f, z);
            self.loft(&last, &next, up);
            last = next;
        }
        let z = steps.last().map_or(0.0, |s| s.1);
        self.cap(&last, z, up);
    }

    /// A brilliant's crown on the girdle's `edge`: the table (`table` of the girdle, at
    /// `g + crown`), a star facet under each of its sides, a kite (bezel) from each of
    /// its corners down to a main, and upper girdle facets fanned from each star's tip
    /// to the girdle between two mains.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn brilliant_crown(
        &mut self,
        ring: &[DVec2],
        edge: &[u32],
        mains: &[usize],
        halves: &[usize],
        table: f64,
        g: f64,
        crown: f64,
    ) {
        let m = mains.len();
        let top = g + crown;
        let corners: Vec<u32> = mains
            .iter()
            .map(|&i| self.point((table * ring[i]).extend(top)))
            .collect();
        // Each star's tip halfway from the table down to the girdle, on a half ray.
        let s = table + 0.5 * (1.0 - table);
        let tips: Vec<u32> = (0..m)
            .map(|k| self.point((s * tip_ray(ring, mains, halves, k)).extend(g + 0.5 * crown)))
            .collect();
        self.cap(&corners, top, true);
        for k in 0..m {
            let next = (k + 1) % m;
            let before = (k + m - 1) % m;
            self.facet([corners[k], tips[k], corners[next]], true);
            self.facet([corners[k], tips[before], edge[mains[k]]], true);
            self.facet([corners[k], edge[mains[k]], tips[k]], true);
            self.fan_arc(tips[k], edge, mains[k], mains[next], true);
        }
    }

    /// A point (a culet, or a rose's top) at height `apex` over the centre, joined to the
    /// girdle's `edge` (at `g`) by a kite to each main and facets fanned from tips on the
    /// half rays (`tip` of the girdle out, `1 − tip` of the way down) to the girdle.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn pointed(
        &mut self,
        ring: &[DVec2],
        edge: &[u32],
        mains: &[usize],
        halves: &[usize],
        tip: f64,
        g: f64,
        apex: f64,
    ) {
        let up = apex > 0.0;
        let m = mains.len();
        let c = self.point(DVec3::new(0.0, 0.0, g + apex));
        let tips: Vec<u32> = (0..m)
            .map(|k| {
                self.point((tip * tip_ray(ring, mains, halves, k)).extend(g + (1.0 - tip) * apex))
            })
            .collect();
        for k in 0..m {
            let next = (k + 1) % m;
            let before = (k + m - 1) % m;
            self.facet([c, tips[before], edge[mains[k]]], up);
            self.facet([c, edge[mains[k]], tips[k]], up);
            self.fan_arc(tips[k], edge, mains[k], mains[next], up);
        }
    }

    /// Triangles from `apex` to every edge of the girdle from ring index `from` round to
    /// `to`.
    pub(super) fn fan_arc(&mut self, apex: u32, edge: &[u32], from: usize, to: usize, up: bool) {
        let n = edge.len();
        let mut i = from;
        while i != to {
            let j = (i + 1) % n;
            self.facet([apex, edge[i], edge[j]], up);
            i = j;
        }
    }
}
