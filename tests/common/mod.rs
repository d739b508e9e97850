//! Shared test helpers. The GPU tests of a binary share one device
//! ([`gpu`]) and fail (never skip) when no adapter is found: CI installs
//! lavapipe.

#![allow(dead_code)]

pub mod synthetic;

use ssgi::reference::Image;
use ssgi::{Gpu, VariantCache};
use std::sync::Arc;

/// A pipeline for `config` at `size`, built against blank inputs of that
/// size with every input given (as an app with a whole G-buffer would); the
/// inputs are the app's and are dropped here, the pipeline keeps none.
pub fn pipeline(
    gpu: &TestGpu,
    registry: &ssgi::Registry,
    config: ssgi::Config,
    (w, h): (u32, u32),
) -> Result<ssgi::Pipeline, ssgi::Error> {
    let tex = |format| {
        ssgi::gpu::texture_2d(&gpu.device, "input", (w, h), format, wgpu::TextureUsages::TEXTURE_BINDING)
            .create_view(&Default::default())
    };
    let rgba = wgpu::TextureFormat::Rgba16Float;
    let (depth, normals, albedo, direct) = (tex(wgpu::TextureFormat::R32Float), tex(rgba), tex(rgba), tex(rgba));
    let inputs = ssgi::Inputs {
        depth: &depth,
        normals: &normals,
        albedo: Some(&albedo),
        direct_light: Some(&direct),
        motion: Some(&albedo),
        back_depth: Some(&depth),
        camera: synthetic::standard_camera(w, h),
        frame: 0,
    };
    gpu.pipeline(registry, config, &inputs)
}

/// The plan of `config`: its pass and variant names, no device needed.
pub fn plan(registry: &ssgi::Registry, config: &ssgi::Config) -> ssgi::passes::Plan {
    ssgi::passes::Plan::new(registry, config).unwrap_or_else(|e| panic!("{e}"))
}

/// The test binary's device, and the variants compiled on it: the tests'
/// pipelines share their variants as an app's do ([`VariantCache`]), so the
/// binary compiles each variant once, where lavapipe spends most of a small
/// frame compiling (its translation and LLVM's, at the first dispatch of a
/// pipeline object). Each pipeline still has its own textures, buffers and
/// bind groups, and wgpu's error scopes are per thread.
pub struct TestGpu {
    pub gpu: Gpu,
    pub compiled: Arc<VariantCache>,
    /// The app's lighting pass (tools/src/lighting) per in-app module, built once.
    pub app_lighting: std::sync::Mutex<Vec<(&'static str, Arc<ssgi_tools::lighting::AppLighting>)>>,
}

impl TestGpu {
    /// The app's lighting pass that includes `module`, from the ones built so far.
    pub fn app_lighting(&self, module: &ssgi::AmbientModule) -> Arc<ssgi_tools::lighting::AppLighting> {
        let mut built = self.app_lighting.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, l)) = built.iter().find(|(name, _)| *name == module.name()) {
            return l.clone();
        }
        let ambient = ssgi_tools::lighting::Ambient::Gi(module);
        let lighting =
            Arc::new(ssgi_tools::lighting::AppLighting::new(&self.device, ambient, ssgi_tools::lighting::FORMAT));
        built.push((module.name(), lighting.clone()));
        lighting
    }
}

impl TestGpu {
    /// The pipeline of `config` on this device, its variants from the
    /// binary's shared cache.
    pub fn pipeline(
        &self,
        registry: &ssgi::Registry,
        config: ssgi::Config,
        inputs: &ssgi::Inputs,
    ) -> Result<ssgi::Pipeline, ssgi::Error> {
        let plan = ssgi::passes::Plan::new(registry, &config)?;
        ssgi::Pipeline::with_cache(&self.device, &self.queue, plan, inputs, &self.compiled)
    }
}

impl std::ops::Deref for TestGpu {
    type Target = Gpu;
    fn deref(&self) -> &Gpu {
        &self.gpu
    }
}

/// The device every GPU test of the binary shares. Without an adapter each
/// test that asks fails with the error (a panic leaves it unset: the next
/// test tries again), never skips.
pub fn gpu() -> &'static TestGpu {
    static GPU: std::sync::OnceLock<TestGpu> = std::sync::OnceLock::new();
    GPU.get_or_init(own_gpu)
}

/// A device of the test's own, for a test that ends it (a lost device).
pub fn own_gpu() -> TestGpu {
    match Gpu::new() {
        Ok(gpu) => TestGpu { gpu, compiled: Arc::default(), app_lighting: Default::default() },
        Err(e) => panic!("{e}"),
    }
}

/// The scene `name`, loaded once per test binary and cloned for each test:
/// a debug build parses the dragon's OBJ in about a second, and a dozen
/// tests draw it.
pub fn scene(name: &str) -> ssgi_tools::scenes::Scene {
    static LOADED: std::sync::Mutex<Vec<ssgi_tools::scenes::Scene>> = std::sync::Mutex::new(Vec::new());
    // Held while loading: a second test that wants the same scene waits for it.
    let mut loaded = LOADED.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(scene) = loaded.iter().find(|s| s.name == name) {
        return scene.clone();
    }
    let scene = ssgi_tools::scenes::Scene::load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
    loaded.push(scene.clone());
    scene
}

/// Reads `texture` back as an [`Image`].
pub fn read(gpu: &Gpu, texture: &wgpu::Texture) -> Image {
    let data = match gpu.read_texture(texture) {
        Ok(d) => d,
        Err(e) => panic!("read-back of {:?}: {e}", texture.format()),
    };
    let channels = data.len() / (texture.width() * texture.height()) as usize;
    Image { width: texture.width(), height: texture.height(), channels, data }
}

/// Each (what, CPU reference, GPU output) pair of a pass's outputs, checked
/// finite and compared: (what, mean |Δ|, fraction of texels off by more
/// than 1e-2), each printed under `label`.
pub fn compare_outputs(label: &str, pairs: Vec<(&str, Image, Image)>) -> Vec<(String, f32, f32)> {
    pairs
        .into_iter()
        .map(|(what, cpu, gpu_img)| {
            assert!(gpu_img.data.iter().all(|v| v.is_finite()), "{label} {what}: non-finite output");
            let d = diff(&cpu, &gpu_img, 1e-2);
            eprintln!("{label} {what}: mean {:.2e} max {:.2e} above {:.4}", d.mean, d.max, d.above);
            (what.to_string(), d.mean, d.above)
        })
        .collect()
}

/// Per-value absolute differences of two images of the same shape.
pub struct Diff {
    pub max: f32,
    pub mean: f32,
    /// Fraction of texels whose largest channel difference exceeds `threshold`.
    pub above: f32,
}

pub fn diff(a: &Image, b: &Image, threshold: f32) -> Diff {
    assert_eq!((a.width, a.height, a.channels), (b.width, b.height, b.channels), "image shapes differ");
    let texels = (a.width * a.height) as usize;
    let (mut max, mut sum, mut above) = (0.0f32, 0.0f64, 0usize);
    for t in 0..texels {
        let mut worst = 0.0f32;
        for c in 0..a.channels {
            let (x, y) = (a.data[t * a.channels + c], b.data[t * b.channels + c]);
            assert!(x.is_finite() && y.is_finite(), "non-finite value at texel {t}: {x} vs {y}");
            let d = (x - y).abs();
            worst = worst.max(d);
            sum += f64::from(d);
        }
        max = max.max(worst);
        above += usize::from(worst > threshold);
    }
    Diff { max, mean: (sum / (texels * a.channels) as f64) as f32, above: above as f32 / texels as f32 }
}

/// The largest difference of two images relative to the reference's
/// magnitude, max |a − b| / max(1, |a|): for outputs stored as f16, whose
/// rounding is relative (2^-11) above 1.
pub fn max_relative_diff(reference: &Image, b: &Image) -> f32 {
    assert_eq!(
        (reference.width, reference.height, reference.channels),
        (b.width, b.height, b.channels),
        "image shapes differ"
    );
    reference
        .data
        .iter()
        .zip(&b.data)
        .map(|(&x, &y)| {
            assert!(x.is_finite() && y.is_finite(), "non-finite value: {x} vs {y}");
            (x - y).abs() / x.abs().max(1.0)
        })
        .fold(0.0, f32::max)
}
