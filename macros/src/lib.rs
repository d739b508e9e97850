//! `ssgi::variants!`: the compile-time generator of ssgi's shader variants.
//!
//! The WGSL templates come from the `ssgi-templates` crate (baked in there
//! with `include_str!`, so editing one rebuilds every user), specialised once per
//! variant the grid asks for, and validated by naga during expansion. A
//! variant that fails is a `compile_error!` naming the template line, the
//! variant key and naga's message. The expansion is a static
//! `ssgi::registry::Registry`.

mod grid;
mod passes;
mod reflect;
mod template;

use ssgi_templates::halton;
use ssgi_templates::variant_key::{Estimator, Key, Signal, Upsampling};

use proc_macro2::{Span, TokenStream};
use quote::quote;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Bundled templates, with those of `template_dir` taking precedence.
struct TemplateSet {
    /// File name → (text, path to show in messages).
    overrides: BTreeMap<String, (String, String)>,
}

impl template::Templates for TemplateSet {
    fn get(&self, name: &str) -> Option<(String, String)> {
        self.overrides
            .get(name)
            .cloned()
            .or_else(|| ssgi_templates::template(name).map(|t| (t.to_string(), format!("shader_templates/{name}"))))
    }
}

/// Generates the shader variants of a grid. Use it as `ssgi::variants!`: its
/// documentation there lists every key, its values and its default.
#[proc_macro]
pub fn variants(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    let grid = syn::parse_macro_input!(input as grid::Grid);
    match expand(&grid) {
        Ok(tokens) => tokens.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

type Overrides = BTreeMap<String, (String, String)>;

fn read_overrides(grid: &grid::Grid) -> syn::Result<(Overrides, Vec<PathBuf>)> {
    let mut overrides = BTreeMap::new();
    let mut tracked = Vec::new();
    let Some((dir, span)) = &grid.template_dir else {
        return Ok((overrides, tracked));
    };
    // Relative to the invoking source file, as include_str! is.
    let base = proc_macro::Span::call_site()
        .local_file()
        .and_then(|f| f.parent().map(|p| p.to_path_buf()))
        .unwrap_or_default();
    let given = PathBuf::from(dir);
    let dir = base.join(dir);
    let entries =
        std::fs::read_dir(&dir).map_err(|e| syn::Error::new(*span, format!("template_dir {}: {e}", dir.display())))?;
    for entry in entries.flatten() {
        let path = entry.path();
        if path.extension().is_some_and(|e| e == "wgsl") {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| syn::Error::new(*span, format!("{}: {e}", path.display())))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            let shown = given.join(&name).display().to_string();
            overrides.insert(name, (text, shown));
            tracked.push(std::fs::canonicalize(&path).unwrap_or(path));
        }
    }
    Ok((overrides, tracked))
}

fn expand(grid: &grid::Grid) -> syn::Result<TokenStream> {
    let (overrides, tracked) = read_overrides(grid)?;
    let templates = TemplateSet { overrides };
    let mut variants = Vec::new();
    for spec in passes::specs(grid) {
        let name = spec.key.to_string();
        let subs = template::Substitutions { flags: &spec.flags, params: &spec.params, samples: &spec.samples };
        let fail = |msg: String| syn::Error::new(Span::call_site(), msg);
        let expanded =
            template::expand(&templates, spec.template, &subs).map_err(|e| fail(format!("{e} (variant `{name}`)")))?;
        let mut r = reflect::validate(&expanded, &name, spec.entry_point, spec.stage).map_err(fail)?;
        let (mut wgsl, mut entry, mut stage) = (
            expanded.source.clone(),
            spec.entry_point,
            match spec.stage {
                naga::ShaderStage::Vertex => "Vertex",
                naga::ShaderStage::Fragment => "Fragment",
                _ => "Compute",
            },
        );
        // The in-app resolve is a module for the app's shader, not a pipeline of ssgi's own.
        if matches!(spec.key, Key::Ambient { .. }) {
            (wgsl, r) = reflect::app_module(&expanded, &name, spec.entry_point).map_err(fail)?;
            (entry, stage) = ("", "Module");
        }

        let key = key_tokens(spec.key);
        let template = spec.template;
        let stage = syn::Ident::new(stage, Span::call_site());
        let [wx, wy, wz] = r.workgroup_size;
        let bindings = &r.bindings;
        variants.push(quote! {
            ::ssgi::registry::Variant {
                key: #key,
                name: #name,
                template: #template,
                wgsl: #wgsl,
                entry_point: #entry,
                stage: ::ssgi::registry::Stage::#stage,
                workgroup_size: [#wx, #wy, #wz],
                bindings: &[#(#bindings),*],
            }
        });
    }

    let methods = grid.methods.iter().map(|m| {
        let ident = syn::Ident::new(if m == "ssao" { "Ssao" } else { "Ssdo" }, Span::call_site());
        quote! { ::ssgi::Method::#ident }
    });
    let estimators = grid.estimators.iter().map(|&e| estimator_tokens(e));
    let samples = &grid.samples;
    let filters = &grid.filter_kernels;
    let upsamples = &grid.upsample_kernels;
    let scales = &grid.scales;
    let tile_sizes = &grid.tile_sizes;
    let adaptive = grid.adaptive;
    let gbuffer = grid.gbuffer;
    let filter_2d = grid.filter_2d;
    let generic = grid.generic;
    let temporal = grid.temporal;
    let tracked = tracked.iter().map(|p| p.to_string_lossy().into_owned());
    Ok(quote! {
        {
            // Rebuild when an overriding template changes.
            #(const _: &[u8] = include_bytes!(#tracked);)*
            ::ssgi::registry::Registry {
                grid: ::ssgi::registry::Grid {
                    methods: &[#(#methods),*],
                    estimators: &[#(#estimators),*],
                    samples: &[#(#samples),*],
                    filter_kernels: &[#(#filters),*],
                    upsample_kernels: &[#(#upsamples),*],
                    scales: &[#(#scales),*],
                    tile_sizes: &[#(#tile_sizes),*],
                    adaptive: #adaptive,
                    gbuffer: #gbuffer,
                    filter_2d: #filter_2d,
                    generic: #generic,
                    temporal: #temporal,
                },
                variants: &[#(#variants),*],
            }
        }
    })
}

/// The tokens of an `ssgi::variant_key::Estimator`.
fn estimator_tokens(e: Estimator) -> TokenStream {
    let ident = syn::Ident::new(&format!("{e:?}"), Span::call_site());
    quote! { ::ssgi::variant_key::Estimator::#ident }
}

/// The tokens of `key` as an `ssgi::variant_key::Key` expression.
fn key_tokens(key: Key) -> TokenStream {
    let k = quote! { ::ssgi::variant_key };
    let opt = |v: Option<u32>| match v {
        Some(v) => quote! { ::core::option::Option::Some(#v) },
        None => quote! { ::core::option::Option::None },
    };
    let signal = |s: Signal| {
        let ident = syn::Ident::new(&format!("{s:?}"), Span::call_site());
        quote! { #k::Signal::#ident }
    };
    let upsampling = |u: Option<Upsampling>| match u {
        Some(Upsampling { kernel, scale }) => {
            quote! { ::core::option::Option::Some(#k::Upsampling { kernel: #kernel, scale: #scale }) }
        }
        None => quote! { ::core::option::Option::None },
    };
    match key {
        Key::ShadowVertex => quote! { #k::Key::ShadowVertex },
        Key::GbufferVertex => quote! { #k::Key::GbufferVertex },
        Key::GbufferFragment => quote! { #k::Key::GbufferFragment },
        Key::ClassifyLevels => quote! { #k::Key::ClassifyLevels },
        Key::Classify => quote! { #k::Key::Classify },
        Key::ClassifyArgs => quote! { #k::Key::ClassifyArgs },
        Key::Downsample { scale } => {
            let scale = opt(scale);
            quote! { #k::Key::Downsample { scale: #scale } }
        }
        Key::Importance { tile } => quote! { #k::Key::Importance { tile: #tile } },
        Key::Occlusion { signal: s, estimator, samples, tile, phase } => {
            let (s, e, samples) = (signal(s), estimator_tokens(estimator), opt(samples));
            quote! { #k::Key::Occlusion { signal: #s, estimator: #e, samples: #samples, tile: #tile, phase: #phase } }
        }
        Key::Temporal { signal: s, motion } => {
            let s = signal(s);
            quote! { #k::Key::Temporal { signal: #s, motion: #motion } }
        }
        Key::Filter { signal: s, kernel, axis } => {
            let (s, kernel) = (signal(s), opt(kernel));
            let axis = syn::Ident::new(&format!("{axis:?}"), Span::call_site());
            quote! { #k::Key::Filter { signal: #s, kernel: #kernel, axis: #k::Axis::#axis } }
        }
        Key::Upsample { signal: s, upsampling: u } => {
            let (s, u) = (signal(s), upsampling(u));
            quote! { #k::Key::Upsample { signal: #s, upsampling: #u } }
        }
        Key::Resolve { signal: s, upsampling: u } => {
            let (s, u) = (signal(s), upsampling(u));
            quote! { #k::Key::Resolve { signal: #s, upsampling: #u } }
        }
        Key::Ambient { signal: s, upsampling: u } => {
            let (s, u) = (signal(s), upsampling(u));
            quote! { #k::Key::Ambient { signal: #s, upsampling: #u } }
        }
        Key::Composite { signal: None } => quote! { #k::Key::Composite { signal: ::core::option::Option::None } },
        Key::Composite { signal: Some(s) } => {
            let s = signal(s);
            quote! { #k::Key::Composite { signal: ::core::option::Option::Some(#s) } }
        }
        Key::FetchRate { scattered, fetch } => quote! { #k::Key::FetchRate { scattered: #scattered, fetch: #fetch } },
    }
}
