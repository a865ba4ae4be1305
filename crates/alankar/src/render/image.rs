//! A picture: RGBA pixels, filled, pasted and encoded as PNG (at png's balanced level
//! for files, its fast level for the studio's views).

/// An RGBA picture, 8 bits a channel, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// RGBA bytes, premultiplied (opaque everywhere but where asked).
    pub rgba: Vec<u8>,
}

impl Image {
    /// A picture of one colour.
    pub fn filled(width: u32, height: u32, rgb: [u8; 3]) -> Image {
        let mut rgba = Vec::with_capacity((width * height * 4) as usize);
        for _ in 0..width * height {
            rgba.extend_from_slice(&[rgb[0], rgb[1], rgb[2], 255]);
        }
        Image {
            width,
            height,
            rgba,
        }
    }

    /// `other` copied in with its top-left corner at (x, y), clipped to this picture.
    pub fn paste(&mut self, other: &Image, x: u32, y: u32) {
        for row in 0..other.height.min(self.height.saturating_sub(y)) {
            let w = other.width.min(self.width.saturating_sub(x)) as usize;
            let from = (row * other.width * 4) as usize;
            let to = (((y + row) * self.width + x) * 4) as usize;
            self.rgba[to..to + 4 * w].copy_from_slice(&other.rgba[from..from + 4 * w]);
        }
    }

    /// The picture as PNG bytes, compressed well (for files).
    pub fn png(&self) -> Result<Vec<u8>, String> {
        self.encoded(png::Compression::Balanced)
    }

    /// The picture as PNG bytes, compressed quickly (for a picture sent at once, as the
    /// studio's: about a third of the time, files a fifth larger).
    pub fn png_quick(&self) -> Result<Vec<u8>, String> {
        self.encoded(png::Compression::Fast)
    }

    fn encoded(&self, compression: png::Compression) -> Result<Vec<u8>, String> {
        if self.width == 0 || self.height == 0 {
            return Err("a picture of no size".into());
        }
        let mut out = Vec::new();
        let mut encoder = png::Encoder::new(&mut out, self.width, self.height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(compression);
        let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
        // PNG holds straight alpha: a pixel that is not opaque is demultiplied.
        let straight;
        let data = if self.rgba.chunks_exact(4).all(|p| p[3] == 255) {
            &self.rgba
        } else {
            straight = self
                .rgba
                .chunks_exact(4)
                .flat_map(|p| {
                    let a = p[3] as u32;
                    let un = |c: u8| {
                        (c as u32 * 255 + a / 2)
                            .checked_div(a)
                            .map_or(0, |v| v.min(255) as u8)
                    };
                    [un(p[0]), un(p[1]), un(p[2]), p[3]]
                })
                .collect::<Vec<u8>>();
            &straight
        };
        writer.write_image_data(data).map_err(|e| e.to_string())?;
        writer.finish().map_err(|e| e.to_string())?;
        Ok(out)
    }
}
