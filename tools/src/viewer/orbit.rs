//! The viewer's camera: an eye that orbits, zooms and pans about a target,
//! starting at (and reset to) the scene's own camera, exactly.

use glam::{Quat, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    pub eye: Vec3,
    pub target: Vec3,
    home: (Vec3, Vec3),
}

/// Closest the eye comes to the vertical through the target, radians: the
/// view's up (y) stays defined.
const POLE_MARGIN: f32 = 0.05;

impl Orbit {
    pub fn new(eye: Vec3, target: Vec3) -> Self {
        Orbit { eye, target, home: (eye, target) }
    }

    /// Whether the camera is the scene's own.
    pub fn at_home(&self) -> bool {
        (self.eye, self.target) == self.home
    }

    pub fn reset(&mut self) {
        (self.eye, self.target) = self.home;
    }

    /// Turns the eye about the target: `yaw` degrees about the vertical,
    /// `pitch` degrees up (kept off the poles).
    pub fn orbit(&mut self, yaw: f32, pitch: f32) {
        let offset = self.eye - self.target;
        let offset = Quat::from_rotation_y(-yaw.to_radians()) * offset;
        let polar = (offset.y / offset.length()).clamp(-1.0, 1.0).acos();
        let turned = (polar - pitch.to_radians()).clamp(POLE_MARGIN, std::f32::consts::PI - POLE_MARGIN);
        let right = offset.cross(Vec3::Y).normalize_or_zero();
        let offset = if right == Vec3::ZERO { offset } else { Quat::from_axis_angle(right, polar - turned) * offset };
        self.eye = self.target + offset;
    }

    /// Moves the eye towards the target by `factor` (< 1 closer, > 1 farther).
    pub fn zoom(&mut self, factor: f32) {
        let offset = self.eye - self.target;
        let length = (offset.length() * factor).max(1e-3);
        self.eye = self.target + offset.normalize_or_zero() * length;
    }

    /// Moves eye and target sideways (`right`) and up (`up`), in units of
    /// their distance.
    pub fn pan(&mut self, right: f32, up: f32) {
        let forward = self.target - self.eye;
        let distance = forward.length();
        let r = forward.cross(Vec3::Y).normalize_or_zero();
        let u = r.cross(forward).normalize_or_zero();
        let step = (r * right + u * up) * distance;
        self.eye += step;
        self.target += step;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orbit_keeps_the_distance_and_a_full_turn_comes_back() {
        let mut o = Orbit::new(Vec3::new(0.3, 0.5, 2.0), Vec3::new(0.0, 0.2, 0.0));
        let d = (o.eye - o.target).length();
        for _ in 0..36 {
            o.orbit(10.0, 0.0);
            assert!(((o.eye - o.target).length() - d).abs() < 1e-4);
        }
        assert!((o.eye - Vec3::new(0.3, 0.5, 2.0)).length() < 1e-3);
        // Pitching past the pole stops short of it.
        o.orbit(0.0, 400.0);
        assert!((o.eye - o.target).normalize().y < 1.0 - 1e-4);
        assert!(o.eye.is_finite());
        o.reset();
        assert!(o.at_home());
    }

    #[test]
    fn pan_moves_eye_and_target_together_and_zoom_keeps_the_direction() {
        let mut o = Orbit::new(Vec3::new(0.0, 0.0, 2.0), Vec3::ZERO);
        o.pan(0.5, 0.0);
        assert!((o.target - Vec3::new(1.0, 0.0, 0.0)).length() < 1e-5, "{:?}", o.target);
        assert!((o.eye - o.target - Vec3::new(0.0, 0.0, 2.0)).length() < 1e-5);
        o.zoom(0.5);
        assert!((o.eye - o.target - Vec3::new(0.0, 0.0, 1.0)).length() < 1e-5);
        assert!(!o.at_home());
    }
}
