//! A bounding-volume hierarchy over boxes (a mesh's triangles'), for finding every pair
//! whose boxes overlap and every box that meets a given one.

use glam::{DVec3, Vec3A};
use rayon::prelude::*;

use super::clash::Box3;

/// A box in single precision, rounded outward from the [`Box3`] it stands for (so it
/// holds it: two boxes that overlap overlap so rounded), four lanes wide.
type Cell = (Vec3A, Vec3A);

/// `b` rounded outward to single precision: widened by a millionth of its coordinates'
/// size first, far more than f32's rounding (six parts in a hundred million).
fn cell(b: &Box3) -> Cell {
    let pad = |p: DVec3| p.abs() * 1e-6 + DVec3::splat(1e-30);
    (
        Vec3A::from((b.0 - pad(b.0)).as_vec3()),
        Vec3A::from((b.1 + pad(b.1)).as_vec3()),
    )
}

fn overlap(a: &Cell, b: &Cell) -> bool {
    a.0.cmple(b.1).all() && b.0.cmple(a.1).all()
}

fn union(a: Cell, b: Cell) -> Cell {
    (a.0.min(b.0), a.1.max(b.1))
}

const EMPTY: Cell = (Vec3A::INFINITY, Vec3A::NEG_INFINITY);

/// A bounding-volume hierarchy over triangle boxes, for finding every pair whose boxes
/// overlap: nodes split between the halves of their cell in Morton order, down to a few
/// triangles.
pub(crate) struct Bvh {
    /// Triangles, in leaf order.
    pub(crate) order: Vec<u32>,
    /// Their boxes, in the same order.
    boxes: Vec<Cell>,
    nodes: Vec<BvhNode>,
}

#[derive(Clone, Copy)]
pub(crate) struct BvhNode {
    bounds: Cell,
    /// Leaf: its range of `order`; inner: its two children.
    first: u32,
    count: u32,
    children: Option<(u32, u32)>,
}

/// Triangles in a leaf.
const LEAF: usize = 8;

/// The Morton code of a point on a grid of 2²¹ cells a side: its coordinates' bits
/// interleaved.
fn morton(x: u64, y: u64, z: u64) -> u64 {
    fn spread(v: u64) -> u64 {
        let mut v = v & 0x1f_ffff;
        v = (v | v << 32) & 0x1f_0000_0000_ffff;
        v = (v | v << 16) & 0x1f_0000_ff00_00ff;
        v = (v | v << 8) & 0x100f_00f0_0f00_f00f;
        v = (v | v << 4) & 0x10c3_0c30_c30c_30c3;
        (v | v << 2) & 0x1249_2492_4924_9249
    }
    spread(x) | spread(y) << 1 | spread(z) << 2
}

/// Where the sorted Morton `codes` of a node split between its children: at the first
/// code with the highest bit in which the node's codes differ set (each child one half
/// of the node's cell), or in the middle where they are all one.
fn split(codes: &[u64]) -> usize {
    let (a, b) = (codes[0], codes[codes.len() - 1]);
    if a == b {
        return codes.len() / 2;
    }
    let bit = 63 - (a ^ b).leading_zeros();
    codes
        .partition_point(|&c| c >> bit == a >> bit)
        .clamp(1, codes.len() - 1)
}

/// How many nodes the subtree over boxes of sorted Morton `codes` has: one leaf for up
/// to [`LEAF`] of them, else a node over its two halves ([`split`]).
fn nodes_under(codes: &[u64]) -> usize {
    if codes.len() <= LEAF {
        1
    } else {
        let mid = split(codes);
        1 + nodes_under(&codes[..mid]) + nodes_under(&codes[mid..])
    }
}

/// A placeholder node, for the tree's array before it is built.
const LEAF_NODE: BvhNode = BvhNode {
    bounds: EMPTY,
    first: 0,
    count: 0,
    children: None,
};

/// Whether a subtree over `n` boxes is worth building on a thread of its own.
fn items_are_many(n: usize) -> bool {
    n > 1 << 12
}

impl Bvh {
    /// The tree over `boxes`, in the order of their centres along a Morton (Z-order)
    /// curve through their bounds, each node's boxes split between the halves of its cell.
    pub(crate) fn new(boxes: &[Box3]) -> Self {
        let (lo, hi) = boxes.par_iter().copied().reduce(
            || (DVec3::INFINITY, DVec3::NEG_INFINITY),
            |a, b| (a.0.min(b.0), a.1.max(b.1)),
        );
        let scale = ((1u64 << 21) - 1) as f64 / (hi - lo).max(DVec3::splat(1e-300));
        let mut keyed: Vec<(u64, u32)> = boxes
            .par_iter()
            .enumerate()
            .map(|(i, b)| {
                let c = ((0.5 * (b.0 + b.1) - lo) * scale).max(DVec3::ZERO);
                (morton(c.x as u64, c.y as u64, c.z as u64), i as u32)
            })
            .collect();
        keyed.par_sort_unstable();
        let codes: Vec<u64> = keyed.iter().map(|k| k.0).collect();
        let order: Vec<u32> = keyed.into_iter().map(|(_, i)| i).collect();
        let boxes: Vec<Cell> = order
            .par_iter()
            .map(|&t| cell(&boxes[t as usize]))
            .collect();
        let mut nodes = vec![LEAF_NODE; nodes_under(&codes)];
        Self::build(&boxes, &codes, 0, &mut nodes, 0, 0);
        Bvh {
            order,
            boxes,
            nodes,
        }
    }

    /// The subtree over the boxes `first .. first + codes.len()` (in leaf order, `codes`
    /// their Morton codes) written into `nodes`, exactly its [`nodes_under`], root first,
    /// the left subtree after it, then the right; `at` is where `nodes` starts in the
    /// whole tree. The upper levels' halves are built in parallel, each into its own part
    /// of the one array (no subtree copied up into its parent's).
    fn build(
        boxes: &[Cell],
        codes: &[u64],
        first: usize,
        nodes: &mut [BvhNode],
        at: u32,
        depth: u32,
    ) {
        let count = codes.len();
        if depth >= 8 || !items_are_many(count) || count <= LEAF {
            Self::build_into(boxes, codes, first, nodes, at, &mut 0);
            return;
        }
        let mid = split(codes);
        let (root, rest) = nodes.split_at_mut(1);
        let (left, right) = rest.split_at_mut(nodes_under(&codes[..mid]));
        let (at_l, at_r) = (at + 1, at + 1 + left.len() as u32);
        rayon::join(
            || Self::build(boxes, &codes[..mid], first, left, at_l, depth + 1),
            || Self::build(boxes, &codes[mid..], first + mid, right, at_r, depth + 1),
        );
        root[0] = BvhNode {
            bounds: union(left[0].bounds, right[0].bounds),
            first: first as u32,
            count: count as u32,
            children: Some((at_l, at_r)),
        };
    }

    /// The subtree over boxes `first .. first + codes.len()` written into `nodes` from
    /// `*next` on (`at` is where `nodes` starts in the whole tree); returns its root's
    /// index in the whole tree.
    fn build_into(
        boxes: &[Cell],
        codes: &[u64],
        first: usize,
        nodes: &mut [BvhNode],
        at: u32,
        next: &mut usize,
    ) -> u32 {
        let here = *next;
        *next += 1;
        let count = codes.len();
        let (bounds, children) = if count > LEAF {
            let mid = split(codes);
            let l = Self::build_into(boxes, &codes[..mid], first, nodes, at, next);
            let r = Self::build_into(boxes, &codes[mid..], first + mid, nodes, at, next);
            let bounds = union(
                nodes[(l - at) as usize].bounds,
                nodes[(r - at) as usize].bounds,
            );
            (bounds, Some((l, r)))
        } else {
            let b = boxes[first..first + count]
                .iter()
                .fold(EMPTY, |a, b| union(a, *b));
            (b, None)
        };
        nodes[here] = BvhNode {
            bounds,
            first: first as u32,
            count: count as u32,
            children,
        };
        at + here as u32
    }

    /// Calls `f(k)` for every box `k` (its index as given) that overlaps `b`, and for
    /// any that come within single precision's rounding of it (candidates, for the
    /// exact tests to decide).
    pub(crate) fn overlapping(&self, b: &Box3, f: &mut dyn FnMut(u32)) {
        let b = &cell(b);
        let mut stack = vec![0u32];
        while let Some(a) = stack.pop() {
            let node = &self.nodes[a as usize];
            if !overlap(&node.bounds, b) {
                continue;
            }
            match node.children {
                Some((l, r)) => stack.extend([l, r]),
                None => {
                    for i in self.leaf(node) {
                        if overlap(&self.boxes[i], b) {
                            f(self.order[i]);
                        }
                    }
                }
            }
        }
    }

    /// The least of `best` and `distance(k)` over the boxes `k` (by index as given) that
    /// come nearer `p` than it: a node no nearer `p` than the best yet is passed over,
    /// its nearer child met first. `distance(k)` is at least `p`'s distance to box `k`.
    pub(crate) fn nearest(&self, p: DVec3, mut best: f64, distance: &dyn Fn(u32) -> f64) -> f64 {
        // A cell's distance from p, rounded down (its f32 corners hold the box).
        let apart = |c: &Cell| {
            let q = p.as_vec3a();
            let d = (c.0 - q).max(q - c.1).max(Vec3A::ZERO);
            f64::from(d.length()) * (1.0 - 1e-6)
        };
        let mut stack = vec![(0.0, 0u32)];
        while let Some((d, a)) = stack.pop() {
            if d >= best {
                continue;
            }
            let node = &self.nodes[a as usize];
            match node.children {
                Some((l, r)) => {
                    let (dl, dr) = (
                        apart(&self.nodes[l as usize].bounds),
                        apart(&self.nodes[r as usize].bounds),
                    );
                    // The nearer child on top of the stack.
                    let (near, far) = if dl <= dr {
                        ((dl, l), (dr, r))
                    } else {
                        ((dr, r), (dl, l))
                    };
                    stack.extend([far, near]);
                }
                None => {
                    for i in self.leaf(node) {
                        if apart(&self.boxes[i]) < best {
                            best = best.min(distance(self.order[i]));
                        }
                    }
                }
            }
        }
        best
    }

    /// Whether any box overlaps `b`.
    pub(crate) fn meets(&self, b: &Box3) -> bool {
        let mut any = false;
        self.overlapping(b, &mut |_| any = true);
        any
    }

    /// Calls `f(i, j)` once for every pair of distinct boxes that overlap (and any that
    /// come within single precision's rounding of it), each by its place in leaf order
    /// (`order[i]` is its index as given).
    pub(crate) fn pairs(&self, f: &(dyn Fn(u32, u32) + Sync)) {
        self.within(0, f, 0);
    }

    fn leaf(&self, n: &BvhNode) -> std::ops::Range<usize> {
        n.first as usize..(n.first + n.count) as usize
    }

    /// Pairs inside node `a`.
    fn within(&self, a: u32, f: &(dyn Fn(u32, u32) + Sync), depth: u32) {
        let node = &self.nodes[a as usize];
        let boxes = &self.boxes;
        match node.children {
            None => {
                let items = self.leaf(node);
                for i in items.clone() {
                    for j in i + 1..items.end {
                        if overlap(&boxes[i], &boxes[j]) {
                            f(i as u32, j as u32);
                        }
                    }
                }
            }
            Some((l, r)) if depth < 8 => {
                rayon::join(
                    || {
                        rayon::join(
                            || self.within(l, f, depth + 1),
                            || self.within(r, f, depth + 1),
                        )
                    },
                    || self.across(l, r, f, depth + 1),
                );
            }
            Some((l, r)) => {
                self.within(l, f, depth + 1);
                self.within(r, f, depth + 1);
                self.across(l, r, f, depth + 1);
            }
        }
    }

    /// Pairs with one triangle under `a` and the other under `b`.
    fn across(&self, a: u32, b: u32, f: &(dyn Fn(u32, u32) + Sync), depth: u32) {
        let (na, nb) = (&self.nodes[a as usize], &self.nodes[b as usize]);
        if !overlap(&na.bounds, &nb.bounds) {
            return;
        }
        match (na.children, nb.children) {
            (None, None) => {
                let boxes = &self.boxes;
                for i in self.leaf(na) {
                    let bs = &boxes[i];
                    if !overlap(bs, &nb.bounds) {
                        continue;
                    }
                    for j in self.leaf(nb) {
                        if overlap(bs, &boxes[j]) {
                            f(i as u32, j as u32);
                        }
                    }
                }
            }
            // Split the larger node (or the one that can be split).
            (ca, cb) => {
                let (keep, (l, r), split_first) = match (ca, cb) {
                    (Some(c), Some(_)) if na.count >= nb.count => (b, c, true),
                    (Some(c), None) => (b, c, true),
                    (_, Some(c)) => (a, c, false),
                    (None, None) => return,
                };
                let go = |child: u32| {
                    if split_first {
                        self.across(child, keep, f, depth + 1)
                    } else {
                        self.across(keep, child, f, depth + 1)
                    }
                };
                if depth < 8 {
                    rayon::join(|| go(l), || go(r));
                } else {
                    go(l);
                    go(r);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::clash::boxes_overlap;

    /// Boxes scattered by a fixed linear congruential sequence: small ones, many
    /// repeated exactly (equal Morton codes), and a few long ones across many others.
    fn scattered(n: usize) -> Vec<Box3> {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut boxes = Vec::with_capacity(n);
        for k in 0..n {
            let c = DVec3::new(next(), next(), next()) * DVec3::new(60.0, 60.0, 12.0);
            let size = if k % 97 == 0 {
                20.0 * next()
            } else {
                0.4 * next()
            };
            let half = DVec3::new(next(), next(), next()) * size;
            boxes.push((c - half, c + half));
            if k % 13 == 0 {
                boxes.push((c - half, c + half));
            }
            // One touching it face to face, exactly.
            if k % 17 == 0 {
                let dx = DVec3::new(2.0 * half.x, 0.0, 0.0);
                boxes.push((c - half + dx, c + half + dx));
            }
        }
        boxes
    }

    #[test]
    fn the_tree_finds_every_overlapping_pair_once() {
        // Enough boxes that the upper levels are built and searched in parallel.
        let boxes = scattered(9000);
        let tree = Bvh::new(&boxes);
        let found = std::sync::Mutex::new(Vec::new());
        tree.pairs(&|i, j| {
            let (s, t) = (tree.order[i as usize], tree.order[j as usize]);
            found.lock().unwrap().push((s.min(t), s.max(t)));
        });
        let mut found = found.into_inner().unwrap();
        found.sort_unstable();
        let n = found.len();
        found.dedup();
        assert_eq!(found.len(), n, "a pair was reported twice");
        // Every pair that overlaps (touching included); any other within rounding.
        let grown = |b: &Box3| {
            let pad = (b.0.abs().max(b.1.abs())) * 1e-5;
            (b.0 - pad, b.1 + pad)
        };
        let mut all = Vec::new();
        for s in 0..boxes.len() {
            for t in s + 1..boxes.len() {
                if boxes_overlap(&boxes[s], &boxes[t]) {
                    all.push((s as u32, t as u32));
                }
            }
        }
        assert!(all.len() > 10_000, "{} pairs: too few to test", all.len());
        let missed: Vec<_> = all
            .iter()
            .filter(|p| found.binary_search(p).is_err())
            .collect();
        assert!(missed.is_empty(), "missed {missed:?}");
        for &(s, t) in &found {
            let (a, b) = (grown(&boxes[s as usize]), grown(&boxes[t as usize]));
            assert!(boxes_overlap(&a, &b), "{s} and {t} are apart");
        }
        // The rounded boxes hold the boxes they stand for.
        for b in &boxes {
            let c = cell(b);
            assert!(c.0.as_dvec3().cmple(b.0).all() && b.1.cmple(c.1.as_dvec3()).all());
        }
        // Every box in exactly one leaf, each leaf's bounds round its boxes.
        let mut seen = vec![0u32; boxes.len()];
        for node in tree.nodes.iter().filter(|n| n.children.is_none()) {
            for i in tree.leaf(node) {
                seen[tree.order[i] as usize] += 1;
                let b = &tree.boxes[i];
                assert!(node.bounds.0.cmple(b.0).all() && b.1.cmple(node.bounds.1).all());
            }
        }
        assert!(seen.iter().all(|&k| k == 1));
    }
}
