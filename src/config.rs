//! The one settings struct of an ssgi [`Pipeline`](crate::Pipeline).

use crate::registry::Registry;
use crate::Error;

/// Which screen-space method computes the ambient term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Ambient occlusion: a scalar visibility that scales the environment light.
    Ssao,
    /// Directional occlusion of the environment light plus one indirect bounce.
    Ssdo,
    /// No GI: the composite lights with the unoccluded environment (the
    /// baseline the paper's Figure 2 compares against).
    None,
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "ssao" => Ok(Method::Ssao),
            "ssdo" => Ok(Method::Ssdo),
            "none" => Ok(Method::None),
            _ => Err(format!("unknown method `{s}`: expected ssao, ssdo or none")),
        }
    }
}

/// Parses a frame size `WIDTHxHEIGHT` (each side a whole number; validity
/// against the adapter is checked when the pipeline is made).
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once('x').ok_or_else(|| format!("size `{s}` is not WIDTHxHEIGHT"))?;
    let side = |v: &str| v.trim().parse::<u32>().map_err(|_| format!("size `{s}`: `{v}` is not a whole number"));
    Ok((side(w)?, side(h)?))
}

impl Method {
    /// Lower-case name, as used in variant keys and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Method::Ssao => "ssao",
            Method::Ssdo => "ssdo",
            Method::None => "none",
        }
    }
}

/// The environment light: sky radiance above, ground radiance below, blended
/// linearly in the cosine to `up`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnvironmentLight {
    /// Radiance seen looking straight up (linear RGB, ≥ 0). Default (0.7, 0.78, 0.95).
    pub sky: [f32; 3],
    /// Radiance seen looking straight down (linear RGB, ≥ 0). Default (0.3, 0.26, 0.2).
    pub ground: [f32; 3],
    /// World-space up direction (any length > 0). Default +y.
    pub up: [f32; 3],
}

impl Default for EnvironmentLight {
    fn default() -> Self {
        Self { sky: [0.7, 0.78, 0.95], ground: [0.3, 0.26, 0.2], up: [0.0, 1.0, 0.0] }
    }
}

/// Settings of the screen-space GI pipeline. [`Config::validate`] checks each
/// field against its range and against the variants a registry generated.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Config {
    /// SSAO or SSDO. Default SSDO.
    pub method: Method,
    /// Samples per pixel: 10, 20, 30, 40 or 50 (multiples of the Halton
    /// period), and one the registry generated. Default 10.
    pub samples: u32,
    /// World-space radius of the sampled hemisphere (finite, > 0). Default 1.0.
    pub radius: f32,
    /// Minimum depth difference that counts as occlusion, as a fraction of
    /// the radius, [0, 1). Suppresses self-occlusion. Default 0.02.
    pub bias: f32,
    /// Compute resolution divisor: 1 (full), 2 (half) or 4 (quarter). Default 2.
    pub scale: u32,
    /// Bilateral filter kernel: 1 (off) or odd 3 to 9. Default 7.
    pub filter_kernel: u32,
    /// Joint bilateral upsampling kernel: 3 or 5 (unused at scale 1). Default 3.
    pub upsample_kernel: u32,
    /// Depth tolerance of the filter and upsampling, relative to the view
    /// distance (finite, > 0). Default 0.05.
    pub depth_sigma: f32,
    /// Exponent of the normal weight max(n·n₀, 0)^p (finite, ≥ 0). Default 16.
    pub normal_power: f32,
    /// Scale of SSDO's indirect bounce (finite, ≥ 0). Default 1.
    pub bounce_strength: f32,
    /// The environment light (SSDO samples it per direction; SSAO and the
    /// composite use its irradiance).
    pub environment: EnvironmentLight,
    /// Whether to run the composite into [`Pipeline::lighting`](crate::Pipeline::lighting);
    /// it needs the albedo and direct-light inputs. Default true.
    pub composite: bool,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            method: Method::Ssdo,
            samples: 10,
            radius: 1.0,
            bias: 0.02,
            scale: 2,
            filter_kernel: 7,
            upsample_kernel: 3,
            depth_sigma: 0.05,
            normal_power: 16.0,
            bounce_strength: 1.0,
            environment: EnvironmentLight::default(),
            composite: true,
        }
    }
}

fn invalid(field: &'static str, value: impl std::fmt::Display, expected: &str) -> Error {
    Error::InvalidConfig { field, value: value.to_string(), expected: expected.to_string() }
}

fn list<T: std::fmt::Display>(items: &[T]) -> String {
    let s: Vec<String> = items.iter().map(|i| i.to_string()).collect();
    if s.is_empty() {
        "none".to_string()
    } else {
        format!("[{}]", s.join(", "))
    }
}

impl Config {
    /// Checks every field's range, then that `registry` generated the variants
    /// this configuration runs.
    pub fn validate(&self, registry: &Registry) -> Result<(), Error> {
        if ![10, 20, 30, 40, 50].contains(&self.samples) {
            return Err(invalid("samples", self.samples, "10, 20, 30, 40 or 50"));
        }
        if !(self.radius.is_finite() && self.radius > 0.0) {
            return Err(invalid("radius", self.radius, "a finite world-space radius > 0"));
        }
        if !(self.bias >= 0.0 && self.bias < 1.0) {
            return Err(invalid("bias", self.bias, "a fraction of the radius in [0, 1)"));
        }
        if ![1, 2, 4].contains(&self.scale) {
            return Err(invalid("scale", self.scale, "1, 2 or 4"));
        }
        if !(self.filter_kernel == 1 || (3..=9).contains(&self.filter_kernel)) || self.filter_kernel.is_multiple_of(2) {
            return Err(invalid("filter_kernel", self.filter_kernel, "1 (off) or an odd kernel from 3 to 9"));
        }
        if ![3, 5].contains(&self.upsample_kernel) {
            return Err(invalid("upsample_kernel", self.upsample_kernel, "3 or 5"));
        }
        if !(self.depth_sigma.is_finite() && self.depth_sigma > 0.0) {
            return Err(invalid("depth_sigma", self.depth_sigma, "a finite value > 0"));
        }
        if !(self.normal_power.is_finite() && self.normal_power >= 0.0) {
            return Err(invalid("normal_power", self.normal_power, "a finite value >= 0"));
        }
        if !(self.bounce_strength.is_finite() && self.bounce_strength >= 0.0) {
            return Err(invalid("bounce_strength", self.bounce_strength, "a finite value >= 0"));
        }
        let env = &self.environment;
        if env.sky.iter().chain(&env.ground).any(|c| !(c.is_finite() && *c >= 0.0)) {
            return Err(invalid("environment", format!("{env:?}"), "finite, non-negative sky and ground radiance"));
        }
        let up2: f32 = env.up.iter().map(|c| c * c).sum();
        if !(up2.is_finite() && up2 > 0.0) {
            return Err(invalid("environment.up", format!("{:?}", env.up), "a finite, non-zero direction"));
        }

        let grid = &registry.grid;
        let not_in_grid =
            |field, value: u32, generated: String| Error::NotInGrid { field, value: value.to_string(), generated };
        if self.method != Method::None && !grid.methods.contains(&self.method) {
            return Err(Error::NotInGrid {
                field: "method",
                value: self.method.name().to_string(),
                generated: list(&grid.methods.iter().map(|m| m.name()).collect::<Vec<_>>()),
            });
        }
        if !grid.samples.contains(&self.samples) {
            return Err(not_in_grid("samples", self.samples, list(grid.samples)));
        }
        if !grid.scales.contains(&self.scale) {
            return Err(not_in_grid("scale", self.scale, list(grid.scales)));
        }
        if self.filter_kernel > 1 && !grid.filter_kernels.contains(&self.filter_kernel) {
            return Err(not_in_grid(
                "filter_kernel",
                self.filter_kernel,
                format!("{} and 1 (off)", list(grid.filter_kernels)),
            ));
        }
        if self.scale > 1 && !grid.upsample_kernels.contains(&self.upsample_kernel) {
            return Err(not_in_grid("upsample_kernel", self.upsample_kernel, list(grid.upsample_kernels)));
        }
        Ok(())
    }
}
