//! naga validation of a generated variant, and what the runtime needs to
//! know about it: its bindings and workgroup size.

use crate::template::Expanded;
use proc_macro2::TokenStream;
use quote::quote;

pub struct Reflection {
    pub workgroup_size: [u32; 3],
    /// `ssgi::registry::Binding` expressions, sorted by (group, binding).
    pub bindings: Vec<TokenStream>,
}

/// Where generated line `line` (1-based) came from: `file:line`, and the
/// line's text.
fn template_line(expanded: &Expanded, line: Option<u32>) -> (String, String) {
    let Some(l) = line.filter(|&l| l >= 1) else {
        return ("shader_templates (unknown line)".to_string(), String::new());
    };
    let text = expanded.source.lines().nth(l as usize - 1).unwrap_or("").trim().to_string();
    match expanded.origins.get(l as usize - 1) {
        Some(o) => (format!("{}:{}", o.file, o.line), text),
        None => ("shader_templates (unknown line)".to_string(), text),
    }
}

/// An error and its sources, one line each.
fn chain(e: &dyn std::error::Error) -> String {
    let mut out = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        out.push_str(&format!(": {s}"));
        source = s.source();
    }
    out
}

/// Parses and fully validates `expanded`, then reflects entry point `entry`.
pub fn validate(expanded: &Expanded, key: &str, entry: &str, stage: naga::ShaderStage) -> Result<Reflection, String> {
    let src = &expanded.source;
    let module = naga::front::wgsl::parse_str(src).map_err(|e| {
        let (at, text) = template_line(expanded, e.location(src).map(|l| l.line_number));
        format!("{at}: variant `{key}` does not parse: naga: {e}\n    {text}")
    })?;
    let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default())
        .validate(&module)
        .map_err(|e| {
            let (at, text) = template_line(expanded, e.location(src).map(|l| l.line_number));
            format!("{at}: variant `{key}` fails naga validation: {}\n    {text}", chain(&e))
        })?;
    let (index, ep) = module
        .entry_points
        .iter()
        .enumerate()
        .find(|(_, ep)| ep.name == entry && ep.stage == stage)
        .ok_or_else(|| format!("variant `{key}`: the template has no {stage:?} entry point `{entry}`"))?;
    let uses = info.get_entry_point(index);
    check_uniform_layouts(&module).map_err(|e| format!("variant `{key}`: {e}"))?;

    let bindings =
        reflect_bindings(&module, |handle| !uses[handle].is_empty()).map_err(|e| format!("variant `{key}`, {e}"))?;
    Ok(Reflection { workgroup_size: ep.workgroup_size, bindings })
}

/// The bindings of the globals that `used` keeps, as
/// `ssgi::registry::Binding` expressions sorted by (group, binding).
fn reflect_bindings(
    module: &naga::Module,
    used: impl Fn(naga::Handle<naga::GlobalVariable>) -> bool,
) -> Result<Vec<TokenStream>, String> {
    let mut bindings = Vec::new();
    for (handle, var) in module.global_variables.iter() {
        let (Some(binding), true) = (&var.binding, used(handle)) else {
            continue;
        };
        let name = var.name.clone().unwrap_or_default();
        let ty = binding_type(module, var).map_err(|e| format!("binding `{name}`: {e}"))?;
        bindings.push(((binding.group, binding.binding), name, ty));
    }
    bindings.sort_by_key(|b| b.0);
    Ok(bindings
        .into_iter()
        .map(|((group, binding), name, ty)| {
            quote! { ::ssgi::registry::Binding { group: #group, binding: #binding, name: #name, ty: #ty } }
        })
        .collect())
}

/// The prefix of every module-scope name in an app module.
const APP_PREFIX: &str = "ssgi_";

/// An app module (the in-app resolve, `Key::Ambient`) from its validated
/// template, whose entry point `entry` calls every function the app may
/// call: only what that entry point uses is kept, every module-scope name
/// (function, global, constant, type) gets the `ssgi_` prefix so that none
/// clashes with the app's own, and the entry point itself is removed. The
/// WGSL naga writes is parsed and validated once more, as the app's
/// shader compiler will see it, and its bindings are reflected from that.
pub fn app_module(expanded: &Expanded, key: &str, entry: &str) -> Result<(String, Reflection), String> {
    let fail = |what: &str, e: &dyn std::error::Error| format!("variant `{key}`: {what}: {}", chain(e));
    let mut module = naga::front::wgsl::parse_str(&expanded.source).map_err(|e| fail("does not parse", &e))?;
    naga::compact::compact(&mut module, naga::compact::KeepUnused::No);
    module.entry_points.retain(|ep| ep.name != entry);
    // The template's own `ssgi_` names are the module's interface: an internal
    // name that would become one of them is the template's error.
    let names: Vec<String> = module.functions.iter().filter_map(|(_, f)| f.name.clone()).collect();
    if let Some(clash) =
        names.iter().find(|n| !n.starts_with(APP_PREFIX) && names.contains(&format!("{APP_PREFIX}{n}")))
    {
        return Err(format!(
            "variant `{key}`: the internal function `{clash}` would be prefixed to `{APP_PREFIX}{clash}`, which the module already exports; rename one"
        ));
    }
    let prefixed = |name: &mut Option<String>| {
        if let Some(n) = name.as_mut().filter(|n| !n.starts_with(APP_PREFIX) && !n.starts_with("Ssgi")) {
            *n = format!("{APP_PREFIX}{n}");
        }
    };
    for (_, f) in module.functions.iter_mut() {
        prefixed(&mut f.name);
    }
    for (_, g) in module.global_variables.iter_mut() {
        prefixed(&mut g.name);
    }
    for (_, c) in module.constants.iter_mut() {
        prefixed(&mut c.name);
    }
    for (_, o) in module.overrides.iter_mut() {
        prefixed(&mut o.name);
    }
    // Types are interned: rebuild the arena with the new names.
    let mut types = naga::UniqueArena::new();
    for (_, ty) in module.types.iter() {
        let mut ty = ty.clone();
        prefixed(&mut ty.name);
        types.insert(ty, naga::Span::UNDEFINED);
    }
    module.types = types;
    let validator =
        || naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default());
    let info = validator().validate(&module).map_err(|e| fail("fails naga validation once prefixed", &e))?;
    let text = naga::back::wgsl::write_string(&module, &info, naga::back::wgsl::WriterFlags::empty())
        .map_err(|e| fail("naga cannot write it", &e))?;
    let written = naga::front::wgsl::parse_str(&text).map_err(|e| fail("its written WGSL does not parse", &e))?;
    validator().validate(&written).map_err(|e| fail("its written WGSL fails naga validation", &e))?;
    // naga's writer renames on a clash; the interface must keep its names.
    for name in names.iter().filter(|n| n.starts_with(APP_PREFIX)) {
        if !written.functions.iter().any(|(_, f)| f.name.as_deref() == Some(name.as_str())) {
            return Err(format!("variant `{key}`: the module's function `{name}` lost its name when written"));
        }
    }
    if let Some(name) = written
        .global_variables
        .iter()
        .find_map(|(_, g)| g.binding.as_ref().filter(|b| b.group != 0).and(g.name.clone()))
    {
        return Err(format!("variant `{key}`: binding `{name}` is not in group 0, where the app's group number goes"));
    }
    let bindings = reflect_bindings(&written, |_| true).map_err(|e| format!("variant `{key}`, {e}"))?;
    Ok((text, Reflection { workgroup_size: [0; 3], bindings }))
}

fn binding_type(module: &naga::Module, var: &naga::GlobalVariable) -> Result<TokenStream, String> {
    use naga::{AddressSpace, ImageClass, ImageDimension, StorageAccess, TypeInner};
    let bt = quote! { ::ssgi::registry::BindingType };
    Ok(match var.space {
        AddressSpace::Uniform => quote! { #bt::Uniform },
        AddressSpace::Storage { access } => {
            let read_only = !access.contains(StorageAccess::STORE);
            quote! { #bt::Storage { read_only: #read_only } }
        }
        AddressSpace::Handle => match module.types[var.ty].inner {
            TypeInner::Image { dim: ImageDimension::D2, arrayed: false, class } => match class {
                ImageClass::Sampled { kind: naga::ScalarKind::Float, multi: false } => quote! { #bt::Texture },
                ImageClass::Depth { multi: false } => quote! { #bt::DepthTexture },
                ImageClass::Storage { format, access } if !access.contains(StorageAccess::LOAD) => {
                    let format = match format {
                        naga::StorageFormat::R32Float => quote! { R32Float },
                        naga::StorageFormat::Rg32Float => quote! { Rg32Float },
                        naga::StorageFormat::Rgba16Float => quote! { Rgba16Float },
                        naga::StorageFormat::Rgba32Float => quote! { Rgba32Float },
                        naga::StorageFormat::Rgba8Unorm => quote! { Rgba8Unorm },
                        other => return Err(format!("storage format {other:?} is not one ssgi allocates")),
                    };
                    quote! { #bt::StorageTexture { format: ::ssgi::wgpu::TextureFormat::#format } }
                }
                other => return Err(format!("image class {other:?} is not supported")),
            },
            TypeInner::Sampler { comparison: false } => quote! { #bt::Sampler },
            TypeInner::Sampler { comparison: true } => quote! { #bt::ComparisonSampler },
            _ => return Err("only 2D textures and samplers are supported as handles".to_string()),
        },
        other => return Err(format!("address space {other:?} is not supported")),
    })
}

/// Checks each struct the runtime shares (`ssgi_templates::uniforms::LAYOUTS`)
/// against the module's struct of the same name: the same members, in the
/// same order, at the same offsets, and the same size.
fn check_uniform_layouts(module: &naga::Module) -> Result<(), String> {
    for (_, ty) in module.types.iter() {
        let (Some(name), naga::TypeInner::Struct { members, span }) = (&ty.name, &ty.inner) else {
            continue;
        };
        let Some(layout) = ssgi_templates::uniforms::LAYOUTS.iter().find(|l| l.name == name) else {
            continue;
        };
        let wgsl: Vec<(String, usize)> =
            members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset as usize)).collect();
        let rust: Vec<(String, usize)> = layout.members.iter().map(|&(n, o)| (n.to_string(), o)).collect();
        if wgsl != rust || *span as usize != layout.size {
            return Err(format!(
                "the WGSL struct `{name}` ({span} bytes: {}) does not match ssgi_templates::uniforms::{name} ({} bytes: {}); change both together",
                describe(&wgsl),
                layout.size,
                describe(&rust)
            ));
        }
    }
    Ok(())
}

fn describe(members: &[(String, usize)]) -> String {
    members.iter().map(|(n, o)| format!("{n}@{o}")).collect::<Vec<_>>().join(", ")
}
