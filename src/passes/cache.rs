//! Compiled variants shared by pipelines: an app that switches between
//! configurations (quality presets, a viewer's keys) compiles each variant
//! once. Drivers that compile at the first dispatch (lavapipe) then compile
//! a pipeline object once too, since the same object is dispatched again.

use crate::registry::Variant;
use std::collections::HashMap;
use std::sync::Mutex;

/// A variant's compute pipeline and its group-0 layout.
pub(crate) type Compiled = (wgpu::ComputePipeline, wgpu::BindGroupLayout);

/// The compute pipelines made so far, for one device. Keyed by the
/// variant itself (its place in its registry's static data), not its name:
/// two registries may generate the same name from different templates.
/// Pass it to [`Pipeline::with_cache`](crate::Pipeline::with_cache).
#[derive(Default)]
pub struct VariantCache {
    compiled: Mutex<HashMap<usize, (&'static str, Compiled)>>,
}

fn key(variant: &Variant) -> usize {
    variant as *const Variant as usize
}

impl VariantCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether `variant` was compiled through this cache.
    pub fn contains(&self, variant: &Variant) -> bool {
        self.lock().contains_key(&key(variant))
    }

    /// Names of the variants compiled so far, sorted.
    pub fn names(&self) -> Vec<&'static str> {
        let mut names: Vec<_> = self.lock().values().map(|(name, _)| *name).collect();
        names.sort_unstable();
        names
    }

    /// `variant`'s pipeline on `device`, compiled now if it is not cached.
    pub(crate) fn get(&self, device: &wgpu::Device, variant: &'static Variant) -> Compiled {
        let mut compiled = self.lock();
        let entry =
            compiled.entry(key(variant)).or_insert_with(|| (variant.name, super::compute_pipeline(device, variant)));
        entry.1.clone()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<usize, (&'static str, Compiled)>> {
        // The map stays whole if a holder panicked: each entry is inserted in one step.
        self.compiled.lock().unwrap_or_else(|e| e.into_inner())
    }
}
