//! Error metrics over the covered pixels (where `reference` is not NaN).

/// Errors of an estimate against a reference.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Errors {
    pub rmse: f32,
    /// Mean signed error (estimate − reference): the bias.
    pub bias: f32,
    /// 99th percentile of the absolute error.
    pub p99: f32,
    /// Mean SSIM over 11×11 Gaussian windows (σ 1.5) centred on covered pixels.
    pub ssim: f32,
}

/// Compares `estimate` with `reference` (both `width` × `height`, one value
/// per pixel); pixels where the reference is NaN are left out.
pub fn compare(estimate: &[f32], reference: &[f32], width: u32, height: u32) -> Errors {
    let mut abs = Vec::new();
    let (mut sq, mut signed) = (0.0f64, 0.0f64);
    for (e, r) in estimate.iter().zip(reference) {
        if r.is_nan() {
            continue;
        }
        let d = f64::from(*e - *r);
        sq += d * d;
        signed += d;
        abs.push(d.abs() as f32);
    }
    let n = abs.len().max(1) as f64;
    abs.sort_by(|a, b| a.total_cmp(b));
    let p99 = abs.get(((abs.len() as f64 * 0.99) as usize).min(abs.len().saturating_sub(1))).copied().unwrap_or(0.0);
    Errors {
        rmse: (sq / n).sqrt() as f32,
        bias: (signed / n) as f32,
        p99,
        ssim: ssim(estimate, reference, width, height),
    }
}

/// SSIM on floats (Wang et al. 2004: 11×11 Gaussian, σ = 1.5, L = 1,
/// K1 = 0.01, K2 = 0.03), averaged over windows centred on covered pixels;
/// uncovered pixels inside a window take no part in it.
pub fn ssim(x: &[f32], y: &[f32], width: u32, height: u32) -> f32 {
    let (w, h) = (width as i32, height as i32);
    let g: Vec<f32> = (-5..=5).map(|i: i32| (-((i * i) as f32) / (2.0 * 1.5 * 1.5)).exp()).collect();
    let (c1, c2) = (0.01f32 * 0.01, 0.03f32 * 0.03);
    let mut total = 0.0f64;
    let mut count = 0usize;
    for py in 0..h {
        for px in 0..w {
            if y[(py * w + px) as usize].is_nan() {
                continue;
            }
            let (mut sw, mut mx, mut my) = (0.0f32, 0.0f32, 0.0f32);
            let (mut xx, mut yy, mut xy) = (0.0f32, 0.0f32, 0.0f32);
            for dy in -5..=5 {
                for dx in -5..=5 {
                    let (qx, qy) = (px + dx, py + dy);
                    if qx < 0 || qy < 0 || qx >= w || qy >= h {
                        continue;
                    }
                    let i = (qy * w + qx) as usize;
                    if y[i].is_nan() {
                        continue;
                    }
                    let wt = g[(dx + 5) as usize] * g[(dy + 5) as usize];
                    sw += wt;
                    mx += wt * x[i];
                    my += wt * y[i];
                    xx += wt * x[i] * x[i];
                    yy += wt * y[i] * y[i];
                    xy += wt * x[i] * y[i];
                }
            }
            let (mx, my) = (mx / sw, my / sw);
            let (vx, vy, cxy) = (xx / sw - mx * mx, yy / sw - my * my, xy / sw - mx * my);
            let s = ((2.0 * mx * my + c1) * (2.0 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2));
            total += f64::from(s);
            count += 1;
        }
    }
    if count == 0 {
        1.0
    } else {
        (total / count as f64) as f32
    }
}

/// Mean FLIP (NVIDIA's perceptual difference; 0 identical, 1 the largest) of
/// the linear RGB image `test` against `reference`, both `width` × `height`,
/// seen as the PNG previews are (tonemapped at `exposure`, sRGB, 8 bits:
/// the binding has LDR-FLIP only), at FLIP's default viewing distance.
pub fn flip(reference: &[[f32; 3]], test: &[[f32; 3]], width: u32, height: u32, exposure: f32) -> f32 {
    let ldr = |image: &[[f32; 3]]| {
        let bytes: Vec<u8> = image
            .iter()
            .flat_map(|p| p.map(|c| (crate::output::tonemap(c, exposure) * 255.0 + 0.5).clamp(0.0, 255.0) as u8))
            .collect();
        nv_flip::FlipImageRgb8::with_data(width, height, &bytes)
    };
    let error = nv_flip::flip(ldr(reference), ldr(test), nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    nv_flip::FlipPool::from_image(&error).mean()
}
