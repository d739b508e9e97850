//! What a variant's typed key is made of: the method, its signal layout,
//! the estimator, the filter's axis, the upsampling. The key itself, one
//! variant per pass, is declared with the passes ([`Key`], in
//! [`passes`](crate::passes)), and shared by the generator (`ssgi-macros`),
//! which makes one variant per key, and the runtime, which asks the registry
//! for the key a configuration needs: what one generates is what the other
//! finds.

pub use crate::passes::{Key, PassKind};
use std::fmt;

/// Which screen-space method computes the ambient term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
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

/// How a method's signal travels from the occlusion pass to the lighting.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Signal {
    /// SSAO's visibility.
    Ssao,
    /// SSDO's environment term and bounce, separate (for apps that want them
    /// at full resolution).
    Ssdo,
    /// SSDO's environment and bounce summed into one signal: only the
    /// lighting can be made from it, so it has no separate upsampling.
    SsdoSummed,
    /// SSAO's visibility and its bent normal packed in one rgba16float
    /// signal: r the visibility, gba the bent normal (see [`Signal::bent`]).
    SsaoBent,
    /// SSDO's environment and bounce apart, and the bent normal as a third
    /// signal (rgba16float: r the open fraction, gba the bent normal; at a
    /// reduced scale, between the passes, r its component along the texel's
    /// normal and gba its tangential part, summed as they are).
    SsdoBent,
}

impl Signal {
    /// The name in variant keys.
    pub fn name(self) -> &'static str {
        match self {
            Signal::Ssao => "ssao",
            Signal::Ssdo => "ssdo",
            Signal::SsdoSummed => "ssdo_ambient",
            Signal::SsaoBent => "ssao_bent",
            Signal::SsdoBent => "ssdo_bent",
        }
    }

    /// The method whose signal it is.
    pub fn method(self) -> Method {
        match self {
            Signal::Ssao | Signal::SsaoBent => Method::Ssao,
            Signal::Ssdo | Signal::SsdoSummed | Signal::SsdoBent => Method::Ssdo,
        }
    }

    /// Whether it carries the bent normal: the cosine-weighted mean of the
    /// open sample directions (world space, length at most the visibility),
    /// which the filter and upsampling average relative to each texel's
    /// normal. SSAO packs it with its visibility; SSDO carries it as a third
    /// texture ([`Signal::bent_texture`]).
    pub fn bent(self) -> bool {
        matches!(self, Signal::SsaoBent | Signal::SsdoBent)
    }

    /// Whether the bent normal is a texture of its own (SSDO's), not packed
    /// into the signal (SSAO's).
    pub fn bent_texture(self) -> bool {
        self == Signal::SsdoBent
    }

    /// The same layout without the bent normal.
    pub fn without_bent(self) -> Signal {
        match self {
            Signal::SsaoBent => Signal::Ssao,
            Signal::SsdoBent => Signal::Ssdo,
            other => other,
        }
    }

    /// The template flags of the occlusion pass.
    pub fn occlusion_flags(self) -> &'static [&'static str] {
        match self {
            Signal::Ssao => &["ssao"],
            Signal::Ssdo => &["ssdo"],
            Signal::SsdoSummed => &["ssdo", "ambient"],
            Signal::SsaoBent => &["ssao", "bent"],
            Signal::SsdoBent => &["ssdo", "bent"],
        }
    }

    /// The template flags of the passes after it (filter, upsampling, composite).
    pub fn stage_flags(self) -> &'static [&'static str] {
        match self {
            Signal::Ssao => &["ssao"],
            Signal::Ssdo => &["ssdo"],
            Signal::SsdoSummed => &["ambient"],
            Signal::SsaoBent => &["packed", "bent"],
            Signal::SsdoBent => &["ssdo", "bent"],
        }
    }
}

/// How the occlusion pass decides that a sample's direction is blocked
/// (see docs/estimators.md in the repository). Each is its own variant, unrolled. The
/// default, `March`, is what `ssgi bench --estimators` chose: the lowest
/// error to the ray-traced truth on every scene, within 1.3× the paper's
/// occlusion time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "lowercase"))]
pub enum Estimator {
    /// The paper's test: the sample point lies behind the depth buffer (by
    /// more than the bias), faded out beyond the radius.
    Point,
    /// The point test, counted only within an assumed thickness behind the
    /// visible surface (`thickness` × radius), fading out over a second
    /// thickness: a point farther behind is taken to be in free space behind
    /// the surface.
    Thickness,
    /// The point test, counted only when the visible surface that hides the
    /// sample point lies within the sample's reach of the pixel (fading out
    /// to twice that distance): an occluder nearer to the pixel than the
    /// sample point most likely crosses the segment to it, one farther away
    /// (in front, towards the camera) most likely does not.
    Reach,
    /// The ray test the ground truth makes, against a depth buffer of
    /// assumed thickness: points along the segment from the pixel to the
    /// sample point, at most radius / steps apart (2, 4 or 8 steps per
    /// radius, [`MARCH_STEPS`](crate::constants::MARCH_STEPS), a variant
    /// each) and the sample point last, each tested as `Thickness` tests its
    /// point; the segment is blocked if any is. A segment shorter than one
    /// step tests its sample point alone ([`Estimator::depth_fetches`]).
    #[default]
    March,
    /// The visibility bitmask (Therrien, Levesque and Gilet 2023): in place
    /// of the Halton segments, [`Estimator::bitmask_slices`] planes through
    /// the pixel's eye ray, each marched 2, 3 or 6 steps on either side
    /// ([`BITMASK_STEPS`](crate::constants::BITMASK_STEPS), a variant each);
    /// each depth sample occupies the sectors, of 32 across the
    /// slice's half circle above the surface, between its front and its
    /// back (`thickness` × radius behind), and the mask is read with the
    /// sectors' cosine weights. SSDO's bounce comes from the sectors each
    /// sample newly occupies. Each slice reaches its own fraction of the
    /// radius in [0.1, 1), as each of the truth's rays does.
    Bitmask,
}

impl Estimator {
    /// Every estimator, in the grid's order.
    pub const ALL: [Estimator; 5] =
        [Estimator::Point, Estimator::Thickness, Estimator::Reach, Estimator::March, Estimator::Bitmask];

    /// The name in grids, the command line and results.
    pub fn name(self) -> &'static str {
        match self {
            Estimator::Point => "point",
            Estimator::Thickness => "thickness",
            Estimator::Reach => "reach",
            Estimator::March => "march",
            Estimator::Bitmask => "bitmask",
        }
    }

    /// Whether it reads the `thickness` setting, and so takes each
    /// occluder's own thickness from a back-face layer where one is given.
    pub fn uses_thickness(self) -> bool {
        matches!(self, Estimator::Thickness | Estimator::March | Estimator::Bitmask)
    }

    /// Depth fetches for a sample whose segment is `reach` × the radius long
    /// (a [`HemisphereSample`](crate::halton::HemisphereSample)'s `radius`):
    /// march steps by at most radius / `march_steps`, the others test the
    /// sample point alone. estimator.wgsl computes the same count.
    /// The bitmask has no segments: see [`Estimator::pixel_depth_fetches`].
    pub fn depth_fetches(self, reach: f32, march_steps: u32) -> u32 {
        match self {
            Estimator::March => ((reach * march_steps as f32).ceil() as u32).max(1),
            _ => 1,
        }
    }

    /// Depth fetches of one pixel at `samples` samples, at most (an
    /// off-screen step fetches nothing), `steps` its key's
    /// ([`Estimator::key_steps`]): the Halton set's segments, or the
    /// bitmask's slices × 2 × steps.
    pub fn pixel_depth_fetches(self, samples: u32, steps: u32) -> u32 {
        match self {
            Estimator::Bitmask => Estimator::bitmask_slices(samples, steps) * 2 * steps,
            _ => crate::halton::hemisphere_samples(samples).iter().map(|s| self.depth_fetches(s.radius, steps)).sum(),
        }
    }

    /// The step count a variant of this estimator bakes in: `march_steps`
    /// (per radius) for march, `bitmask_steps` (per slice side) for the
    /// bitmask, 0 for the others (they take no steps), so that a key never
    /// differs by a setting its shader ignores.
    pub fn key_steps(self, march_steps: u32, bitmask_steps: u32) -> u32 {
        match self {
            Estimator::March => march_steps,
            Estimator::Bitmask => bitmask_steps,
            _ => 0,
        }
    }

    /// The bitmask's slices at `samples` samples and `steps` steps a side:
    /// as many depth fetches, rounded, at 2 × steps a slice (at the default
    /// 6: 10 → 1, 20 → 2, 30 → 3, 40 → 3, 50 → 4; at Bevy's 3: 20 → 3, its
    /// High preset). estimator.wgsl computes the same count.
    pub fn bitmask_slices(samples: u32, steps: u32) -> u32 {
        ((samples + steps) / (2 * steps)).max(1)
    }

    /// Whether its variants bake the Halton set (and so the temporal
    /// subsets): every estimator but the bitmask.
    pub fn uses_halton_set(self) -> bool {
        self != Estimator::Bitmask
    }

    /// The estimator of a name.
    pub fn from_name(name: &str) -> Option<Estimator> {
        Estimator::ALL.into_iter().find(|e| e.name() == name)
    }

    /// The template flag (`//#if march`, …).
    pub fn flag(self) -> &'static str {
        self.name()
    }

    /// Suffix of variant names: none for the default.
    pub(crate) fn suffix(self) -> &'static str {
        match self {
            Estimator::Point => "_point",
            Estimator::Thickness => "_thick",
            Estimator::Reach => "_reach",
            Estimator::March => "",
            Estimator::Bitmask => "_bitmask",
        }
    }
}

impl fmt::Display for Estimator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Estimator {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Estimator::from_name(s).ok_or_else(|| format!("`{s}`: expected point, thickness, reach, march or bitmask"))
    }
}

/// Which pass of the bilateral filter: the separable x and y passes (the
/// filter) or the 2D kernel (for comparison).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Horizontal pass of the separable filter.
    X,
    /// Vertical pass of the separable filter.
    Y,
    /// The whole 2D kernel in one pass.
    Both,
}

impl Axis {
    /// The template's `AXIS` constant.
    pub fn index(self) -> u32 {
        self as u32
    }

    pub(crate) fn suffix(self) -> &'static str {
        match self {
            Axis::X => "_x",
            Axis::Y => "_y",
            Axis::Both => "",
        }
    }
}

/// A joint bilateral upsampling's specialisation: kernel edge and scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Upsampling {
    /// Kernel edge at the compute resolution (2, the bilinear footprint; 3 or 5).
    pub kernel: u32,
    /// The compute resolution is 1/scale of the frame (2 or 4).
    pub scale: u32,
}
