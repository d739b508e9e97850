//! Pipelines built through one `VariantCache` share their compiled variants:
//! a switch to a configuration compiles only what it adds, a switch back
//! compiles nothing, and a cached pipeline computes what an uncached one does.

use crate::common;

use common::{gpu, read, synthetic::SyntheticGBuffer};
use ssgi::passes::Plan;
use ssgi::{Config, Method, Pipeline, Samples, VariantCache};

static GRID: ssgi::Registry = ssgi::variants! {
    method: [ssdo],
    samples: [10, 20],
    filter_kernel: [5],
    upsample_kernel: [3],
    scale: [2],
};

#[test]
fn a_switch_back_compiles_nothing_and_computes_the_same() {
    let gpu = gpu();
    let (w, h) = (96, 64);
    let g = SyntheticGBuffer::new(w, h, common::synthetic::standard_camera(w, h));
    let textures = g.upload(gpu);
    let inputs = textures.inputs(g.camera);
    let ten = Config { method: Method::Ssdo, samples: Samples::Uniform(10), ..GRID.config() };
    let twenty = Config { samples: Samples::Uniform(20), ..ten };
    let plan = |c: &Config| Plan::new(&GRID, c).unwrap_or_else(|e| panic!("{e}"));
    let build = |c: &Config, cache: &VariantCache| {
        Pipeline::with_cache(&gpu.device, &gpu.queue, plan(c), &inputs, cache).unwrap_or_else(|e| panic!("{e}"))
    };

    let cache = VariantCache::new();
    let first = build(&ten, &cache);
    let mut names: Vec<&str> = first.variants().iter().map(|v| v.name).collect();
    names.sort_unstable();
    assert_eq!(cache.names(), names);
    drop(first);

    build(&twenty, &cache);
    let added: Vec<&str> = cache.names().into_iter().filter(|n| !names.contains(n)).collect();
    assert_eq!(added, ["ssdo_s20"], "20 samples adds its occlusion variant alone");

    let before = cache.names();
    let back = build(&ten, &cache);
    assert_eq!(cache.names(), before, "the switch back compiled a variant");

    // The same frame from the cached pipeline and from a fresh, uncached one.
    let fresh = Pipeline::new(&gpu.device, &gpu.queue, &GRID, ten, &inputs).unwrap_or_else(|e| panic!("{e}"));
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    for p in [&back, &fresh] {
        p.encode(&mut encoder, &inputs).unwrap_or_else(|e| panic!("{e}"));
    }
    gpu.queue.submit([encoder.finish()]);
    gpu.finish().unwrap_or_else(|e| panic!("{e}"));
    for (a, b) in [(back.lighting(), fresh.lighting()), (back.occlusion(), fresh.occlusion())] {
        let (Some(a), Some(b)) = (a, b) else { panic!("an output is missing") };
        assert_eq!(read(gpu, a).data, read(gpu, b).data);
    }
}
