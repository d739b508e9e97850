//! The scene renderer's raster passes (gbuffer.wgsl): the shadow map and the
//! G-buffer, for the bench, the tests and the tools (an app brings its own).

use super::{Pass, Spec, Stage};
use crate::variant_key::Key;

pub(super) const PASS: Pass = Pass {
    name: "gbuffer",
    variants: |grid| {
        if !grid.gbuffer {
            return Vec::new();
        }
        let raster = |key, entry, stage| Spec::compute(key, "gbuffer.wgsl").entry(entry, stage);
        vec![
            raster(Key::ShadowVertex, "vs_shadow", Stage::Vertex),
            raster(Key::GbufferVertex, "vs_main", Stage::Vertex),
            raster(Key::GbufferFragment, "fs_main", Stage::Fragment),
        ]
    },
};
