//! Wall-clock timing of passes: one submission per pass, then a wait. On
//! lavapipe, compute timestamps are wrong for passes that write only buffers,
//! so wall time (overhead 0.03 to 0.1 ms per submission) is the honest clock.

use crate::{Error, Gpu, Inputs, Pipeline};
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
}

impl PassTimes {
    /// Sum of the medians of the passes whose name is not in `exclude`.
    pub fn total_ms(&self, exclude: &[&str]) -> f64 {
        self.passes.iter().zip(&self.median_ms).filter(|(p, _)| !exclude.contains(&p.as_str())).map(|(_, t)| t).sum()
    }
}

pub fn median(values: &mut [f64]) -> f64 {
    values.sort_by(|a, b| a.total_cmp(b));
    let n = values.len();
    if n == 0 {
        0.0
    } else if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// Times `encode` (a unit of GPU work) as one submission, in milliseconds.
pub fn time_submission(gpu: &Gpu, encode: impl FnOnce(&mut wgpu::CommandEncoder) -> Result<(), Error>) -> Result<f64, Error> {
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
        pipeline.prepare(inputs)?;
        let mut times = Vec::with_capacity(count);
        if let Some(r) = raster.as_mut() {
            times.push(time_submission(gpu, |e| {
                r(e);
                Ok(())
            })?);
        }
        for i in 0..names.len() {
            times.push(time_submission(gpu, |e| pipeline.encode_pass(e, inputs, i))?);
        }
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
    Ok(PassTimes { passes, first_ms: first, median_ms: samples.iter_mut().map(|s| median(s)).collect(), frames })
}
