//! Writing results: PNG previews, float EXR, statistics. Every file is
//! written next to its destination and renamed into place, so an error never
//! leaves a half-written output.

use crate::Error;
use std::path::Path;

/// min, max, mean and the count of non-finite values of a buffer.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Stats {
    pub min: f32,
    pub max: f32,
    pub mean: f64,
    pub non_finite: usize,
    pub values: usize,
}

impl Stats {
    pub fn of(values: &[f32]) -> Stats {
        let mut s =
            Stats { min: f32::INFINITY, max: f32::NEG_INFINITY, mean: 0.0, non_finite: 0, values: values.len() };
        let mut sum = 0.0f64;
        for &v in values {
            if v.is_finite() {
                s.min = s.min.min(v);
                s.max = s.max.max(v);
                sum += f64::from(v);
            } else {
                s.non_finite += 1;
            }
        }
        let finite = values.len() - s.non_finite;
        s.mean = if finite > 0 { sum / finite as f64 } else { 0.0 };
        if finite == 0 {
            s.min = 0.0;
            s.max = 0.0;
        }
        s
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder.
pub fn write_atomic(path: &Path, write: impl FnOnce(&Path) -> Result<(), String>) -> Result<(), Error> {
    let tmp = path.with_extension(format!(
        "{}.partial",
        path.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_default()
    ));
    let fail = |message: String| Error::Output { path: path.to_path_buf(), message };
    if let Err(e) = write(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        fail(e.to_string())
    })
}

fn to_u8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

/// Linear to sRGB-encoded.
pub fn srgb(v: f32) -> f32 {
    let v = if v.is_finite() { v.clamp(0.0, 1.0) } else { 0.0 };
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Filmic tone mapping of linear radiance (Narkowicz's ACES fit), then sRGB.
/// Exposure of the PNG previews (the EXR and the summaries hold linear values).
pub const PREVIEW_EXPOSURE: f32 = 0.6;

pub fn tonemap(v: f32, exposure: f32) -> f32 {
    let x = (v * exposure).max(0.0);
    srgb((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14))
}

/// The screen motion, as a fraction of the frame, that saturates
/// motion.png's colours: 1/128 (8 pixels at 1024 wide; a moving scene's
/// part moves about 5 a frame there), the same at every frame size.
pub const MOTION_SCALE: f32 = 128.0;

/// The colour of one motion vector (`delta`: uv now minus uv last frame, y
/// down): grey where nothing moved, red for rightward motion and green for
/// downward, each saturating at 1 / [`MOTION_SCALE`] of the frame
/// (display.wgsl's mode 6 is the same).
pub fn motion_colour(delta: [f32; 2]) -> [f32; 3] {
    let channel = |d: f32| {
        let v = 0.5 + 0.5 * d * MOTION_SCALE;
        if v.is_finite() {
            v.clamp(0.0, 1.0)
        } else {
            0.5
        }
    };
    [channel(delta[0]), channel(delta[1]), 0.5]
}

/// An RGB PNG of `width` × `height` from `rgb(texel) -> [0, 1]³` (already encoded).
pub fn write_png_rgb(path: &Path, width: u32, height: u32, rgb: impl Fn(usize) -> [f32; 3]) -> Result<(), Error> {
    let mut img = image::RgbImage::new(width, height);
    for (i, p) in img.pixels_mut().enumerate() {
        let c = rgb(i);
        *p = image::Rgb([to_u8(c[0]), to_u8(c[1]), to_u8(c[2])]);
    }
    write_atomic(path, |tmp| img.save_with_format(tmp, image::ImageFormat::Png).map_err(|e| e.to_string()))
}

/// A grey PNG from `value(texel) -> [0, 1]`.
pub fn write_png_gray(path: &Path, width: u32, height: u32, value: impl Fn(usize) -> f32) -> Result<(), Error> {
    let mut img = image::GrayImage::new(width, height);
    for (i, p) in img.pixels_mut().enumerate() {
        *p = image::Luma([to_u8(value(i))]);
    }
    write_atomic(path, |tmp| img.save_with_format(tmp, image::ImageFormat::Png).map_err(|e| e.to_string()))
}

/// A 32-bit float RGBA OpenEXR file from `rgba` (4 floats per texel).
pub fn write_exr(path: &Path, width: u32, height: u32, rgba: Vec<f32>) -> Result<(), Error> {
    let img = image::Rgba32FImage::from_raw(width, height, rgba).ok_or_else(|| Error::Output {
        path: path.to_path_buf(),
        message: "buffer size does not match the image".into(),
    })?;
    write_atomic(path, |tmp| {
        image::DynamicImage::ImageRgba32F(img)
            .save_with_format(tmp, image::ImageFormat::OpenExr)
            .map_err(|e| e.to_string())
    })
}

/// The contact sheet of a camera path: `frames` side by side, in rows of
/// three, with a 4-pixel white gutter.
pub fn write_contact_sheet(path: &Path, frames: &[crate::frame::Thumbnail]) -> Result<(), Error> {
    let Some(first) = frames.first() else {
        return Ok(());
    };
    let (tw, th, gutter) = (first.width, first.height, 4);
    let columns = frames.len().min(3) as u32;
    let rows = (frames.len() as u32).div_ceil(3);
    let (w, h) = (columns * tw + (columns + 1) * gutter, rows * th + (rows + 1) * gutter);
    let mut img = image::RgbImage::from_pixel(w, h, image::Rgb([255, 255, 255]));
    for (k, f) in frames.iter().enumerate() {
        let (ox, oy) = (gutter + (k as u32 % 3) * (tw + gutter), gutter + (k as u32 / 3) * (th + gutter));
        for y in 0..f.height.min(th) {
            for x in 0..f.width.min(tw) {
                let c = f.rgb[(y * f.width + x) as usize];
                img.put_pixel(ox + x, oy + y, image::Rgb(c.map(to_u8)));
            }
        }
    }
    write_atomic(path, |tmp| img.save_with_format(tmp, image::ImageFormat::Png).map_err(|e| e.to_string()))
}
