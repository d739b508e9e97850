//! Ray-traced ground truth for the screen-space passes, on the CPU, for the
//! same pixels: each primary hit is the G-buffer's surface (its depth and
//! normal, read back), so the error measures the screen-space method, not
//! a difference in primary visibility.
//!
//! Definitions, the ones the screen-space passes estimate:
//! - **AO**: visibility = 1 − E[hit(p, ω, t·R)], ω cosine-distributed about
//!   the normal, t uniform in [0.1, 1) as in the Halton set, R the radius;
//!   a ray counts as blocked when it hits any surface within t·R.
//! - **SSDO**: the environment irradiance through open directions,
//!   π·E[L_env(ω)·(1 − hit)], plus one bounce, π·E[hit·L_o(q)], where q is
//!   the first surface the ray hits within t·R and L_o(q) its direct
//!   radiance: albedo/π · light · max(n_q·l, 0), shadowed by a shadow ray
//!   (the renderer uses a shadow map).
//! - **Bent normal**: E[ω·(1 − hit)], the mean open direction of the same
//!   rays (world space; its direction is the bent normal).
//!
//! Sampling: randomised quasi-Monte Carlo. Each pixel's rays are
//! [`REPLICATES`] independently Owen-scrambled Sobol sets (sobol_burley,
//! one seed per pixel and replicate), averaged. The estimate's own noise is
//! the standard error of that average from the spread of the replicates,
//! which is unbiased because the scrambles are independent. (Splitting one
//! Sobol set into halves is not: its halves are not independent, and on
//! cornell that estimate was 4× the error measured against a 4×-ray
//! reference; `ssgi bench --estimators` measures it again.)

use crate::scenes::{Mesh, Scene};
use glam::{Vec3, Vec4};
use glam_obvhs::Vec3A;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::{Ray, RayHit};
use obvhs::triangle::Triangle;
use rayon::prelude::*;
use ssgi::{Camera, EnvironmentLight};

/// A BVH over a mesh's triangles (obvhs, compressed 8-wide).
pub struct Tracer {
    bvh: CwBvh,
    /// Triangles in BVH order.
    triangles: Vec<Triangle>,
    /// Albedo and geometric normal per triangle, in BVH order.
    albedo: Vec<Vec3>,
    normal: Vec<Vec3>,
}

fn a(v: Vec3) -> Vec3A {
    Vec3A::new(v.x, v.y, v.z)
}

impl Tracer {
    pub fn new(mesh: &Mesh) -> Tracer {
        let p = |i: u32| Vec3::from(mesh.positions[i as usize]);
        let tris: Vec<Triangle> =
            mesh.indices.chunks_exact(3).map(|t| Triangle { v0: a(p(t[0])), v1: a(p(t[1])), v2: a(p(t[2])) }).collect();
        let bvh = obvhs::cwbvh::builder::build_cwbvh_from_tris(
            &tris,
            obvhs::BvhBuildParams::medium_build(),
            &mut std::time::Duration::default(),
        );
        let order: Vec<usize> = bvh.primitive_indices.iter().map(|&i| i as usize).collect();
        let triangles = order.iter().map(|&i| tris[i]).collect();
        let albedo = order.iter().map(|&i| Vec3::from(mesh.albedo[mesh.indices[3 * i] as usize])).collect();
        let normal = order
            .iter()
            .map(|&i| {
                let t = &mesh.indices[3 * i..3 * i + 3];
                (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])).normalize_or_zero()
            })
            .collect();
        Tracer { bvh, triangles, albedo, normal }
    }

    /// The first hit within `tmax`: distance and triangle (BVH order).
    pub fn closest(&self, origin: Vec3, dir: Vec3, tmax: f32) -> Option<(f32, usize)> {
        let ray = Ray::new(a(origin), a(dir), 0.0, tmax);
        let mut hit = RayHit::none();
        if self.bvh.ray_traverse(ray, &mut hit, |r, id| self.triangles[id].intersect(r)) {
            Some((hit.t, hit.primitive_id as usize))
        } else {
            None
        }
    }

    /// Whether anything lies within `tmax` along the ray.
    pub fn occluded(&self, origin: Vec3, dir: Vec3, tmax: f32) -> bool {
        let ray = Ray::new(a(origin), a(dir), 0.0, tmax);
        !self.bvh.ray_traverse_miss(ray, |r, id| self.triangles[id].intersect(r))
    }
}

/// Per-pixel ground truth; NaN on background pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundTruth {
    pub width: u32,
    pub height: u32,
    /// AO visibility in [0, 1].
    pub ao: Vec<f32>,
    /// SSDO ambient irradiance (environment through open directions + bounce), rgb.
    pub ambient: Vec<[f32; 3]>,
    /// The mean open direction, world space (see the module's doc).
    pub bent: Vec<[f32; 3]>,
    /// Estimated RMSE of `ao` from its own sampling (the replicates' spread).
    pub ao_noise: f32,
    /// Estimated RMSE of the normalised ambient luminance from sampling.
    pub ambient_noise: f32,
    /// Estimated RMS angular error of the bent normal's direction from
    /// sampling, degrees (the replicates' spread, across the mean vector).
    pub bent_noise: f32,
}

/// What the ground truth depends on (all of it goes into the cache key).
pub struct Setup<'a> {
    pub scene: &'a Scene,
    pub camera: Camera,
    pub width: u32,
    pub height: u32,
    /// Hardware depth per pixel (the G-buffer read back).
    pub depth: &'a [f32],
    /// World normals per pixel, rgba.
    pub normals: &'a [f32],
    pub radius: f32,
    pub environment: EnvironmentLight,
    pub samples: u32,
    /// Which independent set of rays (0: the bench's truth; another seed
    /// gives a truth whose noise is independent of it).
    pub seed: u32,
    /// Traces one pixel in `stride` × `stride` (the centre one of each
    /// block; the others are NaN, as the background): 1 traces every pixel.
    pub stride: u32,
}

fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// Closed form of the unoccluded environment irradiance (common.wgsl).
pub fn environment_irradiance(env: &EnvironmentLight, n: Vec3) -> Vec3 {
    let (sky, ground) = (Vec3::from(env.sky), Vec3::from(env.ground));
    let up = Vec3::from(env.up).normalize_or(Vec3::Y);
    std::f32::consts::PI * 0.5 * (sky + ground) + 2.094_395_1 * 0.5 * (sky - ground) * n.dot(up)
}

fn environment_radiance(env: &EnvironmentLight, w: Vec3) -> Vec3 {
    let up = Vec3::from(env.up).normalize_or(Vec3::Y);
    Vec3::from(env.ground).lerp(Vec3::from(env.sky), (0.5 + 0.5 * w.dot(up)).clamp(0.0, 1.0))
}

/// Independent scrambles a pixel's rays are split into (see the module's
/// doc): the noise estimate's degrees of freedom.
pub const REPLICATES: u32 = 4;

/// One pixel's estimate, and the variance of each estimate from its
/// replicates (for the noise estimates).
struct PixelTruth {
    ao: f32,
    ambient: [f32; 3],
    bent: [f32; 3],
    ao_variance: f32,
    ambient_variance: f32,
    /// Of the bent normal's direction, radians².
    bent_variance: f32,
}

impl PixelTruth {
    const NONE: PixelTruth = PixelTruth {
        ao: f32::NAN,
        ambient: [f32::NAN; 3],
        bent: [f32::NAN; 3],
        ao_variance: 0.0,
        ambient_variance: 0.0,
        bent_variance: 0.0,
    };
}

/// Traces the ground truth, reporting progress as rows complete.
pub fn trace(setup: &Setup, tracer: &Tracer, progress: &(dyn Fn(u32) + Sync)) -> GroundTruth {
    let (w, h) = (setup.width as usize, setup.height as usize);
    let inv = (setup.camera.proj * setup.camera.view).inverse();
    let far = setup.camera.far_depth();
    let scene = setup.scene;
    let (lo, hi) = scene.mesh.bounds();
    let eps = 1e-4 * (hi - lo).length().max(setup.radius);
    let light = scene.light_dir.normalize();
    // Rays per replicate; the total is rounded up to a multiple of REPLICATES.
    let per_replicate = setup.samples.div_ceil(REPLICATES).max(1);
    let n_samples = per_replicate * REPLICATES;
    let rows: Vec<Vec<PixelTruth>> = (0..h)
        .into_par_iter()
        .map(|y| {
            let row = (0..w)
                .map(|x| {
                    let i = y * w + x;
                    let d = setup.depth[i];
                    let (sx, sy) = (x as u32 % setup.stride, y as u32 % setup.stride);
                    if d == far || !d.is_finite() || sx != setup.stride / 2 || sy != setup.stride / 2 {
                        return PixelTruth::NONE;
                    }
                    let ndc = Vec4::new(
                        (x as f32 + 0.5) / w as f32 * 2.0 - 1.0,
                        1.0 - (y as f32 + 0.5) / h as f32 * 2.0,
                        d,
                        1.0,
                    );
                    let p4 = inv * ndc;
                    let p = p4.truncate() / p4.w;
                    let n = Vec3::new(setup.normals[4 * i], setup.normals[4 * i + 1], setup.normals[4 * i + 2])
                        .normalize_or(Vec3::Y);
                    let (t, b) = n.any_orthonormal_pair();
                    let origin = p + n * eps;
                    // Sums per replicate.
                    let mut blocked = [0.0f32; REPLICATES as usize];
                    let mut ambient = [Vec3::ZERO; REPLICATES as usize];
                    let mut bent = [Vec3::ZERO; REPLICATES as usize];
                    for s in 0..n_samples {
                        let (replicate, index) = (s / per_replicate, s % per_replicate);
                        let seed = hash(hash(i as u32 ^ hash(setup.seed)) ^ replicate);
                        let [u, v, r, _] = sobol_burley::sample_4d(index, 0, seed);
                        let (sin_t, cos_t) = (u.sqrt(), (1.0 - u).sqrt());
                        let phi = std::f32::consts::TAU * v;
                        let dir = t * (sin_t * phi.cos()) + b * (sin_t * phi.sin()) + n * cos_t;
                        let tmax = (0.1 + 0.9 * r) * setup.radius;
                        let r_index = replicate as usize;
                        match tracer.closest(origin, dir, tmax) {
                            None => {
                                ambient[r_index] += environment_radiance(&setup.environment, dir);
                                bent[r_index] += dir;
                            }
                            Some((dist, tri)) => {
                                blocked[r_index] += 1.0;
                                let q = origin + dir * dist;
                                let nq = tracer.normal[tri];
                                let nq = if nq.dot(dir) > 0.0 { -nq } else { nq };
                                let cos_l = nq.dot(light);
                                if cos_l > 0.0 && !tracer.occluded(q + nq * eps, light, f32::MAX) {
                                    let radiance =
                                        tracer.albedo[tri] * std::f32::consts::FRAC_1_PI * scene.light_color * cos_l;
                                    ambient[r_index] += radiance;
                                }
                            }
                        }
                    }
                    let pi = std::f32::consts::PI;
                    let norm = luminance(environment_irradiance(&setup.environment, n)).max(1e-6);
                    let ao_r = blocked.map(|b| 1.0 - b / per_replicate as f32);
                    let amb_r = ambient.map(|a| a * (pi / per_replicate as f32));
                    let ao = ao_r.iter().sum::<f32>() / REPLICATES as f32;
                    let amb = amb_r.iter().sum::<Vec3>() / REPLICATES as f32;
                    let bent_r = bent.map(|b| b / per_replicate as f32);
                    let bent = bent_r.iter().sum::<Vec3>() / REPLICATES as f32;
                    // The direction's variance: the replicates' spread across
                    // the mean vector, over its length (small angles).
                    let bent_variance = match bent.try_normalize() {
                        Some(axis) => {
                            let across = bent_r.map(|b| b - axis * b.dot(axis));
                            let spread = [0, 1, 2].map(|c| variance_of_mean(&across.map(|v| v[c]))).iter().sum::<f32>();
                            spread / bent.length_squared()
                        }
                        None => 0.0,
                    };
                    PixelTruth {
                        ao,
                        ambient: amb.to_array(),
                        bent: bent.to_array(),
                        ao_variance: variance_of_mean(&ao_r),
                        ambient_variance: variance_of_mean(&amb_r.map(|a| luminance(a) / norm)),
                        bent_variance,
                    }
                })
                .collect();
            progress(1);
            row
        })
        .collect();
    let flat: Vec<_> = rows.into_iter().flatten().collect();
    let covered = flat.iter().filter(|v| !v.ao.is_nan()).count().max(1) as f64;
    // RMSE of the estimate from its own sampling: the root of the mean
    // variance over the covered pixels.
    let noise = |f: fn(&PixelTruth) -> f32| {
        (flat.iter().filter(|v| !v.ao.is_nan()).map(|v| f64::from(f(v))).sum::<f64>() / covered).sqrt() as f32
    };
    GroundTruth {
        width: setup.width,
        height: setup.height,
        ao_noise: noise(|v| v.ao_variance),
        ambient_noise: noise(|v| v.ambient_variance),
        bent_noise: noise(|v| v.bent_variance).to_degrees(),
        ao: flat.iter().map(|v| v.ao).collect(),
        ambient: flat.iter().map(|v| v.ambient).collect(),
        bent: flat.iter().map(|v| v.bent).collect(),
    }
}

/// The variance of the mean of independent replicates, from their spread.
fn variance_of_mean(replicates: &[f32]) -> f32 {
    let k = replicates.len() as f32;
    let mean = replicates.iter().sum::<f32>() / k;
    replicates.iter().map(|r| (r - mean) * (r - mean)).sum::<f32>() / (k * (k - 1.0))
}

/// f32s before the per-pixel values in the cache: width, height, three noises.
const HEADER: usize = 5;

/// Integer hash (the PCG output permutation, as common.wgsl's `hash_u32`).
fn hash(v: u32) -> u32 {
    let state = v.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// A cache key over everything the ground truth depends on.
pub fn cache_key(setup: &Setup) -> String {
    use std::hash::{Hash, Hasher};
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    let bits =
        |v: &[f32], h: &mut std::collections::hash_map::DefaultHasher| v.iter().for_each(|f| f.to_bits().hash(h));
    "ssgi-ground-truth-v3-bent".hash(&mut hasher);
    setup.scene.name.hash(&mut hasher);
    let m = &setup.scene.mesh;
    bits(&m.positions.iter().flatten().copied().collect::<Vec<_>>(), &mut hasher);
    m.indices.hash(&mut hasher);
    bits(&m.albedo.iter().flatten().copied().collect::<Vec<_>>(), &mut hasher);
    bits(&setup.camera.view.to_cols_array(), &mut hasher);
    bits(&setup.camera.proj.to_cols_array(), &mut hasher);
    (setup.width, setup.height, setup.samples, setup.seed).hash(&mut hasher);
    if setup.stride != 1 {
        setup.stride.hash(&mut hasher);
    }
    bits(setup.depth, &mut hasher);
    bits(setup.normals, &mut hasher);
    bits(&[setup.radius], &mut hasher);
    bits(&[setup.environment.sky, setup.environment.ground, setup.environment.up].concat(), &mut hasher);
    bits(&setup.scene.light_dir.to_array(), &mut hasher);
    bits(&setup.scene.light_color.to_array(), &mut hasher);
    format!("{}-{}x{}-{}spp-{:016x}", setup.scene.name, setup.width, setup.height, setup.samples, hasher.finish())
}

impl GroundTruth {
    /// Little-endian f32s: width, height, the three noises, then ao, ambient and bent.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut v: Vec<f32> =
            vec![self.width as f32, self.height as f32, self.ao_noise, self.ambient_noise, self.bent_noise];
        v.extend(&self.ao);
        v.extend(self.ambient.iter().flatten());
        v.extend(self.bent.iter().flatten());
        bytemuck::cast_slice(&v).to_vec()
    }

    /// Bytes of a `width` × `height` truth in the cache.
    pub fn cache_bytes(width: u32, height: u32) -> u64 {
        4 * (HEADER as u64 + 7 * u64::from(width) * u64::from(height))
    }

    pub fn from_bytes(bytes: &[u8]) -> Option<GroundTruth> {
        if !bytes.len().is_multiple_of(4) || bytes.len() < 4 * HEADER {
            return None;
        }
        let v: Vec<f32> = bytes.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
        let (w, h) = (v[0] as u32, v[1] as u32);
        let n = (w * h) as usize;
        if v.len() != HEADER + 7 * n {
            return None;
        }
        let triples = |v: &[f32]| v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        Some(GroundTruth {
            width: w,
            height: h,
            ao_noise: v[2],
            ambient_noise: v[3],
            bent_noise: v[4],
            ao: v[HEADER..HEADER + n].to_vec(),
            ambient: triples(&v[HEADER + n..HEADER + 4 * n]),
            bent: triples(&v[HEADER + 4 * n..]),
        })
    }
}
