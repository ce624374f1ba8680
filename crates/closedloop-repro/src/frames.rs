//! Camera frames as a report figure: a grid of RGB images (e.g. what the visuomotor policy
//! saw during a test episode), each upscaled by an integer factor with nearest-neighbour
//! sampling so that small training images stay legible.

use crate::ReproError;
use std::path::Path;

/// One RGB frame, rows top to bottom, interleaved bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Width (px).
    pub width: usize,
    /// Height (px).
    pub height: usize,
    /// `height × width × 3` bytes.
    pub rgb: Vec<u8>,
}

/// Frames tiled left to right, `columns` per row.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameGrid {
    /// The frames (all the same size).
    pub frames: Vec<Frame>,
    /// Frames per row.
    pub columns: usize,
    /// Integer upscaling factor.
    pub scale: usize,
}

impl FrameGrid {
    /// Writes the grid as a PNG (2 px white gaps between frames).
    pub fn render(&self, path: &Path) -> Result<(), ReproError> {
        let first = self
            .frames
            .first()
            .ok_or_else(|| ReproError::Plot("no frames to draw".into()))?;
        let (w, h, s, gap) = (first.width, first.height, self.scale.max(1), 2);
        if let Some(f) = self.frames.iter().find(|f| (f.width, f.height) != (w, h)) {
            return Err(ReproError::Plot(format!(
                "frames differ in size: {}x{} and {w}x{h}",
                f.width, f.height
            )));
        }
        let cols = self.columns.clamp(1, self.frames.len());
        let rows = self.frames.len().div_ceil(cols);
        let (cw, ch) = (w * s + gap, h * s + gap);
        let mut img = image::RgbImage::from_pixel(
            (cols * cw) as u32,
            (rows * ch) as u32,
            image::Rgb([255, 255, 255]),
        );
        for (k, f) in self.frames.iter().enumerate() {
            let (ox, oy) = ((k % cols) * cw, (k / cols) * ch);
            for y in 0..h * s {
                for x in 0..w * s {
                    let i = 3 * ((y / s) * w + x / s);
                    img.put_pixel(
                        (ox + x) as u32,
                        (oy + y) as u32,
                        image::Rgb([f.rgb[i], f.rgb[i + 1], f.rgb[i + 2]]),
                    );
                }
            }
        }
        img.save(path)
            .map_err(|e| ReproError::Plot(format!("{}: {e}", path.display())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_has_the_tiled_size_and_the_frames_pixels() {
        let f = |v: u8| Frame {
            width: 4,
            height: 3,
            rgb: vec![v; 36],
        };
        let dir = tempfile::tempdir().expect("tmp");
        let p = dir.path().join("g.png");
        FrameGrid {
            frames: vec![f(10), f(200), f(90)],
            columns: 2,
            scale: 2,
        }
        .render(&p)
        .expect("render");
        let img = image::open(&p).expect("png").to_rgb8();
        assert_eq!((img.width(), img.height()), (2 * 10, 2 * 8));
        assert_eq!(img.get_pixel(11, 1).0, [200, 200, 200]);
        assert_eq!(img.get_pixel(1, 9).0, [90, 90, 90]);
    }
}
