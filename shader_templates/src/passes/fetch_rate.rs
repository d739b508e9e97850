//! The texture fetch rate microbenchmark (fetch_rate.wgsl, for `ssgi bench`):
//! coherent and scattered addresses, with and without the fetches.

use super::{Pass, Spec};
use crate::constants::TILE_SIZE;
use crate::variant_key::Key;

pub(super) const PASS: Pass = Pass {
    name: "fetch_rate",
    variants: |grid| {
        if !grid.fetch_rate {
            return Vec::new();
        }
        let spec = |scattered: bool, fetch: bool| {
            Spec::compute(Key::FetchRate { scattered, fetch }, "fetch_rate.wgsl")
                .param("TILE_SIZE", format!("{TILE_SIZE}u"))
                .param("SCATTERED", scattered)
                .param("FETCH", fetch)
        };
        [false, true].into_iter().flat_map(|scattered| [spec(scattered, true), spec(scattered, false)]).collect()
    },
};
