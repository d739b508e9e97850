//! Translation of generated variants through naga's back ends, for users who
//! ship SPIR-V, MSL, HLSL or GLSL instead of WGSL.

use crate::Error;
use ssgi::registry::Variant;
use std::str::FromStr;

/// A shading language naga can write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Wgsl,
    Spv,
    Msl,
    Hlsl,
    Glsl,
}

impl Format {
    pub const ALL: [Format; 5] = [Format::Wgsl, Format::Spv, Format::Msl, Format::Hlsl, Format::Glsl];

    /// File extension, also the name on the command line.
    pub fn ext(self) -> &'static str {
        match self {
            Format::Wgsl => "wgsl",
            Format::Spv => "spv",
            Format::Msl => "msl",
            Format::Hlsl => "hlsl",
            Format::Glsl => "glsl",
        }
    }
}

impl FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Format::ALL
            .into_iter()
            .find(|f| f.ext() == s)
            .ok_or_else(|| format!("unknown format `{s}`: expected wgsl, spv, msl, hlsl or glsl"))
    }
}

/// Parses and validates a variant's WGSL (as the macro did at build time).
pub fn module(variant: &Variant) -> Result<(naga::Module, naga::valid::ModuleInfo), Error> {
    let fail = |message: String| Error::Translate { key: variant.name.to_string(), format: "naga IR".into(), message };
    let module = naga::front::wgsl::parse_str(variant.wgsl).map_err(|e| fail(e.emit_to_string(variant.wgsl)))?;
    let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default())
        .validate(&module)
        .map_err(|e| fail(e.emit_to_string(variant.wgsl)))?;
    Ok((module, info))
}

/// A variant parsed and validated once, to be written in several formats
/// (each parse of a large variant costs more than one of the writes).
pub struct Parsed<'a> {
    variant: &'a Variant,
    module: naga::Module,
    info: naga::valid::ModuleInfo,
}

impl<'a> Parsed<'a> {
    pub fn new(variant: &'a Variant) -> Result<Self, Error> {
        let (module, info) = module(variant)?;
        Ok(Self { variant, module, info })
    }

    /// The entry point written in `format`: text, or SPIR-V words as bytes.
    pub fn write(&self, format: Format) -> Result<Vec<u8>, Error> {
        let Self { variant, module, info } = self;
        let fail =
            |message: String| Error::Translate { key: variant.name.to_string(), format: format.ext().into(), message };
        let stage = match (format, naga_stage(variant.stage)) {
            (Format::Wgsl, _) => return Ok(variant.wgsl.as_bytes().to_vec()),
            (_, Some(stage)) => stage,
            (_, None) => {
                let why =
                    "an app module has no entry point to translate: it is WGSL that the app includes in its own shader";
                return Err(fail(why.into()));
            }
        };
        let entry = variant.entry_point.to_string();
        Ok(match format {
            Format::Wgsl => variant.wgsl.as_bytes().to_vec(),
            Format::Spv => {
                let options = naga::back::spv::Options { lang_version: (1, 3), ..Default::default() };
                let pipeline = naga::back::spv::PipelineOptions { shader_stage: stage, entry_point: entry };
                let words = naga::back::spv::write_vec(module, info, &options, Some(&pipeline))
                    .map_err(|e| fail(e.to_string()))?;
                bytemuck::cast_slice(&words).to_vec()
            }
            Format::Msl => {
                let options = naga::back::msl::Options { lang_version: (2, 1), ..Default::default() };
                let pipeline =
                    naga::back::msl::PipelineOptions { entry_point: Some((stage, entry)), ..Default::default() };
                let (text, _) = naga::back::msl::write_string(module, info, &options, &pipeline)
                    .map_err(|e| fail(e.to_string()))?;
                text.into_bytes()
            }
            Format::Hlsl => {
                let options = naga::back::hlsl::Options {
                    shader_model: naga::back::hlsl::ShaderModel::V6_0,
                    ..Default::default()
                };
                let pipeline = naga::back::hlsl::PipelineOptions { entry_point: Some((stage, entry)) };
                let mut text = String::new();
                naga::back::hlsl::Writer::new(&mut text, &options, &pipeline)
                    .write(module, info, None)
                    .map_err(|e| fail(e.to_string()))?;
                text.into_bytes()
            }
            Format::Glsl => {
                let options = naga::back::glsl::Options {
                    version: naga::back::glsl::Version::Desktop(450),
                    ..Default::default()
                };
                let pipeline =
                    naga::back::glsl::PipelineOptions { shader_stage: stage, entry_point: entry, multiview: None };
                let mut text = String::new();
                naga::back::glsl::Writer::new(
                    &mut text,
                    module,
                    info,
                    &options,
                    &pipeline,
                    naga::proc::BoundsCheckPolicies::default(),
                )
                .map_err(|e| fail(e.to_string()))?
                .write()
                .map_err(|e| fail(e.to_string()))?;
                text.into_bytes()
            }
        })
    }
}

/// The naga stage of a variant's entry point; `None` for an app module.
fn naga_stage(stage: ssgi::registry::Stage) -> Option<naga::ShaderStage> {
    match stage {
        ssgi::registry::Stage::Vertex => Some(naga::ShaderStage::Vertex),
        ssgi::registry::Stage::Fragment => Some(naga::ShaderStage::Fragment),
        ssgi::registry::Stage::Compute => Some(naga::ShaderStage::Compute),
        ssgi::registry::Stage::Module => None,
    }
}
