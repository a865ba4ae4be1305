//! A small stroke font for labels on pictures (contact sheets, galleries): capitals,
//! figures and a few signs drawn as polylines on a 4 × 6 grid, stroked anti-aliased by
//! `tiny-skia` at any size. Lower case is drawn as capitals.

use super::Image;

/// The strokes of a character: polylines separated by `;`, points `x,y` (x 0..4 right,
/// y 0..6 down from the cap line to the baseline).
fn strokes(c: char) -> &'static str {
    match c.to_ascii_uppercase() {
        'A' => "0,6 0,2 2,0 4,2 4,6;0,4 4,4",
        'B' => "0,3 3,3 4,4 4,5 3,6 0,6 0,0 3,0 4,1 4,2 3,3",
        'C' => "4,1 3,0 1,0 0,1 0,5 1,6 3,6 4,5",
        'D' => "0,0 0,6 2,6 4,4 4,2 2,0 0,0",
        'E' => "4,0 0,0 0,6 4,6;0,3 3,3",
        'F' => "4,0 0,0 0,6;0,3 3,3",
        'G' => "4,1 3,0 1,0 0,1 0,5 1,6 3,6 4,5 4,3 2,3",
        'H' => "0,0 0,6;4,0 4,6;0,3 4,3",
        'I' => "1,0 3,0;2,0 2,6;1,6 3,6",
        'J' => "4,0 4,5 3,6 1,6 0,5",
        'K' => "0,0 0,6;4,0 0,4;1,3 4,6",
        'L' => "0,0 0,6 4,6",
        'M' => "0,6 0,0 2,3 4,0 4,6",
        'N' => "0,6 0,0 4,6 4,0",
        'O' => "1,0 3,0 4,1 4,5 3,6 1,6 0,5 0,1 1,0",
        'P' => "0,6 0,0 3,0 4,1 4,2 3,3 0,3",
        'Q' => "1,0 3,0 4,1 4,5 3,6 1,6 0,5 0,1 1,0;2,4 4,6",
        'R' => "0,6 0,0 3,0 4,1 4,2 3,3 0,3;2,3 4,6",
        'S' => "4,1 3,0 1,0 0,1 0,2 1,3 3,3 4,4 4,5 3,6 1,6 0,5",
        'T' => "0,0 4,0;2,0 2,6",
        'U' => "0,0 0,5 1,6 3,6 4,5 4,0",
        'V' => "0,0 2,6 4,0",
        'W' => "0,0 1,6 2,3 3,6 4,0",
        'X' => "0,0 4,6;4,0 0,6",
        'Y' => "0,0 2,3 4,0;2,3 2,6",
        'Z' => "0,0 4,0 0,6 4,6",
        '0' => "1,0 3,0 4,1 4,5 3,6 1,6 0,5 0,1 1,0;1,5 3,1",
        '1' => "1,1 2,0 2,6;1,6 3,6",
        '2' => "0,1 1,0 3,0 4,1 4,2 0,6 4,6",
        '3' => "0,1 1,0 3,0 4,1 4,2 3,3 1,3;3,3 4,4 4,5 3,6 1,6 0,5",
        '4' => "3,6 3,0 0,4 4,4",
        '5' => "4,0 0,0 0,3 3,3 4,4 4,5 3,6 0,6",
        '6' => "3,0 1,0 0,1 0,5 1,6 3,6 4,5 4,4 3,3 0,3",
        '7' => "0,0 4,0 1,6",
        '8' => "1,0 3,0 4,1 4,2 3,3 1,3 0,2 0,1 1,0;1,3 0,4 0,5 1,6 3,6 4,5 4,4 3,3",
        '9' => "4,3 1,3 0,2 0,1 1,0 3,0 4,1 4,5 3,6 1,6",
        '-' => "1,3 3,3",
        '.' => "2,5 2,6",
        ',' => "2,5 1,7",
        ':' => "2,1 2,2;2,4 2,5",
        '/' => "0,6 4,0",
        '(' => "3,0 2,1 2,5 3,6",
        ')' => "1,0 2,1 2,5 1,6",
        '#' => "1,0 1,6;3,0 3,6;0,2 4,2;0,4 4,4",
        '=' => "0,2 4,2;0,4 4,4",
        '+' => "2,1 2,5;0,3 4,3",
        '_' => "0,6 4,6",
        '×' => "1,2 3,5;3,2 1,5",
        '%' => "0,6 4,0;0,0 1,1;3,5 4,6",
        '\'' => "2,0 2,2",
        '°' => "1,0 2,0 2,1 1,1 1,0",
        ' ' => "",
        _ => "0,0 4,0 4,6 0,6 0,0",
    }
}

/// The width of `text` drawn `height` pixels tall.
pub fn width(text: &str, height: f32) -> f32 {
    text.chars().count() as f32 * 5.0 * height / 6.0
}

/// Draws `text` on `image` with its cap line at (x, y), `height` pixels from cap line to
/// baseline, in `rgb`.
pub fn draw(image: &mut Image, text: &str, x: f32, y: f32, height: f32, rgb: [u8; 3]) {
    use tiny_skia::{LineCap, LineJoin, Paint, PathBuilder, PixmapMut, Stroke, Transform};
    let (w, h) = (image.width, image.height);
    let Some(mut pix) = PixmapMut::from_bytes(&mut image.rgba, w, h) else {
        return;
    };
    let unit = height / 6.0;
    let mut pb = PathBuilder::new();
    for (k, c) in text.chars().enumerate() {
        let x0 = x + k as f32 * 5.0 * unit;
        for line in strokes(c).split(';').filter(|l| !l.is_empty()) {
            let mut first = true;
            for pt in line.split(' ') {
                let Some((a, b)) = pt.split_once(',') else {
                    continue;
                };
                let (a, b): (f32, f32) = (a.parse().unwrap_or(0.0), b.parse().unwrap_or(0.0));
                let (px, py) = (x0 + a * unit, y + b * unit);
                if first {
                    pb.move_to(px, py);
                    first = false;
                } else {
                    pb.line_to(px, py);
                }
            }
        }
    }
    let Some(path) = pb.finish() else {
        return;
    };
    let mut paint = Paint::default();
    paint.set_color_rgba8(rgb[0], rgb[1], rgb[2], 255);
    paint.anti_alias = true;
    let stroke = Stroke {
        width: (0.75 * unit).max(1.0),
        line_cap: LineCap::Round,
        line_join: LineJoin::Round,
        ..Stroke::default()
    };
    pix.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_character_used_in_labels_has_its_own_strokes_and_draws_ink() {
        let unknown = strokes('\u{1}');
        for c in "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-.,:/()#=+_×%'°".chars() {
            assert_ne!(strokes(c), unknown, "{c}");
        }
        let mut img = Image::filled(200, 40, [255, 255, 255]);
        draw(&mut img, "08 HEART 24×2", 4.0, 8.0, 18.0, [0, 0, 0]);
        let inked = img.rgba.chunks(4).filter(|p| p[0] < 128).count();
        assert!(inked > 200, "{inked} dark pixels");
        assert!((width("ABC", 12.0) - 30.0).abs() < 1e-6);
    }
}
