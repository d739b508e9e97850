//! GPU memory accounting, so that a frame too large for the device is a typed
//! [`Error::OutOfMemory`] before anything is allocated, not a crash later.
//!
//! Three limits apply, first the one the app chose:
//! 1. `Config::memory_budget`, if set;
//! 2. on a CPU adapter (lavapipe, llvmpipe), the host's available memory:
//!    such drivers allocate host memory lazily and never refuse (measured on
//!    lavapipe: 80 GiB of textures created without an error on a 24 GiB
//!    machine), so an oversized frame would meet the OOM killer on first use;
//! 3. the driver's own out-of-memory error, caught in an error scope around
//!    the allocation.

use crate::Error;

/// Bytes of a `width` × `height` texture of `format` (one mip level).
pub fn texture_bytes(format: wgpu::TextureFormat, width: u32, height: u32) -> u64 {
    let texel = format.block_copy_size(None).unwrap_or(4);
    u64::from(width) * u64::from(height) * u64::from(texel)
}

/// The host's available memory in bytes (`MemAvailable` of /proc/meminfo);
/// `None` where that is unknown (not Linux).
pub fn host_available() -> Option<u64> {
    parse_mem_available(&std::fs::read_to_string("/proc/meminfo").ok()?)
}

/// `MemAvailable:  123456 kB` → bytes.
pub fn parse_mem_available(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.trim_start_matches("MemAvailable:").trim().trim_end_matches("kB").trim().parse().ok()?;
    Some(kib * 1024)
}

/// The host's available memory less `already` bytes allocated there but not
/// yet touched, and how to say so.
fn host_limit(already: u64) -> Option<(u64, String)> {
    let available = host_available()?;
    let besides =
        if already == 0 { String::new() } else { format!(" of which {} MiB are already allocated", already >> 20) };
    Some((available.saturating_sub(already), format!("the host has {} MiB available{besides}", available >> 20)))
}

/// Whether `device` keeps its resources in host memory (a CPU adapter).
pub fn in_host_memory(device: &wgpu::Device) -> bool {
    device.adapter_info().device_type == wgpu::DeviceType::Cpu
}

/// What may be allocated on `device`, and why: the budget if given, else the
/// host's memory on a CPU adapter, else no limit known before allocating.
fn device_limit(device: &wgpu::Device, budget: Option<u64>, already: u64) -> Option<(u64, String)> {
    if let Some(b) = budget {
        return Some((b, format!("the memory budget is {} MiB (Config::memory_budget)", b >> 20)));
    }
    if !in_host_memory(device) {
        return None;
    }
    let (bytes, why) = host_limit(already)?;
    let name = device.adapter_info().name;
    Some((bytes, format!("{why}, and the software adapter `{name}` allocates host memory")))
}

fn within(
    what: &'static str,
    (width, height): (u32, u32),
    needed: u64,
    limit: Option<(u64, String)>,
) -> Result<(), Error> {
    match limit {
        Some((bytes, why)) if needed > bytes => Err(Error::OutOfMemory { what, width, height, needed, limit: why }),
        _ => Ok(()),
    }
}

/// Fails with [`Error::OutOfMemory`] if `needed` bytes of host memory for
/// `what`, besides `already` bytes allocated but not yet touched, exceed the
/// host's available memory (no check where that is unknown).
pub fn check_host(what: &'static str, size: (u32, u32), needed: u64, already: u64) -> Result<(), Error> {
    within(what, size, needed, host_limit(already))
}

/// Fails with [`Error::OutOfMemory`] if `needed` bytes for `what` at `size`
/// exceed the budget, or on a CPU adapter the host's memory besides `already`.
pub fn check(
    device: &wgpu::Device,
    what: &'static str,
    size: (u32, u32),
    needed: u64,
    budget: Option<u64>,
    already: u64,
) -> Result<(), Error> {
    within(what, size, needed, device_limit(device, budget, already))
}

/// Runs `allocate` in an out-of-memory error scope: a driver that refuses an
/// allocation gives [`Error::OutOfMemory`] instead of an uncaptured error.
pub fn allocate<T>(
    device: &wgpu::Device,
    what: &'static str,
    (width, height): (u32, u32),
    needed: u64,
    allocate: impl FnOnce() -> T,
) -> Result<T, Error> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let value = allocate();
    match pollster::block_on(scope.pop()) {
        None => Ok(value),
        Some(e) => {
            Err(Error::OutOfMemory { what, width, height, needed, limit: format!("the driver refused it ({e})") })
        }
    }
}
