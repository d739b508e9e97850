//! Probe (issue 22): does a temporal gradient in the spirit of A-SVGF catch
//! a moving object's change, on cornell-moving with the camera still?
//!
//! For each scene time t, the SSAO occlusion pass runs once per subset k of
//! the temporal set (frame index k), on the same G-buffer: R_k(t), the raw
//! 10-sample visibility at half resolution. Their mean is the 50-sample
//! result U50(t), what a still camera's accumulation converges to. On the
//! CPU, the accumulator of temporal.wgsl (still camera: each pixel's history
//! is its own; reset where the view distance moved by more than the depth
//! tolerance) runs over the frames' subsets R_{t mod 5}(t), without and with
//! a gradient: A-SVGF's re-evaluation of the previous frame's subset under
//! this frame's geometry is, for a still camera, R_{(t-1) mod 5}(t) at the
//! same pixel, and its difference from the previous frame's own value
//! R_{(t-1) mod 5}(t-1) is the temporal gradient δ (zero wherever nothing
//! the samples see moved). λ = |δ| / max of the two, widened to its
//! neighbourhood's maximum, caps the history at 1/λ frames.
//!
//! Error: RMSE to U50(t) over the surface's pixels, frames 10-19; uniform 10
//! is R_0(t). Run (bench/lavapipe-temporal/probe-gradient.md): copy this file
//! to tools/examples/, then cargo run --release -p ssgi-tools --example probe_gradient

use ssgi::{Config, Method, Samples, Target, Temporal};
use ssgi_tools::frame::SceneFrame;
use ssgi_tools::scenes::Scene;

const W: u32 = 512;
const H: u32 = 384;
const FRAMES: u32 = 20;
const PHASES: u32 = 5;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let gpu = ssgi::Gpu::new()?;
    let scene = Scene::load(ssgi_tools::scenes::MOVING)?;
    let config = Config {
        method: Method::Ssao,
        samples: Samples::Uniform(10),
        scale: 2,
        temporal: Some(Temporal::default()),
        ..Config::default()
    };
    let mut frame = SceneFrame::new(&gpu, &ssgi_tools::DEFAULT_VARIANTS, scene, config, true, W, H)?;
    let (w, h) = ((W / 2) as usize, (H / 2) as usize);
    // raw[t][k]: subset k on the G-buffer of time t; distance[t]: view distance (0: background).
    let mut raw: Vec<Vec<Vec<f32>>> = Vec::new();
    let mut distance: Vec<Vec<f32>> = Vec::new();
    for t in 0..FRAMES {
        frame.time = t;
        let mut subsets = Vec::new();
        for k in 0..PHASES {
            frame.frame = k;
            frame.render(&gpu)?;
            let p = &frame.pipeline;
            let r = gpu.read_texture(p.target(Target::Raw).ok_or("no raw")?)?;
            subsets.push(r);
            if k == 0 {
                let g = gpu.read_texture(p.target(Target::LowGuides).ok_or("no guides")?)?;
                distance.push(g.chunks(4).map(|c| c[0]).collect());
            }
        }
        raw.push(subsets);
    }
    let n = w * h;
    let u50: Vec<Vec<f32>> =
        raw.iter().map(|s| (0..n).map(|i| s.iter().map(|r| r[i]).sum::<f32>() / PHASES as f32).collect()).collect();
    let surface = |t: usize, i: usize| distance[t][i] > 0.0;
    let rmse = |t: usize, v: &[f32]| {
        let (mut sum, mut count) = (0.0f64, 0usize);
        for i in 0..n {
            if surface(t, i) {
                let d = (v[i] - u50[t][i]) as f64;
                sum += d * d;
                count += 1;
            }
        }
        (sum / count as f64).sqrt()
    };
    // The paper's 7 × 7 filter, approximated by a box over the surface's
    // texels (the bench judges the filtered output against the converged).
    let filtered = |t: usize, v: &[f32]| -> Vec<f32> {
        let mut out = vec![0.0f32; n];
        for y in 0..h as i64 {
            for x in 0..w as i64 {
                let (mut sum, mut count) = (0.0f32, 0.0f32);
                for dy in -3..=3i64 {
                    for dx in -3..=3i64 {
                        let (sx, sy) = (x + dx, y + dy);
                        if sx >= 0 && sy >= 0 && sx < w as i64 && sy < h as i64 {
                            let j = sy as usize * w + sx as usize;
                            if surface(t, j) {
                                sum += v[j];
                                count += 1.0;
                            }
                        }
                    }
                }
                out[y as usize * w + x as usize] = if count > 0.0 { sum / count } else { 0.0 };
            }
        }
        out
    };
    // Where the scene changed in the last five frames: the 50-sample result moved.
    let changed = |t: usize, i: usize| (t.saturating_sub(5)..t).any(|s| (u50[s + 1][i] - u50[s][i]).abs() > 1e-3);
    let rmse_where = |t: usize, v: &[f32], only_changed: bool| {
        let (mut sum, mut count) = (0.0f64, 0usize);
        for i in 0..n {
            if surface(t, i) && (!only_changed || changed(t, i)) {
                let d = (v[i] - u50[t][i]) as f64;
                sum += d * d;
                count += 1;
            }
        }
        (sum / count.max(1) as f64).sqrt()
    };
    let judge = |t: usize, v: &[f32]| [rmse(t, v), rmse(t, &filtered(t, v)), rmse_where(t, v, true)];
    let mean_judged = |each: &dyn Fn(usize) -> [f64; 3]| {
        let mut m = [0.0f64; 3];
        for t in 10..FRAMES as usize {
            for (a, b) in m.iter_mut().zip(each(t)) {
                *a += b / 10.0;
            }
        }
        m
    };
    let uniform_all = mean_judged(&|t| judge(t, &raw[t][0]));
    println!(
        "uniform 10: raw {:.5}, filtered {:.5}, where it changed {:.5}",
        uniform_all[0], uniform_all[1], uniform_all[2]
    );
    // The re-evaluation is exact where nothing moved: δ = 0 there.
    for t in [1usize, 10, 19] {
        let kp = (t - 1) % PHASES as usize;
        let changed = (0..n).filter(|&i| surface(t, i) && raw[t][kp][i] != raw[t - 1][kp][i]).count();
        let changed_any = (0..n).filter(|&i| surface(t, i) && (0..PHASES as usize).any(|k| raw[t][k][i] != raw[t - 1][k][i])).count();
        let surface_count = (0..n).filter(|&i| surface(t, i)).count();
        println!("t {t}: δ ≠ 0 at {changed} of {surface_count} surface texels; any subset changed at {changed_any}");
    }

    // One accumulator, `gain` × λ capping its history (0: today's, no gradient).
    let run = |gain: f32, radius: i64, stride: usize| -> ([f64; 3], f64) {
        let cap = Temporal::default().max_history as f32;
        let (mut history, mut length) = (vec![0.0f32; n], vec![0.0f32; n]);
        let (mut total, mut capped) = ([0.0f64; 3], 0.0f64);
        for t in 0..FRAMES as usize {
            let k = t % PHASES as usize;
            let x = &raw[t][k];
            let mut lambda = vec![0.0f32; n];
            if t > 0 && gain > 0.0 {
                let kp = (t - 1) % PHASES as usize;
                let (now, then) = (&raw[t][kp], &raw[t - 1][kp]);
                // At one texel of each stride × stride stratum (its centre), as
                // A-SVGF re-evaluates sparsely; stride 1: every texel.
                let sampled = |i: usize| (i % w) % stride == stride / 2 && (i / w) % stride == stride / 2;
                let local: Vec<f32> = (0..n)
                    .map(|i| if sampled(i) { (now[i] - then[i]).abs() / now[i].max(then[i]).max(1e-3) } else { 0.0 })
                    .collect();
                for y in 0..h as i64 {
                    for xx in 0..w as i64 {
                        let mut m = 0.0f32;
                        for dy in -radius..=radius {
                            for dx in -radius..=radius {
                                let (sx, sy) = (xx + dx, y + dy);
                                if sx >= 0 && sy >= 0 && sx < w as i64 && sy < h as i64 {
                                    m = m.max(local[(sy as usize) * w + sx as usize]);
                                }
                            }
                        }
                        lambda[y as usize * w + xx as usize] = (gain * m).min(1.0);
                    }
                }
            }
            let mut limited = 0usize;
            for i in 0..n {
                let same = t > 0
                    && surface(t, i)
                    && surface(t - 1, i)
                    && (distance[t][i] - distance[t - 1][i]).abs() < 0.1 * distance[t][i];
                if !same {
                    history[i] = x[i];
                    length[i] = 1.0;
                    continue;
                }
                let mut l = length[i].min(cap - 1.0) + 1.0;
                if lambda[i] > 0.0 && 1.0 / lambda[i] < l {
                    l = (1.0 / lambda[i]).max(1.0);
                    limited += 1;
                }
                history[i] += (x[i] - history[i]) / l;
                length[i] = l;
            }
            if t >= 10 {
                for (a, b) in total.iter_mut().zip(judge(t, &history)) {
                    *a += b / 10.0;
                }
                capped += limited as f64 / n as f64;
            }
        }
        (total, capped / 10.0)
    };
    let cases = [
        (0.0, 0, 1),
        (1.0, 0, 1),
        (1.0, 2, 1),
        (2.0, 2, 1),
        (4.0, 2, 1),
        (8.0, 2, 1),
        (4.0, 4, 1),
        (1.0, 2, 3),
        (2.0, 2, 3),
        (4.0, 2, 3),
        (2.0, 4, 3),
    ];
    for (gain, radius, stride) in cases {
        let (e, capped) = run(gain, radius, stride);
        println!(
            "gain {gain} radius {radius} stride {stride}: raw {:.5} ({:.3}×), filtered {:.5} ({:.3}×), where it changed {:.5} ({:.3}×) of uniform 10; capped by λ {:.1} %",
            e[0],
            e[0] / uniform_all[0],
            e[1],
            e[1] / uniform_all[1],
            e[2],
            e[2] / uniform_all[2],
            100.0 * capped
        );
    }
    Ok(())
}
