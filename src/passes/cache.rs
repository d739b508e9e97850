//! Compiled variants shared by pipelines: an app that switches between
//! configurations (quality presets, a viewer's keys) compiles each variant
//! once. Drivers that compile at the first dispatch (lavapipe) then compile
//! a pipeline object once too, since the same object is dispatched again.

use crate::registry::Variant;
use std::collections::HashMap;
use std::sync::Mutex;

/// A variant's compute pipeline and its group-0 layout.
pub(crate) type Compiled = (wgpu::ComputePipeline, wgpu::BindGroupLayout);

/// The compute pipelines made so far, by variant name, for one device.
/// Pass it to [`Pipeline::with_cache`](crate::Pipeline::with_cache).
#[derive(Default)]
pub struct VariantCache {
    compiled: Mutex<HashMap<&'static str, Compiled>>,
}

impl VariantCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether `variant` was compiled through this cache.
    pub fn contains(&self, variant: &Variant) -> bool {
        self.lock().contains_key(variant.name)
    }

    /// Names of the variants compiled so far, sorted.
    pub fn names(&self) -> Vec<&'static str> {
        let mut names: Vec<_> = self.lock().keys().copied().collect();
        names.sort_unstable();
        names
    }

    /// `variant`'s pipeline on `device`, compiled now if it is not cached.
    pub(crate) fn get(&self, device: &wgpu::Device, variant: &'static Variant) -> Compiled {
        self.lock().entry(variant.name).or_insert_with(|| super::compute_pipeline(device, variant)).clone()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<&'static str, Compiled>> {
        // The map stays whole if a holder panicked: each entry is inserted in one step.
        self.compiled.lock().unwrap_or_else(|e| e.into_inner())
    }
}
