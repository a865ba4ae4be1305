//! `alankar check`: a mesh file read and checked (closed, oriented, manifold, self-intersections), each body apart.

use crate::*;

pub(crate) fn check_file(path: &Path, json: Option<&Path>) -> Result<(), Failure> {
    let t = Instant::now();
    let bodies = alankar::import::read_bodies(path).map_err(input)?;
    let mesh = alankar::import::merged(&bodies);
    let c = alankar::check::check(&mesh);
    let area = mesh.area();
    let (lo, hi) = mesh.bounds().unwrap_or_default();
    let size = hi - lo;
    say!(
        "{}: {} triangles, {} vertices",
        path.display(),
        mesh.triangles.len(),
        mesh.vertices.len()
    );
    say_topology(&mesh, &c);
    say!("  volume:     {:.4} mm³", c.volume_mm3);
    say!("  area:       {:.4} mm²", area);
    say!(
        "  size:       {:.3} × {:.3} × {:.3} mm",
        size.x,
        size.y,
        size.z
    );
    let mut weights = std::collections::BTreeMap::new();
    for m in alankar::metal::METALS {
        weights.insert(m.key, m.weight_g(c.volume_mm3));
    }
    say!(
        "  weight:     {}",
        alankar::metal::METALS
            .iter()
            .map(|m| format!("{} {:.2} g", m.key, weights[m.key]))
            .collect::<Vec<_>>()
            .join(", ")
    );
    // A file of several bodies (a 3MF's objects: a setting and its stones, the parts of a
    // set) is valid when each is a valid solid of one shell and none crosses another.
    let each: Vec<(String, alankar::check::MeshChecks)> = bodies
        .iter()
        .map(|b| (b.name.clone(), alankar::check::check(&b.mesh)))
        .collect();
    if bodies.len() > 1 {
        say!("  bodies:     {}", bodies.len());
        for ((name, bc), b) in each.iter().zip(&bodies) {
            say!(
                "    {name:?}: {} triangles, volume {:.4} mm³, {}",
                b.mesh.triangles.len(),
                bc.volume_mm3,
                if bc.is_valid() && bc.shells == 1 {
                    "a valid solid".to_string()
                } else {
                    format!("NOT a valid solid: {}; {} shells", bc.problems(), bc.shells)
                }
            );
        }
    }
    let apart =
        each.iter().all(|(_, bc)| bc.is_valid() && bc.shells == 1) && c.self_intersections == 0;
    let valid = if bodies.len() > 1 {
        apart
    } else {
        c.is_valid() && c.shells == 1
    };
    say!(
        "  verdict:    {} (checked in {:.0} ms)",
        verdict(valid, bodies.len(), &c),
        t.elapsed().as_secs_f64() * 1e3
    );
    if let Some(p) = json {
        let findings = Findings {
            checks: &c,
            valid,
            area,
            size: [size.x, size.y, size.z],
            weights: &weights,
        };
        write_json(p, path, &findings, &each, &bodies)?;
    }
    if valid {
        Ok(())
    } else {
        Err(Failure::Invalid)
    }
}

/// Whether the mesh is closed, oriented and manifold, with the first open edges; its
/// degenerate triangles, crossings and shells (each shell's place).
fn say_topology(mesh: &alankar::Mesh, c: &alankar::check::MeshChecks) {
    let yes = |b: bool| if b { "yes" } else { "NO" };
    say!(
        "  closed:     {} ({} open edges)",
        yes(c.closed),
        c.open_edges
    );
    if c.open_edges > 0 {
        let open = alankar::check::open_edges(mesh);
        for (a, b) in open.iter().take(3) {
            let (p, q) = (mesh.vertices[*a as usize], mesh.vertices[*b as usize]);
            say!(
                "    open edge ({:.3}, {:.3}, {:.3}) to ({:.3}, {:.3}, {:.3}) mm",
                p.x,
                p.y,
                p.z,
                q.x,
                q.y,
                q.z
            );
        }
        if open.len() > 3 {
            say!("    … and {} more", open.len() - 3);
        }
    }
    say!(
        "  oriented:   {} ({} misoriented edges)",
        yes(c.oriented),
        c.misoriented_edges
    );
    say!(
        "  manifold:   {} ({} non-manifold edges, {} pinched vertices)",
        yes(c.manifold),
        c.non_manifold_edges,
        c.non_manifold_vertices
    );
    say!("  degenerate triangles:   {}", c.degenerate_triangles);
    say!("  non-finite vertices:    {}", c.non_finite_vertices);
    say!("  self-intersecting pairs: {}", c.self_intersections);
    say!("  shells:     {}", c.shells);
    if c.shells > 1 {
        for (k, (n, lo, hi)) in alankar::check::shell_bounds(mesh).iter().enumerate() {
            say!(
                "    shell {}: {n} triangles, ({:.3}, {:.3}, {:.3}) to ({:.3}, {:.3}, {:.3}) mm",
                k + 1,
                lo.x,
                lo.y,
                lo.z,
                hi.x,
                hi.y,
                hi.z
            );
        }
    }
}

/// The verdict on a file of `bodies` bodies checked together as `c`.
fn verdict(valid: bool, bodies: usize, c: &alankar::check::MeshChecks) -> String {
    if valid && bodies > 1 {
        format!("{} valid solids, none crossing another", bodies)
    } else if valid {
        "a valid solid".to_string()
    } else if bodies > 1 && c.self_intersections > 0 {
        format!(
            "NOT valid: {} bodies, and they cross each other ({} self-intersecting pairs)",
            bodies, c.self_intersections
        )
    } else if bodies > 1 {
        format!("NOT valid: {} bodies, not every one a valid solid", bodies)
    } else if c.is_valid() {
        format!("valid, but {} separate shells", c.shells)
    } else if c.shells > 1 {
        format!("NOT a valid solid: {}; {} shells", c.problems(), c.shells)
    } else {
        format!("NOT a valid solid: {}", c.problems())
    }
}

/// What was found of the whole file, for its JSON.
struct Findings<'a> {
    checks: &'a alankar::check::MeshChecks,
    valid: bool,
    area: f64,
    size: [f64; 3],
    weights: &'a std::collections::BTreeMap<&'static str, f64>,
}

/// The findings written to `p` as JSON: the whole file's and each body's.
fn write_json(
    p: &Path,
    path: &Path,
    f: &Findings,
    each: &[(String, alankar::check::MeshChecks)],
    bodies: &[alankar::import::Body],
) -> Result<(), Failure> {
    let doc = serde_json::json!({
        "file": path.display().to_string(),
        "checks": f.checks,
        "valid": f.valid,
        "area_mm2": f.area,
        "size_mm": f.size,
        "weight_g_by_metal": f.weights,
        "bodies": each.iter().zip(bodies).map(|((name, bc), b)| serde_json::json!({
            "name": name,
            "triangles": b.mesh.triangles.len(),
            "checks": bc,
            "volume_mm3": bc.volume_mm3,
        })).collect::<Vec<_>>(),
    });
    let text = serde_json::to_string_pretty(&doc)
        .context("serialising the findings")
        .map_err(Failure::Internal)?;
    export::write_bytes(p, text.as_bytes()).map_err(unwritten)?;
    Ok(())
}
