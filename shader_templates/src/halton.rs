//! Halton sampling of the hemisphere, shared by the shader generator (which bakes
//! the points into the WGSL as literals) and the CPU reference (which reads the
//! same points). This file is compiled into both `ssgi` and `ssgi-macros`.
//!
//! # Bases and mapping
//! Sample `k` (for k = 0, 1, …) uses Halton index `i = k + FIRST_INDEX` and
//! three radical inverses:
//! - `u = φ₂(i)` picks the elevation by a **cosine-weighted** mapping:
//!   `sin θ = √u`, `cos θ = √(1 − u)`, so each sample carries the same weight
//!   in the AO integral `1/π ∫ V cos θ dω`;
//! - `v = φ₅(i)` picks the azimuth `φ = 2π v`;
//! - `w = φ₃(i)` picks the distance along the direction, as a fraction of
//!   the radius: `t = 0.1 + 0.9 w`.
//!
//! # The periodic property
//! Bases 2 and 5 are coprime, so the residue of `i` modulo 10 fixes both first
//! digits: every 10 consecutive indices fall once into each of the 2 × 5 cells
//! (2 elevation bands of equal cosine-weighted measure × 5 azimuth sectors).
//! The first `k·10` points therefore cover the hemisphere with exactly `k`
//! points per cell, for every `k`: this is what lets a tile use 10, 20, …, 50
//! samples and still cover the whole hemisphere. A per-pixel rotation about
//! the normal maps sectors to sectors, so it keeps the property.

/// The Halton period of the hemisphere mapping (product of the two direction bases).
pub const PERIOD: u32 = 10;

/// Halton index of sample 0. Index 0 is the degenerate origin of every base,
/// and indices 1 to 4 lie exactly on cell boundaries (u = 1/2, v = j/5),
/// where any rounding of a rotation moves them across. From index 5 on, up
/// to sample 50, every point is at least 1/128 from a cell boundary.
pub const FIRST_INDEX: u32 = 5;

/// Largest `f32` below 1.0: radical inverses are clamped to it so that an
/// `f32` result never rounds up to 1.0.
pub const ONE_MINUS_EPSILON: f32 = 0.999_999_94;

/// Radical inverse of `index` in `base` (≥ 2), by integer digit reversal.
///
/// The reversed digits are accumulated as an integer and divided once in `f64`,
/// so no error accumulates; the result is in `[0, 1)` for every `u32` index.
pub fn radical_inverse(base: u32, index: u32) -> f32 {
    let value = if base == 2 {
        // Bit reversal is exact: 32 digits over 2^32.
        f64::from(index.reverse_bits()) / 4_294_967_296.0
    } else {
        let base = u64::from(base.max(2));
        let mut rest = u64::from(index);
        let mut reversed: u64 = 0;
        let mut denominator: u64 = 1;
        while rest > 0 {
            reversed = reversed * base + rest % base;
            denominator *= base;
            rest /= base;
        }
        reversed as f64 / denominator as f64
    };
    (value as f32).min(ONE_MINUS_EPSILON)
}

/// One hemisphere sample in the tangent frame (+z is the surface normal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HemisphereSample {
    /// Unit direction, cosine-distributed about +z.
    pub dir: [f32; 3],
    /// Distance along `dir` as a fraction of the radius, in [0.1, 1).
    pub radius: f32,
}

/// Sample `k` of the sequence (k = 0 is the first).
pub fn hemisphere_sample(k: u32) -> HemisphereSample {
    let i = k.wrapping_add(FIRST_INDEX);
    let u = radical_inverse(2, i);
    let v = radical_inverse(5, i);
    let w = radical_inverse(3, i);
    let sin_theta = u.sqrt();
    let cos_theta = (1.0 - u).sqrt();
    let phi = std::f32::consts::TAU * v;
    HemisphereSample { dir: [sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta], radius: 0.1 + 0.9 * w }
}

/// The first `count` samples: the set a `count`-sample variant bakes in.
pub fn hemisphere_samples(count: u32) -> Vec<HemisphereSample> {
    (0..count).map(hemisphere_sample).collect()
}

/// Subset `phase` of the `count`-sample-per-frame temporal set: samples
/// `phase·count` to `(phase + 1)·count − 1` of the sequence, `phase` taken
/// modulo `phases`. With `count` a multiple of [`PERIOD`] each subset covers
/// the 2 × 5 cells `count / 10` times, and the `phases` subsets together are
/// the first `phases·count` samples: the set a variant of that count bakes in.
pub fn phase_samples(count: u32, phase: u32, phases: u32) -> Vec<HemisphereSample> {
    let first = (phase % phases.max(1)) * count;
    (first..first + count).map(hemisphere_sample).collect()
}
