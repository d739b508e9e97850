//! Per-pass timing. On a CPU adapter (lavapipe), compute timestamps are wrong
//! for passes that write only buffers, so each pass runs as one submission
//! timed by the wall clock (overhead 0.03 to 0.1 ms). Other adapters with
//! timestamp queries are timed by timestamps between the passes of one
//! submission.

use crate::Error;
use ssgi::{Gpu, Inputs, Pipeline};
use std::time::Instant;

/// Per-pass times in milliseconds.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PassTimes {
    /// Pass names, in order.
    pub passes: Vec<String>,
    /// The first run of each pass: it includes the driver's pipeline compile
    /// (lavapipe compiles at the first dispatch).
    pub first_ms: Vec<f64>,
    /// Median over `frames` runs after warm-up.
    pub median_ms: Vec<f64>,
    pub frames: usize,
    /// "wall" or "timestamp".
    pub clock: &'static str,
}

/// The table `ssgi render --timings` prints: each pass's median and first
/// run, then the GI's total (the passes but the scene's G-buffer).
impl std::fmt::Display for PassTimes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "{:<12} {:>12} {:>14}", "pass", "median ms", "first run ms")?;
        for ((p, m), first) in self.passes.iter().zip(&self.median_ms).zip(&self.first_ms) {
            writeln!(f, "{p:<12} {m:>12.2} {first:>14.2}")?;
        }
        writeln!(
            f,
            "{:<12} {:>12.2}   (GI passes; median of {} frames, {} clock)",
            "total GI",
            self.total_ms(&["gbuffer"]),
            self.frames,
            self.clock
        )
    }
}

impl PassTimes {
    /// Sum of the medians of the passes whose name is not in `exclude`.
    pub fn total_ms(&self, exclude: &[&str]) -> f64 {
        self.passes.iter().zip(&self.median_ms).filter(|(p, _)| !exclude.contains(&p.as_str())).map(|(_, t)| t).sum()
    }
}

/// The median of the finite values of `values` (the mean of the middle two
/// on an even count); NaN when none is finite. The one median of the tools.
pub fn median(values: &[f64]) -> f64 {
    let mut sorted: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    sorted.sort_by(f64::total_cmp);
    quantile(&sorted, 0.5)
}

/// The `q` quantile (0 to 1) of ascending `sorted`, interpolated between
/// neighbours; NaN when empty.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let x = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (x.floor() as usize, x.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (x - lo as f64)
}

/// Times `encode` (a unit of GPU work) as one submission, in milliseconds.
pub fn time_submission(
    gpu: &Gpu,
    encode: impl FnOnce(&mut wgpu::CommandEncoder) -> Result<(), ssgi::Error>,
) -> Result<f64, Error> {
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encode(&mut encoder)?;
    let command = encoder.finish();
    let start = Instant::now();
    gpu.queue.submit([command]);
    gpu.finish()?;
    Ok(start.elapsed().as_secs_f64() * 1e3)
}

/// Times the scene's raster work (`raster`, if any) and each of `pipeline`'s
/// passes: one cold run, `warmup` runs, then the median of `frames`.
pub fn time_passes(
    gpu: &Gpu,
    pipeline: &Pipeline,
    inputs: &Inputs,
    mut raster: Option<&mut dyn FnMut(&mut wgpu::CommandEncoder)>,
    warmup: usize,
    frames: usize,
) -> Result<PassTimes, Error> {
    let names = pipeline.pass_names();
    let count = names.len() + usize::from(raster.is_some());
    let mut samples: Vec<Vec<f64>> = vec![Vec::new(); count];
    let mut first = vec![0.0; count];
    for run in 0..1 + warmup + frames {
        let times = time_frame(gpu, pipeline, inputs, &mut raster)?;
        if run == 0 {
            first = times;
        } else if run > warmup {
            for (s, t) in samples.iter_mut().zip(times) {
                s.push(t);
            }
        }
    }
    let mut passes: Vec<String> = Vec::new();
    if raster.is_some() {
        passes.push("gbuffer".into());
    }
    passes.extend(names.iter().map(|n| n.to_string()));
    Ok(PassTimes {
        passes,
        first_ms: first,
        median_ms: samples.iter().map(|s| median(s)).collect(),
        frames,
        clock: clock(gpu),
    })
}

/// Prepares and renders one frame: the raster work (if any), then each of
/// `pipeline`'s passes; returns their times in ms, in that order.
pub fn time_frame(
    gpu: &Gpu,
    pipeline: &Pipeline,
    inputs: &Inputs,
    raster: &mut Option<&mut dyn FnMut(&mut wgpu::CommandEncoder)>,
) -> Result<Vec<f64>, Error> {
    pipeline.prepare(inputs)?;
    if use_timestamps(gpu) {
        return time_by_timestamps(gpu, pipeline, inputs, raster);
    }
    let mut times = Vec::with_capacity(pipeline.pass_names().len() + 1);
    if let Some(r) = raster.as_mut() {
        times.push(time_submission(gpu, |e| {
            r(e);
            Ok(())
        })?);
    }
    for i in 0..pipeline.pass_names().len() {
        times.push(time_submission(gpu, |e| pipeline.encode_pass(e, inputs, i))?);
    }
    Ok(times)
}

/// "timestamp" or "wall": how [`time_frame`] times the passes on `gpu`.
pub fn clock(gpu: &Gpu) -> &'static str {
    if use_timestamps(gpu) {
        "timestamp"
    } else {
        "wall"
    }
}

/// Timestamps are trusted on GPUs that have them inside encoders, never on a CPU adapter.
fn use_timestamps(gpu: &Gpu) -> bool {
    let wanted = wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS;
    gpu.adapter.get_info().device_type != wgpu::DeviceType::Cpu && gpu.device.features().contains(wanted)
}

/// One submission with a timestamp before and after every pass.
fn time_by_timestamps(
    gpu: &Gpu,
    pipeline: &Pipeline,
    inputs: &Inputs,
    raster: &mut Option<&mut dyn FnMut(&mut wgpu::CommandEncoder)>,
) -> Result<Vec<f64>, Error> {
    let count = pipeline.pass_names().len() + usize::from(raster.is_some());
    let queries = (count + 1) as u32;
    let set = gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
        label: Some("pass timestamps"),
        ty: wgpu::QueryType::Timestamp,
        count: queries,
    });
    let size = u64::from(queries) * 8;
    let resolve = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("timestamps"),
        size,
        usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let read = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("timestamps read-back"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.write_timestamp(&set, 0);
    let mut q = 1;
    if let Some(r) = raster.as_mut() {
        r(&mut encoder);
        encoder.write_timestamp(&set, q);
        q += 1;
    }
    for i in 0..pipeline.pass_names().len() {
        pipeline.encode_pass(&mut encoder, inputs, i)?;
        encoder.write_timestamp(&set, q);
        q += 1;
    }
    encoder.resolve_query_set(&set, 0..queries, &resolve, 0);
    encoder.copy_buffer_to_buffer(&resolve, 0, &read, 0, size);
    gpu.queue.submit([encoder.finish()]);
    read.map_async(wgpu::MapMode::Read, .., |_| {});
    gpu.finish()?;
    let ticks: Vec<u64> = {
        let view = read.get_mapped_range(..).map_err(|e| Error::gpu(e.to_string()))?;
        bytemuck::cast_slice(&view).to_vec()
    };
    read.unmap();
    let period = f64::from(gpu.queue.get_timestamp_period());
    Ok(ticks.windows(2).map(|w| w[1].saturating_sub(w[0]) as f64 * period * 1e-6).collect())
}
