//! Tests of `mod`.

use super::*;

fn decoded(png: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(png))
        .read_info()
        .expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("sized")];
    let info = reader.next_frame(&mut buf).expect("a frame");
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn a_picture_reads_back_from_its_png_either_way_it_is_compressed() {
    let mut pic = Image::filled(37, 21, [200, 150, 40]);
    for (k, b) in pic.rgba.iter_mut().enumerate() {
        if k % 4 != 3 {
            *b = (k * 7 % 251) as u8;
        }
    }
    for png in [pic.png(), pic.png_quick()] {
        let (w, h, rgba) = decoded(&png.expect("encodes"));
        assert_eq!((w, h), (37, 21));
        assert_eq!(rgba, pic.rgba);
    }
    // A half-covered pixel (premultiplied) is written with straight alpha.
    let mut half = Image::filled(16, 16, [0, 0, 0]);
    half.rgba[..4].copy_from_slice(&[50, 100, 0, 128]);
    let (_, _, rgba) = decoded(&half.png_quick().expect("encodes"));
    assert_eq!(&rgba[..4], &[100, 199, 0, 128]);
    assert_eq!(&rgba[4..8], &[0, 0, 0, 255]);
}

#[test]
fn triangles_sharing_edges_cover_every_sample_once() {
    // A 40 × 40 sample square cut into jittered cells, two triangles each, in both
    // windings: every sample inside is hit exactly once (no cracks, no double hits).
    let (n, size) = (9, 40.0 * SUB);
    let mut rng = crate::pack::Rng::new(7);
    let mut grid = vec![(0i64, 0i64); (n + 1) * (n + 1)];
    for j in 0..=n {
        for i in 0..=n {
            let jitter = |k: usize, r: &mut crate::pack::Rng| {
                if k == 0 || k == n {
                    0.0
                } else {
                    (r.next_f64() - 0.5) * 0.6 * size / n as f64
                }
            };
            let (jx, jy) = (jitter(i, &mut rng), jitter(j, &mut rng));
            grid[j * (n + 1) + i] = (
                (i as f64 * size / n as f64 + jx + 3.3 * SUB).round() as i64,
                (j as f64 * size / n as f64 + jy + 2.7 * SUB).round() as i64,
            );
        }
    }
    let mut hits = vec![0u32; 64 * 64];
    for j in 0..n {
        for i in 0..n {
            let at = |a: usize, b: usize| {
                let p = grid[b * (n + 1) + a];
                (p.0, p.1, 0.0f32)
            };
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            for (p, q, r) in [(a, b, c), (a, c, d)] {
                // Clockwise on the y-down screen, as the renderer hands them over.
                let area = (q.0 - p.0) * (r.1 - p.1) - (q.1 - p.1) * (r.0 - p.0);
                let (q, r) = if area > 0 { (r, q) } else { (q, r) };
                raster(p, q, r, 0, 64, 64, |x, y, _| hits[y * 64 + x] += 1);
            }
        }
    }
    for y in 4..42 {
        for x in 4..43 {
            assert_eq!(hits[y * 64 + x], 1, "sample ({x}, {y})");
        }
    }
    assert_eq!(hits[0], 0);
}

fn sphere(n: usize) -> Mesh {
    // A UV sphere of radius 10, closed and outward.
    let mut m = Mesh::default();
    m.vertices.push(DVec3::new(0.0, 0.0, -10.0));
    for j in 1..n {
        let phi = std::f64::consts::PI * j as f64 / n as f64 - std::f64::consts::FRAC_PI_2;
        for i in 0..2 * n {
            let th = std::f64::consts::PI * i as f64 / n as f64;
            m.vertices
                .push(10.0 * DVec3::new(phi.cos() * th.cos(), phi.cos() * th.sin(), phi.sin()));
        }
    }
    m.vertices.push(DVec3::new(0.0, 0.0, 10.0));
    let ring = |j: usize, i: usize| (1 + (j - 1) * 2 * n + i % (2 * n)) as u32;
    let top = (m.vertices.len() - 1) as u32;
    for i in 0..2 * n {
        m.triangles.push([0, ring(1, i + 1), ring(1, i)]);
        m.triangles.push([top, ring(n - 1, i), ring(n - 1, i + 1)]);
        for j in 1..n - 1 {
            let (a, b, c, d) = (
                ring(j, i),
                ring(j, i + 1),
                ring(j + 1, i + 1),
                ring(j + 1, i),
            );
            m.triangles.push([a, b, c]);
            m.triangles.push([a, c, d]);
        }
    }
    m
}

#[test]
fn a_fixed_scale_draws_millimetres_at_that_scale_where_panned() {
    // The radius-10 sphere at 2 px/mm: 40 px across, whatever the side; panned 10 mm
    // right and 5 up, its centre moves 20 px right and 10 px up.
    let m = sphere(48);
    let mut o = Options::square(128);
    o.supersample = 1;
    let tone = Tone::new();
    for (view, pan) in [
        ("front", [0.0, 0.0]),
        ("30,-60", [0.0, 0.0]),
        ("iso", [10.0, 5.0]),
    ] {
        o.view = View::parse(view).unwrap();
        o.framing = Framing::Scale {
            px_per_mm: 2.0,
            pan_mm: pan,
        };
        let pic = render(&m, &o).unwrap();
        let ink = |x: u32, y: u32| {
            let p = &pic.rgba[((y * 128 + x) * 4) as usize..][..3];
            let t = tone.map(background((y as f32 + 0.5) / 128.0));
            p.iter()
                .zip(t)
                .any(|(a, b)| (*a as i32 - b as i32).abs() > 3)
        };
        let (mut lo, mut hi, mut top, mut bottom) = (128, 0, 128, 0);
        for y in 0..128 {
            for x in 0..128 {
                if ink(x, y) {
                    (lo, hi, top, bottom) = (lo.min(x), hi.max(x), top.min(y), bottom.max(y));
                }
            }
        }
        let (width, mid_x, mid_y) = (
            hi - lo + 1,
            (lo + hi + 1) as f64 / 2.0,
            (top + bottom + 1) as f64 / 2.0,
        );
        assert!((39..=41).contains(&width), "{view}: {width} px across");
        assert!(
            (mid_x - 64.0 - 2.0 * pan[0]).abs() <= 1.0,
            "{view}: centre x {mid_x}"
        );
        assert!(
            (mid_y - 64.0 + 2.0 * pan[1]).abs() <= 1.0,
            "{view}: centre y {mid_y}"
        );
    }
    o.framing = Framing::Scale {
        px_per_mm: f64::NAN,
        pan_mm: [0.0, 0.0],
    };
    assert_eq!(render(&m, &o), Err(RenderError::Framing));
    assert!((Framing::any_side(20.0, 100) - 4.5).abs() < 1e-12);
}

#[test]
fn a_sphere_is_drawn_whole_lit_and_alike_from_every_side() {
    let m = sphere(48);
    assert!(crate::check::check(&m).is_valid());
    let mut o = Options::square(128);
    o.supersample = 1;
    let tone = Tone::new();
    for view in ["front", "top", "iso", "back", "30,-60"] {
        o.view = View::parse(view).unwrap();
        let pic = render(&m, &o).unwrap();
        // Inside 0.95 of the silhouette's radius (0.9 × 64 px) no background shows.
        let bg = |x: u32, y: u32| {
            let p = &pic.rgba[((y * 128 + x) * 4) as usize..][..3];
            let t = tone.map(background((y as f32 + 0.5) / 128.0));
            p.iter()
                .zip(t)
                .all(|(a, b)| (*a as i32 - b as i32).abs() <= 3)
        };
        let mut inside = 0;
        for y in 0..128 {
            for x in 0..128 {
                let r = ((x as f64 + 0.5 - 64.0).powi(2) + (y as f64 + 0.5 - 64.0).powi(2)).sqrt();
                if r < 0.95 * 0.9 * 64.0 {
                    inside += 1;
                    assert!(!bg(x, y), "{view}: a crack at ({x}, {y})");
                }
                if r > 1.05 * 0.9 * 64.0 {
                    assert!(bg(x, y), "{view}: ink outside the sphere at ({x}, {y})");
                }
            }
        }
        assert!(inside > 9000);
    }
    // Every finish draws, differently; bad sizes are refused.
    let pics: Vec<Vec<u8>> = ["22k", "18k-rose", "silver-925", "wax"]
        .iter()
        .map(|k| {
            render(
                &m,
                &Options {
                    finish: Finish::of_metal(k),
                    ..Options::square(32)
                },
            )
            .unwrap()
            .rgba
        })
        .collect();
    for i in 0..pics.len() {
        for j in i + 1..pics.len() {
            assert_ne!(pics[i], pics[j]);
        }
    }
    assert!(render(&m, &Options::square(8)).is_err());
    assert!(render(&Mesh::default(), &Options::square(64)).is_err());
    assert!(View::parse("sideways").is_err() && View::parse("10,95").is_err());
    let sheet = turntable(&m, Finish::Silver, 8, 20.0, 64).unwrap();
    assert_eq!((sheet.width, sheet.height), (3 * 64, 3 * 64));
}

#[test]
fn bodies_drawn_together_hide_one_another_each_in_its_own_finish() {
    // A gold sphere of radius 10 and, above it, a ruby of radius 4: seen from the top,
    // the middle is the ruby's (red over everything else), the rim the gold's, as the
    // gold alone draws it there.
    let gold = sphere(48);
    let mut ruby = sphere(48);
    for p in &mut ruby.vertices {
        *p = *p * 0.4 + DVec3::new(0.0, 0.0, 12.0);
    }
    let gem = Finish::Gem {
        colour: [205, 18, 48],
        faceted: false,
    };
    let o = Options {
        view: View::TOP,
        framing: Framing::Scale {
            px_per_mm: 6.0,
            pan_mm: [0.0, 0.0],
        },
        ..Options::square(128)
    };
    let both = render_bodies(&[(&gold, Finish::Gold(22)), (&ruby, gem)], &o).unwrap();
    let alone = render(&gold, &o).unwrap();
    let px = |pic: &Image, x: u32, y: u32| {
        let k = ((y * 128 + x) * 4) as usize;
        [
            pic.rgba[k] as i32,
            pic.rgba[k + 1] as i32,
            pic.rgba[k + 2] as i32,
        ]
    };
    // The ruby's middle (its 4 mm radius is 24 px round the centre).
    let [r, g, b] = px(&both, 64, 70);
    assert!(r > 2 * g && r > 2 * b, "the ruby drawn {r},{g},{b}");
    // The gold's rim, 8 mm out: as the gold alone draws it, and gold (red over blue).
    let rim = px(&both, 64 + 48, 64);
    assert_eq!(rim, px(&alone, 64 + 48, 64));
    assert!(rim[0] > rim[2] + 30, "the gold drawn {rim:?}");
    // A faceted stone shows each facet flat: a coarse sphere drawn faceted has far fewer
    // distinct colours than drawn smooth.
    let coarse = sphere(6);
    let colours = |faceted: bool| {
        let f = Finish::Gem {
            colour: [236, 240, 246],
            faceted,
        };
        let pic = render(
            &coarse,
            &Options {
                finish: f,
                supersample: 1,
                ..Options::square(128)
            },
        )
        .unwrap();
        let mut seen: Vec<[u8; 3]> = (0..128 * 128)
            .map(|k| [pic.rgba[4 * k], pic.rgba[4 * k + 1], pic.rgba[4 * k + 2]])
            .collect();
        seen.sort_unstable();
        seen.dedup();
        seen.len()
    };
    let (flat, smooth) = (colours(true), colours(false));
    assert!(3 * flat < smooth, "faceted {flat} colours, smooth {smooth}");
}
