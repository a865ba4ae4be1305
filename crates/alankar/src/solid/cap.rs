//! A bead built on the face: where a ball sunk into the face meets it, the face stops (a
//! ring of the face's own vertices, the region's outline), and the ball's part above the
//! face rises from that ring to its top — each ring vertex the foot of a column of
//! points on the sphere, bending up to the pole over the ball's centre. The ball's
//! undercut (it is widest above the face when sunk less than half) is kept, as a
//! granulated bead's is; no boolean joins it.

use crate::hash::HashMap;

use glam::DVec3;

use crate::mesh::Mesh;

/// A ball standing on the face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Ball {
    /// Its centre, mm.
    pub centre: DVec3,
    /// Its radius, mm (the faceted ball's, scaled to the exact sphere's volume).
    pub radius: f64,
    /// Straight out of the face under its centre: the way to its top.
    pub up: DVec3,
    /// The rings of points from the face to the top (the top itself the last).
    pub levels: usize,
}

/// The balls' columns and tops, made as the walls along their rings ask for them.
#[derive(Default)]
pub(super) struct Caps {
    /// Each (ring vertex, region)'s column above its foot, the foot not included.
    columns: HashMap<(u32, u32), Vec<u32>>,
    /// Each region's top.
    tops: HashMap<u32, u32>,
}

impl Caps {
    /// The ball's surface over the ring edge `from` → `to` (the ball's region on its
    /// left; the ring vertices named by their indices on the sheet, their feet the mesh
    /// vertices `feet`), from the face up to the top.
    pub(super) fn wall(
        &mut self,
        mesh: &mut Mesh,
        ball: &Ball,
        region: u32,
        (from, to): (u32, u32),
        feet: (u32, u32),
    ) {
        let top = *self.tops.entry(region).or_insert_with(|| {
            mesh.vertices.push(ball.centre + ball.radius * ball.up);
            mesh.vertices.len() as u32 - 1
        });
        let mut column = |v: u32, foot: u32| -> Vec<u32> {
            let mut c = vec![foot];
            c.extend(
                self.columns
                    .entry((v, region))
                    .or_insert_with(|| column_over(mesh, ball, foot))
                    .iter()
                    .copied(),
            );
            c.push(top);
            c
        };
        let (a, b) = (column(from, feet.0), column(to, feet.1));
        for k in 0..a.len() - 1 {
            mesh.triangles.push([a[k], b[k], b[k + 1]]);
            if k + 2 < a.len() {
                mesh.triangles.push([a[k], b[k + 1], a[k + 1]]);
            }
        }
    }
}

/// The points on the ball above the face's vertex `foot`: the way from the centre to the
/// foot turned up towards the top in equal steps, one a level, short of the top.
fn column_over(mesh: &mut Mesh, ball: &Ball, foot: u32) -> Vec<u32> {
    let w = (mesh.vertices[foot as usize] - ball.centre).normalize_or(-ball.up);
    let angle = w.angle_between(ball.up);
    // The axis to turn about: square to both (any square to `up` where they are in line).
    let axis = w
        .cross(ball.up)
        .try_normalize()
        .unwrap_or_else(|| ball.up.any_orthonormal_vector());
    (1..ball.levels)
        .map(|k| {
            let turn = glam::DQuat::from_axis_angle(axis, angle * k as f64 / ball.levels as f64);
            mesh.vertices.push(ball.centre + ball.radius * (turn * w));
            mesh.vertices.len() as u32 - 1
        })
        .collect()
}
