//! How a frame of a camera path is judged beside its error to the converged
//! result: which of its pixels show a point that the previous frame showed
//! (for flicker) and which show one it did not (disoccluded), found on the
//! CPU from the two frames' full-resolution depth and cameras, the same for
//! every configuration.

use glam::{Vec2, Vec4};
use ssgi::Camera;

/// A pixel whose view distance is within this fraction of its reprojected
/// point's in the previous frame shows the same point there (for flicker).
const SAME_POINT: f32 = 0.02;
/// ... and one beyond this fraction (the accumulation's default depth
/// tolerance), or off the previous frame, was disoccluded.
const DISOCCLUDED: f32 = 0.1;

/// One frame's full-resolution hardware depth and its camera, and where
/// the scene moves its renderer's motion vectors (rgba per pixel: uv now
/// minus uv then, the view distance then).
pub(super) struct Seen {
    pub depth: Vec<f32>,
    pub camera: Camera,
    pub motion: Option<Vec<f32>>,
}

impl Seen {
    pub fn covered(&self) -> Vec<bool> {
        let far = self.camera.far_depth();
        self.depth.iter().map(|&d| d != far && d.is_finite()).collect()
    }
}

/// Where each pixel of `now` was in `then`: per covered pixel, the previous
/// frame's pixel nearest its reprojected point (through the cameras, or by
/// the motion vectors) and the relative difference of the view distance seen
/// there from the point's; `None` where the point was off screen, behind the
/// camera, or the previous pixel showed background.
fn reproject(now: &Seen, then: &Seen, (w, h): (u32, u32)) -> Vec<Option<(usize, f32)>> {
    let inverse = (now.camera.proj * now.camera.view).inverse();
    let previous = then.camera.proj * then.camera.view;
    let (lx, ly) = then.camera.depth_linearization();
    let far = then.camera.far_depth();
    let size = Vec2::new(w as f32, h as f32);
    (0..now.depth.len())
        .map(|i| {
            let d = now.depth[i];
            if d == now.camera.far_depth() || !d.is_finite() {
                return None;
            }
            let uv = (Vec2::new((i as u32 % w) as f32, (i as u32 / w) as f32) + 0.5) / size;
            let (then_uv, expected) = match &now.motion {
                Some(m) => (uv - Vec2::new(m[4 * i], m[4 * i + 1]), m[4 * i + 2]),
                None => {
                    let p = inverse * Vec4::new(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, d, 1.0);
                    let clip = previous * (p.truncate() / p.w).extend(1.0);
                    (Vec2::new(0.5 + 0.5 * clip.x / clip.w, 0.5 - 0.5 * clip.y / clip.w), clip.w)
                }
            };
            let texel = then_uv * size;
            if !(expected > 0.0 && texel.cmpge(Vec2::ZERO).all() && texel.cmplt(size).all()) {
                return None;
            }
            let j = (texel.y as u32 * w + texel.x as u32) as usize;
            let seen = then.depth[j];
            if seen == far || !seen.is_finite() {
                return None;
            }
            let distance = 1.0 / (lx * seen + ly);
            Some((j, (distance - expected).abs() / expected))
        })
        .collect()
}

/// The pixels of one frame against the previous one.
pub(super) struct Correspondence {
    /// Per pixel: the previous frame's pixel that showed its point.
    same: Vec<Option<usize>>,
    /// Per pixel: shows geometry the previous frame did not show there.
    pub disoccluded: Vec<bool>,
}

impl Correspondence {
    pub fn new(now: &Seen, then: &Seen, size: (u32, u32)) -> Self {
        let covered = now.covered();
        let matches = reproject(now, then, size);
        Correspondence {
            same: matches.iter().map(|m| m.filter(|&(_, e)| e < SAME_POINT).map(|(j, _)| j)).collect(),
            disoccluded: matches
                .iter()
                .zip(&covered)
                .map(|(m, &c)| c && !m.is_some_and(|(_, e)| e <= DISOCCLUDED))
                .collect(),
        }
    }

    /// Flicker: the RMS over the pixels that show the previous frame's point
    /// of the change of the error there, (value now − value then) −
    /// (reference now − reference then): the output's change less the
    /// converged result's own. NaN where no pixel corresponds (or an output is NaN).
    pub fn flicker(&self, value: (&[f32], &[f32]), reference: (&[f32], &[f32])) -> f32 {
        let pairs = self.same.iter().enumerate().filter_map(|(i, j)| Some((i, (*j)?)));
        let judged = pairs.filter(|&(i, j)| !(reference.0[i].is_nan() || reference.1[j].is_nan()));
        super::root_mean_square(
            judged.map(|(i, j)| f64::from(value.0[i] - value.1[j]) - f64::from(reference.0[i] - reference.1[j])),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat4, Vec3};

    const W: u32 = 32;
    const H: u32 = 24;
    const FOV_Y: f32 = 0.8;

    /// A camera at `eye` looking down −z at a wall at z = −5 that fills the view.
    fn wall(eye: Vec3) -> Seen {
        let proj = Mat4::perspective_rh(FOV_Y, W as f32 / H as f32, 0.1, 100.0);
        let camera = Camera { view: Mat4::look_at_rh(eye, eye - Vec3::Z, Vec3::Y), proj };
        let clip = proj * glam::Vec4::new(0.0, 0.0, -5.0 - eye.z, 1.0);
        Seen { depth: vec![clip.z / clip.w; (W * H) as usize], camera, motion: None }
    }

    #[test]
    fn a_still_camera_sees_every_point_where_it_was() {
        let (now, then) = (wall(Vec3::ZERO), wall(Vec3::ZERO));
        let c = Correspondence::new(&now, &then, (W, H));
        assert!(c.same.iter().enumerate().all(|(i, j)| *j == Some(i)));
        assert!(c.disoccluded.iter().all(|&d| !d));
        // A constant error that grows by 0.1 flickers by 0.1; the reference's
        // own change is taken out.
        let n = (W * H) as usize;
        let reference: (Vec<f32>, Vec<f32>) = ((0..n).map(|i| i as f32 * 1e-3).collect(), vec![0.5; n]);
        let value: (Vec<f32>, Vec<f32>) =
            (reference.0.iter().map(|r| r + 0.3).collect(), reference.1.iter().map(|r| r + 0.2).collect());
        let f = c.flicker((&value.0, &value.1), (&reference.0, &reference.1));
        assert!((f - 0.1).abs() < 1e-5, "flicker {f}");
    }

    #[test]
    fn a_sideways_step_of_one_pixel_shifts_the_points_and_uncovers_a_column() {
        // At 5 units, one pixel spans the view's width over W.
        let pixel = 2.0 * 5.0 * (FOV_Y / 2.0).tan() * (W as f32 / H as f32) / W as f32;
        let (then, now) = (wall(Vec3::ZERO), wall(Vec3::new(pixel, 0.0, 0.0)));
        let c = Correspondence::new(&now, &then, (W, H));
        for y in 0..H {
            for x in 0..W {
                let i = (y * W + x) as usize;
                // The camera moved right: what pixel x shows now, pixel x + 1 showed then.
                let expected = (x + 1 < W).then(|| i + 1);
                assert_eq!(c.same[i], expected, "pixel ({x}, {y})");
                assert_eq!(c.disoccluded[i], x + 1 == W, "pixel ({x}, {y})");
            }
        }
    }
}
