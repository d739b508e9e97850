//! The limit: the adapter's texture fetch rate (a microbenchmark of
//! shader_templates/fetch_rate.wgsl), and each pass's time against the time
//! its fetches alone would take at that rate (its fetch bound).

use crate::timing::{median, time_submission};
use crate::Error;
use ssgi::constants::FETCH_RATE_FETCHES;
use ssgi::passes::{bind_group, compute_pipeline, Resource};
use ssgi::variant_key::{Axis, Key};
use ssgi::{Config, Gpu, Method, Registry};

/// Where a pass's reads land.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Pattern {
    /// A small neighbourhood of the pixel (filter, upsampling, composite).
    Coherent,
    /// Spread over tens of pixels (the occlusion samples).
    Scattered,
}

/// The texel sizes the passes read: 32 bits (R32Float depth and SSAO signal,
/// Rgba8Unorm albedo) and 64 bits (Rgba16Float normals, SSDO signals, light).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Texel {
    Bits32,
    Bits64,
}

/// One measured fetch rate.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct FetchRate {
    pub pattern: Pattern,
    pub texel: Texel,
    /// Point-sampled fetches per millisecond (`textureSampleLevel`); NaN
    /// (null in JSON) when the fetch kernel was not measurably slower than
    /// its twin without fetches.
    #[serde(with = "nan_as_null")]
    pub per_ms: f64,
    /// Median ms of the kernel with its fetches, and of its twin without them.
    pub fetch_ms: f64,
    pub alu_ms: f64,
}

/// Measures the four rates on `width` × `height` textures: median of
/// `frames` runs after `warmup`, the fetch and address-only kernels interleaved.
pub fn measure(
    gpu: &Gpu,
    registry: &Registry,
    (width, height): (u32, u32),
    warmup: usize,
    frames: usize,
) -> Result<Vec<FetchRate>, Error> {
    let device = &gpu.device;
    let texture = |format, usage| ssgi::gpu::texture_2d(device, "fetch rate", (width, height), format, usage);
    let sum = texture(wgpu::TextureFormat::R32Float, wgpu::TextureUsages::STORAGE_BINDING);
    let sum_view = sum.create_view(&Default::default());
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("fetch rate"),
        address_mode_u: wgpu::AddressMode::ClampToEdge,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        ..Default::default()
    });
    let texels = u64::from(width) * u64::from(height);
    let mut rates = Vec::new();
    for (texel, format, bytes) in
        [(Texel::Bits32, wgpu::TextureFormat::R32Float, 4u32), (Texel::Bits64, wgpu::TextureFormat::Rgba16Float, 8)]
    {
        let source = texture(format, wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST);
        // Any finite contents: a ramp of small values (0x3c00 is 1.0 in f16).
        let data: Vec<u8> = (0..texels * u64::from(bytes))
            .map(|i| if bytes == 4 { [0u8, 0, 0x80, 0x3f][(i % 4) as usize] } else { [0u8, 0x3c][(i % 2) as usize] })
            .collect();
        gpu.queue.write_texture(
            source.as_image_copy(),
            &data,
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(width * bytes), rows_per_image: None },
            source.size(),
        );
        let source_view = source.create_view(&Default::default());
        for pattern in [Pattern::Coherent, Pattern::Scattered] {
            let scattered = pattern == Pattern::Scattered;
            let kernels = [true, false].map(|fetch| -> Result<_, Error> {
                let variant = registry.get(Key::FetchRate { scattered, fetch })?;
                let (pipeline, layout) = compute_pipeline(device, variant);
                let group = bind_group(device, &layout, &[variant], |name| match name {
                    "source" => Some(Resource::View(&source_view)),
                    "point_sampler" => Some(Resource::Sampler(&sampler)),
                    "sum_out" => Some(Resource::View(&sum_view)),
                    _ => None,
                })?;
                Ok((pipeline, group, variant.workgroup_size))
            });
            let [fetch, alu] = kernels;
            let (fetch, alu) = (fetch?, alu?);
            let run = |(pipeline, group, size): &(wgpu::ComputePipeline, wgpu::BindGroup, [u32; 3])| {
                time_submission(gpu, |encoder| {
                    let mut pass = encoder.begin_compute_pass(&Default::default());
                    pass.set_pipeline(pipeline);
                    pass.set_bind_group(0, group, &[]);
                    pass.dispatch_workgroups(width.div_ceil(size[0]), height.div_ceil(size[1]), 1);
                    Ok(())
                })
            };
            for _ in 0..warmup {
                run(&fetch)?;
                run(&alu)?;
            }
            let (mut with, mut without) = (Vec::new(), Vec::new());
            for _ in 0..frames {
                with.push(run(&fetch)?);
                without.push(run(&alu)?);
            }
            let (fetch_ms, alu_ms) = (median(&with), median(&without));
            let fetches = (texels * u64::from(FETCH_RATE_FETCHES)) as f64;
            // A difference within the noise leaves the rate unknown (NaN), not infinite.
            let per_ms = if fetch_ms > alu_ms { fetches / (fetch_ms - alu_ms) } else { f64::NAN };
            rates.push(FetchRate { pattern, texel, per_ms, fetch_ms, alu_ms });
        }
    }
    Ok(rates)
}

fn rate(rates: &[FetchRate], pattern: Pattern, texel: Texel) -> f64 {
    rates.iter().find(|r| r.pattern == pattern && r.texel == texel).map_or(f64::NAN, |r| r.per_ms)
}

/// Fetches per pixel of a pass, by access pattern and texel size.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Fetches {
    coherent32: f64,
    coherent64: f64,
    scattered32: f64,
}

impl std::ops::Add for Fetches {
    type Output = Fetches;
    fn add(self, b: Fetches) -> Fetches {
        Fetches {
            coherent32: self.coherent32 + b.coherent32,
            coherent64: self.coherent64 + b.coherent64,
            scattered32: self.scattered32 + b.scattered32,
        }
    }
}

impl std::ops::Mul<f64> for Fetches {
    type Output = Fetches;
    fn mul(self, k: f64) -> Fetches {
        Fetches { coherent32: self.coherent32 * k, coherent64: self.coherent64 * k, scattered32: self.scattered32 * k }
    }
}

/// One pass's time against its fetch bound.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct PassBound {
    pub pass: String,
    pub ms: f64,
    /// Fetches of the whole pass, in millions.
    pub mfetches: f64,
    /// The time those fetches take at the measured rates; NaN (null in
    /// JSON) when a rate it needs is unknown.
    #[serde(with = "nan_as_null")]
    pub bound_ms: f64,
}

/// An `f64` that may be NaN (unknown): JSON has no NaN, so it travels as
/// null, and null reads back as NaN.
mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_nan() {
            s.serialize_none()
        } else {
            s.serialize_some(v)
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

/// Each pass of a uniform-sampling configuration against its fetch bound,
/// from the fetches its template performs per pixel. Covered pixels (a
/// fraction `covered` of the frame) do the whole pass; background pixels
/// stop after reading their depth. Conditional reads (SSDO's occluder normal
/// and light, neighbours skipped as background) are not counted, so the
/// bound is a lower one. Passes without a model (the adaptive path's) are
/// left out.
pub fn bounds(
    config: &Config,
    full: (u32, u32),
    compute: (u32, u32),
    covered: f64,
    passes: &[(Key, String, f64)],
    rates: &[FetchRate],
) -> Vec<PassBound> {
    // SSDO's signal is two textures, or one when summed for the lighting alone.
    let ssdo = config.method == Method::Ssdo && !config.ssdo_summed();
    let pixels = |(w, h): (u32, u32)| f64::from(w) * f64::from(h);
    // The method's signal: SSAO one r32float; SSDO one or two rgba16float.
    let signal = |n: f64| match (config.method, ssdo) {
        (_, true) => Fetches { coherent64: 2.0 * n, ..Default::default() },
        (Method::Ssdo, false) => Fetches { coherent64: n, ..Default::default() },
        _ => Fetches { coherent32: n, ..Default::default() },
    };
    let depth = Fetches { coherent32: 1.0, ..Default::default() };
    let normal = Fetches { coherent64: 1.0, ..Default::default() };
    // Depth always; the rest on covered pixels.
    let pass = |rest: Fetches| depth + rest * covered;
    let neighbour = depth + normal + signal(1.0);
    let samples = match config.samples {
        ssgi::Samples::Uniform(n) => f64::from(n),
        ssgi::Samples::Adaptive(_) => f64::NAN,
    };
    let k = f64::from(config.filter_kernel);
    // Albedo (rgba8: 32 bits) and direct light, read by the lighting.
    let albedo_and_light = Fetches { coherent32: 1.0, coherent64: 1.0, ..Default::default() };
    let model = |key: Key| -> Option<(Fetches, (u32, u32))> {
        Some(match key {
            Key::Downsample { .. } => {
                let s = f64::from(config.scale);
                (depth * (s * s) + normal, compute)
            }
            Key::Occlusion { estimator, steps, .. } if samples.is_finite() => {
                let depths = estimator.pixel_depth_fetches(samples as u32, steps);
                (pass(normal + Fetches { scattered32: f64::from(depths), ..Default::default() }), compute)
            }
            Key::Filter { axis, guides, .. } => {
                let taps = if axis == Axis::Both { k * k } else { k };
                // With the packed guides (rgba32float, 128 bits) the pixel and
                // each neighbour read one guide in place of depth and normal.
                let guide = Fetches { coherent64: 2.0, ..Default::default() };
                let fetches = if guides {
                    guide + (guide + signal(1.0)) * (taps * covered)
                } else {
                    pass(normal + neighbour * taps)
                };
                (signal(1.0) + fetches, compute)
            }
            // Per pixel (jbu.wgsl): its depth, then on covered pixels its
            // normal and KERNEL² neighbours; the resolve also reads the
            // pixel's albedo and direct light.
            Key::Upsample { .. } | Key::Resolve { .. } => {
                let u = f64::from(config.upsample_kernel);
                let own = if matches!(key, Key::Resolve { .. }) { normal + albedo_and_light } else { normal };
                (pass(own + neighbour * (u * u)), full)
            }
            // Normal, albedo, direct light, the method's outputs.
            Key::Composite { .. } => (pass(normal + albedo_and_light + signal(1.0)), full),
            _ => return None,
        })
    };
    passes
        .iter()
        .filter_map(|(key, name, ms)| {
            let (f, extent) = model(*key)?;
            let n = pixels(extent);
            let bound_ms = n
                * (f.coherent32 / rate(rates, Pattern::Coherent, Texel::Bits32)
                    + f.coherent64 / rate(rates, Pattern::Coherent, Texel::Bits64)
                    + f.scattered32 / rate(rates, Pattern::Scattered, Texel::Bits32));
            let mfetches = n * (f.coherent32 + f.coherent64 + f.scattered32) / 1e6;
            Some(PassBound { pass: name.clone(), ms: *ms, mfetches, bound_ms })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unknown_rate_survives_a_round_trip_through_json() {
        let rate = FetchRate {
            pattern: Pattern::Coherent,
            texel: Texel::Bits32,
            per_ms: f64::NAN,
            fetch_ms: 0.9,
            alu_ms: 1.1,
        };
        let json = serde_json::to_string(&rate).unwrap_or_else(|e| panic!("{e}"));
        assert!(json.contains("\"per_ms\":null"), "{json}");
        let back: FetchRate = serde_json::from_str(&json).unwrap_or_else(|e| panic!("{e}"));
        assert!(back.per_ms.is_nan() && back.fetch_ms == 0.9);
        let known: FetchRate = serde_json::from_str(&json.replace("null", "2.5")).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(known.per_ms, 2.5);
    }
}
