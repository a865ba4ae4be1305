//! A band's two edges: where its face meets its bore — a side zipped between their
//! boundary rows, one ring of vertices where they meet with no flat between (a round
//! section), or a bell's crown closed over the top to the axis.

use glam::{DVec2, DVec3};

use super::{Faces, Grid, Sheet};
use crate::mesh::Mesh;
use crate::surface::SheetChart;

/// The band's two edges: the face's boundary row (of the sheet `outer`, its points made
/// the vertices `foot`) zipped to the bore's; or, a bell's crown, each closed over the
/// top to the axis.
pub(super) fn edges(
    mesh: &mut Mesh,
    faces: &dyn Faces,
    (outer, foot): (&Sheet, &[u32]),
    (bore, inner): (&Sheet, &[u32]),
    grid: &Grid,
    chart: SheetChart,
) -> Option<()> {
    for (y, upper) in [(0.0, false), (grid.width, true)] {
        let o = outer.row(y, foot, grid.x_end);
        let i = bore.row(y, inner, grid.x_end);
        match faces.crown().filter(|_| upper) {
            Some((face_cap, bore_cap)) => {
                crown(mesh, &o, face_cap, chart, true)?;
                crown(mesh, &i, bore_cap, chart, false)?;
            }
            None => zip_rings(&o, &i, upper, &mut mesh.triangles),
        }
    }
    Some(())
}

/// Where the face's and the bore's edge rows are one ring of corners ([`Faces::edges_meet`]):
/// each of the bore sheet's points on an edge made the face's vertex at the same place
/// (`inner` and `foot` the two sheets' vertices). `None` where the two rows do not have
/// the same points.
pub(super) fn meet_at_edges(
    outer: &Sheet,
    foot: &[u32],
    bore: &Sheet,
    inner: &mut [u32],
    width: f64,
) -> Option<()> {
    let on_edge = |s: &Sheet| -> Vec<((u64, u64), usize)> {
        let mut v: Vec<_> = (s.points.iter().enumerate())
            .filter(|(_, p)| p.y == 0.0 || p.y == width)
            .map(|(i, p)| ((p.y.to_bits(), p.x.to_bits()), i))
            .collect();
        v.sort_unstable();
        v
    };
    let (o, i) = (on_edge(outer), on_edge(bore));
    if o.len() != i.len() || o.iter().zip(&i).any(|(a, b)| a.0 != b.0) {
        return None;
    }
    for (a, b) in o.iter().zip(&i) {
        inner[b.1] = foot[a.1];
    }
    Some(())
}

/// The side between two rings round the band at one edge — `outer` (the face's boundary)
/// and `inner` (the bore's), each closed and in order round the band — triangulated by
/// advancing along whichever ring comes next; facing −z at the lower edge, +z at the
/// upper.
fn zip_rings(outer: &[(f64, u32)], inner: &[(f64, u32)], upper: bool, out: &mut Vec<[u32; 3]>) {
    let (mut a, mut b) = (0, 0);
    while a + 1 < outer.len() || b + 1 < inner.len() {
        let along_outer =
            b + 1 >= inner.len() || (a + 1 < outer.len() && outer[a + 1].0 <= inner[b + 1].0);
        let t = if along_outer {
            a += 1;
            [outer[a].1, outer[a - 1].1, inner[b].1]
        } else {
            b += 1;
            [outer[a].1, inner[b - 1].1, inner[b].1]
        };
        out.push(if upper { [t[0], t[2], t[1]] } else { t });
    }
}

/// The crown over a face's upper `row` (its vertices in order round the axis, the first
/// again at the end): a ring of vertices at each of `profile`'s points (r, z) turned to
/// the row's columns, the last point a pole on the axis; facing away from the axis
/// (`outward`, a bell's outside) or towards it (its inside). `None` where the row is not
/// a closed ring.
fn crown(
    mesh: &mut Mesh,
    row: &[(f64, u32)],
    profile: &[DVec2],
    chart: SheetChart,
    outward: bool,
) -> Option<()> {
    if row.len() < 4 || row[0].1 != row[row.len() - 1].1 {
        return None;
    }
    let turns: Vec<f64> = row[..row.len() - 1]
        .iter()
        .map(|&(x, _)| chart.to_uv(DVec2::new(x, 0.0)).x)
        .collect();
    let mut below: Vec<u32> = row.iter().map(|&(_, v)| v).collect();
    let push = |t: [u32; 3], tris: &mut Vec<[u32; 3]>| {
        tris.push(if outward { t } else { [t[0], t[2], t[1]] });
    };
    for (j, p) in profile.iter().enumerate() {
        let n = turns.len();
        if j + 1 == profile.len() {
            mesh.vertices.push(DVec3::new(0.0, 0.0, p.y));
            let pole = mesh.vertices.len() as u32 - 1;
            for i in 0..n {
                push([below[i], below[i + 1], pole], &mut mesh.triangles);
            }
            break;
        }
        let first = mesh.vertices.len() as u32;
        mesh.vertices.extend(turns.iter().map(|&u| {
            let (s, c) = (std::f64::consts::TAU * u).sin_cos();
            DVec3::new(p.x * c, p.x * s, p.y)
        }));
        let mut above: Vec<u32> = (first..first + n as u32).collect();
        above.push(first);
        for i in 0..n {
            push([below[i], below[i + 1], above[i + 1]], &mut mesh.triangles);
            push([below[i], above[i + 1], above[i]], &mut mesh.triangles);
        }
        below = above;
    }
    Some(())
}
