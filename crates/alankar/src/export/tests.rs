//! Tests of `export`.

use super::*;
use crate::check::check;

fn unit_box() -> Mesh {
    Mesh {
        vertices: (0..8)
            .map(|i| {
                // Coordinates f32 cannot hold exactly, so a round trip shows its rounding.
                DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64) * 10.1
                    + DVec3::splat(0.3)
            })
            .collect(),
        triangles: vec![
            [0, 2, 3],
            [0, 3, 1],
            [4, 5, 7],
            [4, 7, 6],
            [0, 1, 5],
            [0, 5, 4],
            [2, 6, 7],
            [2, 7, 3],
            [0, 4, 6],
            [0, 6, 2],
            [1, 3, 7],
            [1, 7, 5],
        ],
    }
}

fn same_solid(a: &Mesh, b: &Mesh) -> f64 {
    // The largest distance from a vertex of `a` to the nearest of `b`.
    a.vertices
        .iter()
        .map(|p| {
            b.vertices
                .iter()
                .map(|q| p.distance(*q))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

#[test]
fn stls_written_from_every_pool_thread_at_once_all_finish() {
    // Several blocks each, written from tasks of the pool that lays their facets
    // out (as the gallery writes its variations): a writer that blocked a pool
    // thread on a thread of its own deadlocked the pool.
    use rayon::prelude::*;
    let big = Mesh {
        vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y],
        triangles: vec![[0, 1, 2]; 3 * STL_BLOCK + 7],
    };
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let sizes: Vec<usize> = (0..4 * rayon::current_num_threads())
            .into_par_iter()
            .map(|_| {
                let mut out = Vec::new();
                write_stl(&mut out, &big).unwrap();
                out.len()
            })
            .collect();
        let _ = tx.send(sizes);
    });
    let sizes = rx
        .recv_timeout(std::time::Duration::from_secs(120))
        .expect("the writers finished");
    assert!(sizes.iter().all(|&n| n == 84 + 50 * (3 * STL_BLOCK + 7)));
}

#[test]
fn every_format_round_trips_and_writes_atomically() {
    let dir = std::env::temp_dir().join(format!("alankar-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mesh = unit_box();
    let written = mesh.as_written();
    let checks = check(&written);
    let meta = Meta::new("box", "22k", "a test box");
    for (file, ascii, exact) in [
        ("box.stl", false, &written),
        ("box-text.stl", true, &written),
        ("box.obj", false, &mesh),
        ("box.3mf", false, &mesh),
    ] {
        let path = dir.join(file);
        write_solid(
            &path,
            Format::of(&path, ascii).unwrap(),
            &mesh,
            &checks,
            &meta,
        )
        .unwrap();
        let back = crate::import::read_mesh(&path).unwrap();
        assert!(check(&back).is_valid(), "{file}");
        assert_eq!(back.triangles.len(), 12, "{file}");
        // STL holds f32: it reads back exactly what the checker checked; OBJ and 3MF
        // hold the f64 coordinates exactly.
        assert_eq!(same_solid(exact, &back), 0.0, "{file}");
        assert!((back.volume() - exact.volume()).abs() < 1e-9, "{file}");
    }
    let text = std::fs::read_to_string(dir.join("box-text.stl")).unwrap();
    assert!(text.starts_with("solid box") && text.contains("facet normal"));
    // An invalid mesh, or checks of another mesh, write nothing.
    let mut open = mesh.clone();
    open.triangles.pop();
    let bad = dir.join("open.stl");
    let e = write_solid(&bad, Format::Stl, &open, &check(&open), &meta).unwrap_err();
    assert!(e.to_string().contains("open edges"), "{e}");
    assert!(write_solid(&bad, Format::Stl, &open, &checks, &meta).is_err());
    assert!(!bad.exists());
    assert!(Format::of(&dir.join("box.step"), false).is_err());
    let mut left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["box-text.stl", "box.3mf", "box.obj", "box.stl"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_3mf_names_the_part_its_metal_and_millimetres() {
    let bytes = three_mf(
        &unit_box(),
        &Meta::new("bangle-hearts", "18k-rose", "a <test>"),
    )
    .unwrap();
    let models = threemf::read(std::io::Cursor::new(&bytes[..])).unwrap();
    let m = &models[0];
    assert!(matches!(m.unit, threemf::model::Unit::Millimeter));
    assert_eq!(m.resources.object[0].name.as_deref(), Some("bangle-hearts"));
    assert_eq!(m.resources.object[0].pid, Some(1));
    assert!(m
        .metadata
        .iter()
        .any(|d| d.name == "Title" && d.value.as_deref() == Some("bangle-hearts")));
    // The material, defined before the object that uses it.
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(&bytes[..])).unwrap();
    let mut xml = String::new();
    std::io::Read::read_to_string(&mut zip.by_name("3D/3dmodel.model").unwrap(), &mut xml).unwrap();
    // The material in the core namespace (no materials-extension prefix), defined
    // before the object that uses it; the metadata the specification names.
    assert!(!xml.contains("m:base") && !xml.contains("xmlns:m"));
    let base = xml
        .find("<base name=\"18k rose gold\" displaycolor=\"#")
        .unwrap();
    assert!(xml.find("<basematerials id=\"1\">").unwrap() < base);
    assert!(base < xml.find("<object").unwrap());
    assert!(xml.contains("a &lt;test&gt;"));
    for name in ["Title", "Description", "CreationDate", "Application"] {
        assert!(
            xml.contains(&format!("<metadata name=\"{name}\">")),
            "{name}"
        );
    }
    // The thumbnail: a 256-pixel PNG, with its relationship and content type.
    let mut png = Vec::new();
    std::io::Read::read_to_end(
        &mut zip.by_name("Metadata/thumbnail.png").unwrap(),
        &mut png,
    )
    .unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(
        u32::from_be_bytes([png[16], png[17], png[18], png[19]]),
        256
    );
    let mut rels = String::new();
    std::io::Read::read_to_string(&mut zip.by_name("_rels/.rels").unwrap(), &mut rels).unwrap();
    assert!(rels.contains("Target=\"/Metadata/thumbnail.png\"") && rels.contains(THUMBNAIL_REL));
    let mut types = String::new();
    std::io::Read::read_to_string(&mut zip.by_name("[Content_Types].xml").unwrap(), &mut types)
        .unwrap();
    assert!(types.contains("Extension=\"png\" ContentType=\"image/png\""));
}

#[test]
fn a_3mf_of_two_parts_has_an_object_and_a_material_each_placed_by_its_item() {
    let b = unit_box();
    let meta = Meta::new("set", "22k", "two parts");
    let parts = [
        Part {
            name: "ring",
            mesh: &b,
            material: "22k gold",
            colour: [200, 160, 60],
            transform: None,
        },
        Part {
            name: "stone",
            mesh: &b,
            material: "ruby",
            colour: [180, 20, 40],
            transform: Some([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 5.0, 0.0, 0.0]),
        },
    ];
    let bytes = three_mf_parts(&parts, &meta).unwrap();
    let models = threemf::read(std::io::Cursor::new(&bytes[..])).unwrap();
    let m = &models[0];
    let names: Vec<_> = m
        .resources
        .object
        .iter()
        .map(|o| o.name.clone().unwrap())
        .collect();
    assert_eq!(names, ["ring", "stone"]);
    assert_eq!(m.resources.object[1].pindex, Some(1));
    assert_eq!(m.build.item.len(), 2);
    assert_eq!(m.build.item[1].transform.unwrap()[9], 5.0);
    assert!(three_mf_parts(&[], &meta).is_err());
    // Read back: two bodies, the second moved 5 mm along x, each a valid solid.
    let bodies = crate::import::three_mf_bodies(&bytes).unwrap();
    assert_eq!(bodies.len(), 2);
    assert_eq!(bodies[1].name, "stone");
    let (lo0, _) = bodies[0].mesh.bounds().unwrap();
    let (lo1, _) = bodies[1].mesh.bounds().unwrap();
    assert!((lo1.x - lo0.x - 5.0).abs() < 1e-12);
    for body in &bodies {
        let c = crate::check::check(&body.mesh);
        assert!(c.is_valid() && c.shells == 1);
        assert!(
            (c.volume_mm3 - 10.1f64.powi(3)).abs() < 1e-9,
            "{}",
            c.volume_mm3
        );
    }
}

#[test]
fn creation_dates_are_civil_days() {
    assert_eq!(civil_from_days(0), (1970, 1, 1));
    assert_eq!(civil_from_days(11_016), (2000, 2, 29));
    assert_eq!(civil_from_days(20_804), (2026, 12, 17));
    assert_eq!(civil_from_days(-1), (1969, 12, 31));
}

#[test]
fn a_piece_with_stones_writes_each_stone_beside_the_metal_in_3mf_and_obj_not_stl() {
    let metal = unit_box();
    let mut stone = unit_box();
    for v in &mut stone.vertices {
        *v = *v * 0.2 + DVec3::new(20.0, 0.0, 0.0);
    }
    let meta = Meta::new("piece", "22k", "a box and a stone");
    let beside = [Beside {
        name: "stone 1: ruby".into(),
        mesh: &stone,
        material: "ruby",
        colour: [205, 18, 48],
    }];
    let dir = std::env::temp_dir().join(format!("alankar-beside-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let checks = check(&metal);
    for (ext, bodies) in [("3mf", 2), ("obj", 2), ("stl", 1)] {
        let path = dir.join(format!("piece.{ext}"));
        let format = Format::of(&path, false).unwrap();
        write_piece(&path, format, &metal, &checks, &meta, &beside).unwrap();
        let read = crate::import::read_bodies(&path).unwrap();
        let merged = crate::import::merged(&read);
        let c = check(&merged);
        assert!(
            c.is_valid() && c.shells == bodies,
            "{ext}: {} shells",
            c.shells
        );
        let want = metal.volume() + if bodies == 2 { stone.volume() } else { 0.0 };
        assert!(
            (c.volume_mm3 - want).abs() < 1e-3 * want,
            "{ext}: {} against {want}",
            c.volume_mm3
        );
    }
    // The 3MF names the stone's object.
    let read = crate::import::read_bodies(&dir.join("piece.3mf")).unwrap();
    assert_eq!(read[1].name, "stone 1: ruby");
    // A stone that is not a solid is refused, and nothing written.
    let mut open = stone.clone();
    open.triangles.pop();
    let bad = [Beside {
        name: "stone 1".into(),
        mesh: &open,
        material: "ruby",
        colour: [205, 18, 48],
    }];
    let path = dir.join("bad.3mf");
    assert!(write_piece(&path, Format::ThreeMf, &metal, &checks, &meta, &bad).is_err());
    assert!(!path.exists());
    assert!(piece_bytes("bad.3mf", Format::ThreeMf, &metal, &checks, &meta, &bad).is_err());
    // As bytes (the studio's download), the same files.
    for ext in ["3mf", "obj", "stl"] {
        let path = dir.join(format!("piece.{ext}"));
        let format = Format::of(&path, false).unwrap();
        let bytes = piece_bytes("piece", format, &metal, &checks, &meta, &beside).unwrap();
        let again = dir.join(format!("again.{ext}"));
        std::fs::write(&again, &bytes).unwrap();
        let (a, b) = (
            crate::import::read_bodies(&path).unwrap(),
            crate::import::read_bodies(&again).unwrap(),
        );
        assert_eq!(a.len(), b.len(), "{ext}");
        for (k, (x, y)) in a.iter().zip(&b).enumerate() {
            // (An OBJ's first object reads by its file's name.)
            if k > 0 || ext == "3mf" {
                assert_eq!(x.name, y.name, "{ext}");
            }
            assert_eq!(x.mesh.triangles, y.mesh.triangles, "{ext}");
            assert_eq!(x.mesh.vertices, y.mesh.vertices, "{ext}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
