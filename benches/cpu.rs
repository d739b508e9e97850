//! CPU-side benchmarks: Halton sample sets, the classification reference,
//! and the ground-truth tracer's rays per second.
//!
//! cargo bench --bench cpu

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use ssgi::reference;
use ssgi_tools::ground_truth::Tracer;
use ssgi_tools::scenes::Scene;

fn halton(c: &mut Criterion) {
    let mut group = c.benchmark_group("halton");
    for n in [10u32, 50] {
        group.throughput(Throughput::Elements(u64::from(n)));
        group.bench_with_input(BenchmarkId::new("hemisphere_samples", n), &n, |b, &n| {
            b.iter(|| ssgi::halton::hemisphere_samples(std::hint::black_box(n)))
        });
    }
    group.bench_function("radical_inverse base 3, index 2^32-1", |b| {
        b.iter(|| ssgi::halton::radical_inverse(3, std::hint::black_box(u32::MAX)))
    });
    group.finish();
}

fn classification(c: &mut Criterion) {
    // The importance map of a 1024x768 frame at half resolution: 64x48 tiles.
    let importance: Vec<f32> = (0..64 * 48).map(|i| ((i * 7919) % 1000) as f32 / 1000.0).collect();
    let counts = [10, 20, 30, 40, 50];
    let mut group = c.benchmark_group("classification");
    group.throughput(Throughput::Elements(importance.len() as u64));
    group.bench_function("histogram + level table + classify, 64x48 tiles", |b| {
        b.iter(|| {
            let h = reference::importance_histogram(&importance);
            let table = reference::level_table(&h, &counts, 30.0);
            reference::classify(&importance, &table)
        })
    });
    group.finish();
}

fn tracer(c: &mut Criterion) {
    let scene = Scene::load("buddha").unwrap_or_else(|e| panic!("{e}"));
    let tracer = Tracer::new(&scene.mesh);
    let (lo, hi) = scene.mesh.bounds();
    let center = (lo + hi) * 0.5;
    let rays: Vec<(glam::Vec3, glam::Vec3)> = (0..4096)
        .map(|i| {
            let u = ssgi::halton::hemisphere_sample(i);
            let d = glam::Vec3::new(u.dir[0], u.dir[2] - 0.5, u.dir[1]).normalize();
            (center - d * (hi - lo).length(), d)
        })
        .collect();
    let mut group = c.benchmark_group("tracer (buddha, 100k triangles)");
    group.throughput(Throughput::Elements(rays.len() as u64));
    group.bench_function("closest hit", |b| {
        b.iter(|| rays.iter().filter(|(o, d)| tracer.closest(*o, *d, f32::MAX).is_some()).count())
    });
    group.bench_function("occlusion (any hit)", |b| {
        b.iter(|| rays.iter().filter(|(o, d)| tracer.occluded(*o, *d, f32::MAX)).count())
    });
    group.finish();
}

criterion_group!(benches, halton, classification, tracer);
criterion_main!(benches);
