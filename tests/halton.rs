//! Halton sampling: range, precision at the extreme indices, and the
//! periodic property the adaptive path relies on.

use ssgi::halton::{hemisphere_samples, radical_inverse, ONE_MINUS_EPSILON, PERIOD};

#[test]
fn radical_inverse_is_digit_reversal() {
    assert_eq!(radical_inverse(2, 1), 0.5);
    assert_eq!(radical_inverse(2, 3), 0.75);
    assert_eq!(radical_inverse(3, 1), 1.0 / 3.0);
    assert_eq!(radical_inverse(5, 7), 2.0 / 5.0 + 1.0 / 25.0);
}

#[test]
fn radical_inverse_stays_below_one_at_the_extremes() {
    for base in [2, 3, 5, 7] {
        for index in [u32::MAX, u32::MAX - 1, (1 << 25) - 1, 3u32.pow(16) - 1, 5u32.pow(13) - 1, 1 << 31] {
            let v = radical_inverse(base, index);
            assert!((0.0..1.0).contains(&v), "base {base} index {index}: {v}");
            assert!(v <= ONE_MINUS_EPSILON);
        }
    }
}

#[test]
fn samples_are_unit_cosine_distributed_directions() {
    let set = hemisphere_samples(50);
    for s in &set {
        let len = (s.dir[0] * s.dir[0] + s.dir[1] * s.dir[1] + s.dir[2] * s.dir[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-5, "length {len}");
        assert!(s.dir[2] > 0.0, "below the horizon: {:?}", s.dir);
        assert!((0.1..1.0).contains(&s.radius));
    }
    // Cosine weighting: E[cos θ] = 2/3 for a cosine-distributed hemisphere.
    let mean_cos: f32 = set.iter().map(|s| s.dir[2]).sum::<f32>() / set.len() as f32;
    assert!((mean_cos - 2.0 / 3.0).abs() < 0.03, "mean cos θ {mean_cos}");
}

/// Cell of a direction: 2 elevation bands of equal cosine-weighted measure
/// (sin²θ below or above 1/2) × 5 azimuth sectors, rotated by `rotation`.
fn cell(dir: [f32; 3], rotation: f32) -> usize {
    let band = usize::from(dir[0] * dir[0] + dir[1] * dir[1] >= 0.5);
    let phi = (dir[1].atan2(dir[0]) - rotation).rem_euclid(std::f32::consts::TAU);
    let sector = ((phi / std::f32::consts::TAU * 5.0) as usize).min(4);
    band * 5 + sector
}

#[test]
fn first_k_periods_put_k_points_in_every_cell() {
    for k in 1..=5u32 {
        let set = hemisphere_samples(k * PERIOD);
        let mut counts = [0u32; 10];
        for s in &set {
            counts[cell(s.dir, 0.0)] += 1;
        }
        assert_eq!(counts, [k; 10], "k = {k}");
    }
}

#[test]
fn a_rotation_about_the_normal_keeps_the_property() {
    // The per-pixel decorrelation rotates every direction by one angle;
    // counting in the rotated sectors must still give k per cell.
    for rotation in [0.3f32, 1.7, 4.0, 6.0] {
        for k in 1..=5u32 {
            let mut counts = [0u32; 10];
            for s in hemisphere_samples(k * PERIOD) {
                let (c, sn) = (rotation.cos(), rotation.sin());
                let d = [c * s.dir[0] - sn * s.dir[1], sn * s.dir[0] + c * s.dir[1], s.dir[2]];
                counts[cell(d, rotation)] += 1;
            }
            assert_eq!(counts, [k; 10], "k = {k}, rotation {rotation}");
        }
    }
}

#[test]
fn every_temporal_frames_subset_covers_the_cells_and_the_subsets_make_the_whole_set() {
    use ssgi::constants::{SAMPLE_COUNTS, TEMPORAL_PHASES};
    use ssgi::halton::phase_samples;
    for n in SAMPLE_COUNTS {
        let mut union = Vec::new();
        for frame in [0, 1, 2, 3, 4, 5, 9, u32::MAX - 1, u32::MAX] {
            let subset = phase_samples(n, frame, TEMPORAL_PHASES);
            for rotation in [0.0f32, 1.7, 6.0] {
                let mut counts = [0u32; 10];
                for s in &subset {
                    let (c, sn) = (rotation.cos(), rotation.sin());
                    let d = [c * s.dir[0] - sn * s.dir[1], sn * s.dir[0] + c * s.dir[1], s.dir[2]];
                    counts[cell(d, rotation)] += 1;
                }
                assert_eq!(counts, [n / PERIOD; 10], "{n} samples, frame {frame}, rotation {rotation}");
            }
            if frame < TEMPORAL_PHASES {
                union.extend(subset);
            }
        }
        assert_eq!(union, hemisphere_samples(n * TEMPORAL_PHASES), "{n} samples: the phases' union");
    }
}
