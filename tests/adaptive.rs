//! Adaptive sampling per tile: the GPU's classification against the CPU's,
//! the adaptive output against the uniform one tile by tile, and the edges
//! (every tile in one list, empty lists, frames that are not a multiple of
//! the tile size, quarter resolution).

use crate::common;

use common::synthetic::{self, SyntheticGBuffer};
use ssgi::reference::{self, Image};
use ssgi::{Adaptive, AdaptiveBuffer, Config, Gpu, Method, SampleSet, Samples, Target};
use ssgi_tools::frame::SceneFrame;
use ssgi_tools::DEFAULT_VARIANTS;

struct Classified {
    importance: Vec<f32>,
    lists: Vec<Vec<u32>>,
    raw: Image,
}

fn classified(gpu: &Gpu, frame: &SceneFrame) -> Classified {
    let p = &frame.pipeline;
    let importance =
        common::read(gpu, p.target(Target::Importance).unwrap_or_else(|| panic!("no importance map"))).data;
    let words = gpu
        .read_buffer(p.adaptive_buffer(AdaptiveBuffer::TileLists).unwrap_or_else(|| panic!("no tile lists")))
        .unwrap_or_else(|e| panic!("{e}"));
    // The occlusion pass's own output: Raw, or Occlusion when nothing follows it.
    let raw =
        common::read(gpu, p.target(Target::Raw).or(p.occlusion()).unwrap_or_else(|| panic!("no occlusion output")));
    Classified { importance, lists: p.decode_tile_lists(&words), raw }
}

fn adaptive(counts: &[u32], budget: f32) -> Samples {
    Samples::Adaptive(Adaptive {
        counts: SampleSet::new(counts).unwrap_or_else(|e| panic!("{e}")),
        budget,
        ..Adaptive::default()
    })
}

fn render(gpu: &common::TestGpu, scene: &str, config: Config, w: u32, h: u32) -> SceneFrame {
    let scene = common::scene(scene);
    let frame = SceneFrame::sharing(gpu, scene, config, (w, h), &gpu.compiled).unwrap_or_else(|e| panic!("{e}"));
    frame.render(gpu).unwrap_or_else(|e| panic!("{e}"));
    frame
}

/// Level of every tile according to the GPU's lists; each tile in exactly one list.
fn gpu_levels(c: &Classified, tiles: (u32, u32)) -> Vec<u32> {
    let mut level = vec![u32::MAX; (tiles.0 * tiles.1) as usize];
    for (l, list) in c.lists.iter().enumerate() {
        for &t in list {
            let i = ((t >> 16) * tiles.0 + (t & 0xffff)) as usize;
            assert_eq!(level[i], u32::MAX, "tile {i} is in two lists");
            level[i] = l as u32;
        }
    }
    assert!(level.iter().all(|&l| l != u32::MAX), "every tile is in a list");
    level
}

fn check_classification(
    scene: &str,
    counts: &[u32],
    budget: f32,
    scale: u32,
    tile_size: u32,
    w: u32,
    h: u32,
) -> Vec<usize> {
    let gpu = common::gpu();
    let config = Config {
        method: Method::Ssao,
        samples: adaptive(counts, budget),
        scale,
        tile_size,
        filter_kernel: 1,
        ..Config::default()
    };
    let frame = render(gpu, scene, config, w, h);
    let c = classified(gpu, &frame);
    let tiles = frame.pipeline.tiles();
    let histogram = reference::importance_histogram(&c.importance);
    let table = reference::level_table(&histogram, counts, budget);
    let gpu_table = gpu
        .read_buffer(frame.pipeline.adaptive_buffer(AdaptiveBuffer::LevelTable).unwrap_or_else(|| panic!()))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(&gpu_table[..], &table[..], "{scene}: level table");
    let gpu_hist = gpu
        .read_buffer(frame.pipeline.adaptive_buffer(AdaptiveBuffer::Histogram).unwrap_or_else(|| panic!()))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(&gpu_hist[..], &histogram[..], "{scene}: importance histogram");
    assert_eq!(gpu_levels(&c, tiles), reference::classify(&c.importance, &table), "{scene}: tile levels");
    c.lists.iter().map(|l| l.len()).collect()
}

#[test]
fn gpu_classification_equals_the_cpu_classification_of_the_same_importance_map() {
    for scene in ["dragon", "cornell", "boxes"] {
        let sizes = check_classification(scene, &[10, 20, 30, 40, 50], 25.0, 2, 8, 256, 192);
        assert!(sizes.iter().filter(|&&n| n > 0).count() >= 3, "{scene}: several levels in use: {sizes:?}");
    }
}

#[test]
fn the_mean_sample_count_meets_the_budget() {
    let gpu = common::gpu();
    let counts = [10, 20, 30, 40, 50];
    for budget in [15.0, 25.0, 40.0] {
        let config = Config { samples: adaptive(&counts, budget), scale: 2, ..Config::default() };
        let frame = render(gpu, "dragon", config, 256, 192);
        let c = classified(gpu, &frame);
        let levels = gpu_levels(&c, frame.pipeline.tiles());
        let covered: Vec<u32> = levels
            .iter()
            .zip(&c.importance)
            .filter(|(_, imp)| **imp >= 0.0)
            .map(|(l, _)| counts[*l as usize])
            .collect();
        let mean = covered.iter().sum::<u32>() as f32 / covered.len() as f32;
        // At most the budget; below it by no more than one tile's worth of a step.
        assert!(mean <= budget + 1e-3, "budget {budget}: mean {mean}");
        assert!(mean >= budget - 10.0, "budget {budget}: mean {mean} far below it");
    }
}

#[test]
fn on_tiles_classified_k_the_adaptive_output_equals_the_uniform_k_output() {
    let gpu = common::gpu();
    let counts = [10, 20, 30, 40, 50];
    let (w, h) = (200, 150);
    for (method, tile_size) in [(Method::Ssao, 8), (Method::Ssdo, 8), (Method::Ssao, 16)] {
        let base = Config { method, scale: 2, tile_size, filter_kernel: 3, ..Config::default() };
        let frame = render(gpu, "boxes", Config { samples: adaptive(&counts, 30.0), ..base }, w, h);
        let c = classified(gpu, &frame);
        let (cw, ch) = frame.pipeline.compute_size();
        for (l, list) in c.lists.iter().enumerate() {
            let uniform = render(gpu, "boxes", Config { samples: Samples::Uniform(counts[l]), ..base }, w, h);
            let u = common::read(gpu, uniform.pipeline.target(Target::Raw).unwrap_or_else(|| panic!()));
            for &t in list {
                let (tx, ty) = ((t & 0xffff) * tile_size, (t >> 16) * tile_size);
                for y in ty..(ty + tile_size).min(ch) {
                    for x in tx..(tx + tile_size).min(cw) {
                        let i = ((y * cw + x) as usize) * u.channels;
                        assert_eq!(
                            &c.raw.data[i..i + u.channels],
                            &u.data[i..i + u.channels],
                            "{method:?} level {l} pixel ({x}, {y})"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn a_budget_at_the_lowest_count_puts_every_tile_in_one_list_and_leaves_the_others_empty() {
    let sizes = check_classification("cornell", &[10, 30, 50], 10.0, 2, 8, 128, 96);
    assert_eq!(sizes[1..], [0, 0], "only the first list has tiles: {sizes:?}");
}

#[test]
fn a_budget_at_the_highest_count_puts_every_covered_tile_in_the_last_list() {
    let gpu = common::gpu();
    let config = Config { samples: adaptive(&[20, 50], 50.0), scale: 1, ..Config::default() };
    let frame = render(gpu, "cornell", config, 96, 64);
    let c = classified(gpu, &frame);
    let levels = gpu_levels(&c, frame.pipeline.tiles());
    for (level, importance) in levels.iter().zip(&c.importance) {
        let expected = if *importance < 0.0 { 0 } else { 1 };
        assert_eq!(*level, expected, "importance {importance}");
    }
}

#[test]
fn a_frame_that_is_not_a_multiple_of_the_tile_size_is_classified_and_covered() {
    check_classification("boxes", &[10, 20, 30, 40, 50], 30.0, 1, 8, 70, 45);
    // Every pixel of the partial edge tiles is computed: the result is defined everywhere.
    let gpu = common::gpu();
    let g = SyntheticGBuffer::new(70, 45, synthetic::standard_camera(70, 45));
    let config = Config { samples: adaptive(&[10, 50], 30.0), scale: 1, radius: 0.5, ..Config::default() };
    let out = synthetic::run(gpu, &DEFAULT_VARIANTS, config, &g);
    synthetic::assert_defined(&out, "70x45 adaptive");
}

#[test]
fn quarter_resolution_is_classified() {
    check_classification("dragon", &[10, 20, 30, 40, 50], 30.0, 4, 8, 256, 192);
}

#[test]
fn only_the_configured_counts_are_compiled() {
    let config = Config { samples: adaptive(&[20, 50], 30.0), ..Config::default() };
    let plan = common::plan(&DEFAULT_VARIANTS, &config);
    let keys: Vec<_> = plan.passes().iter().map(|p| p.variant.name).filter(|k| k.starts_with("ssdo_s")).collect();
    assert_eq!(keys, ["ssdo_s20", "ssdo_s50"]);
}

#[test]
fn sixteen_pixel_tiles_are_classified() {
    check_classification("dragon", &[10, 20, 30, 40, 50], 30.0, 2, 16, 256, 192);
    check_classification("boxes", &[10, 50], 30.0, 1, 16, 70, 45);
}

/// Each pass run again on its own (`Pipeline::encode_pass` twice in a row,
/// as a per-pass timing of the fastest of several submissions does) leaves
/// the same histogram, tile lists, dispatch arguments and output: each pass
/// clears what it accumulates into. The tile lists were cleared by the
/// importance pass alone, so a repeated classification appended every tile
/// again, and the occlusion dispatched lists past their end.
#[test]
fn every_pass_run_twice_on_its_own_gives_the_frame_it_gave_once() {
    let gpu = common::gpu();
    let config = Config {
        method: Method::Ssdo,
        samples: adaptive(&[20, 30, 40, 50], 30.0),
        filter_kernel: 1,
        ..Config::default()
    };
    let frame = render(gpu, "dragon", config, 128, 96);
    let p = &frame.pipeline;
    let buffers = [AdaptiveBuffer::Histogram, AdaptiveBuffer::TileLists, AdaptiveBuffer::DispatchArgs];
    let state = || -> (Vec<Vec<u32>>, Vec<f32>) {
        let words = buffers.map(|b| {
            gpu.read_buffer(p.adaptive_buffer(b).unwrap_or_else(|| panic!("no {b:?}")))
                .unwrap_or_else(|e| panic!("{e}"))
        });
        (words.into(), classified(gpu, &frame).raw.data)
    };
    let once = state();
    let inputs = frame.inputs();
    p.prepare(&inputs).unwrap_or_else(|e| panic!("{e}"));
    for (i, name) in p.pass_names().iter().enumerate() {
        for _ in 0..2 {
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            p.encode_pass(&mut encoder, &inputs, i).unwrap_or_else(|e| panic!("{name}: {e}"));
            gpu.queue.submit([encoder.finish()]);
        }
    }
    gpu.finish().unwrap_or_else(|e| panic!("{e}"));
    let twice = state();
    for (b, (a, t)) in buffers.iter().zip(once.0.iter().zip(&twice.0)) {
        assert_eq!(a, t, "{b:?} differs after each pass ran twice");
    }
    assert_eq!(once.1, twice.1, "the occlusion output differs after each pass ran twice");
}
