//! `ssgi::variants!`: the compile-time generator of ssgi's shader variants.
//!
//! The WGSL templates come from the `ssgi-templates` crate (baked in there
//! with `include_str!`, so editing one rebuilds every user), specialised once per
//! variant the grid asks for, and validated by naga during expansion. A
//! variant that fails is a `compile_error!` naming the template line, the
//! variant key and naga's message. The expansion is a static
//! `ssgi::registry::Registry`.

mod grid;
mod reflect;
mod template;

use ssgi_templates::grid::Grid;
use ssgi_templates::passes::{self, Stage};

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
    let invocation = syn::parse_macro_input!(input as grid::Invocation);
    match expand(&invocation) {
        Ok(tokens) => tokens.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

type Overrides = BTreeMap<String, (String, String)>;

fn read_overrides(invocation: &grid::Invocation) -> syn::Result<(Overrides, Vec<PathBuf>)> {
    let mut overrides = BTreeMap::new();
    let mut tracked = Vec::new();
    let Some((dir, span)) = &invocation.template_dir else {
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

fn expand(invocation: &grid::Invocation) -> syn::Result<TokenStream> {
    let (overrides, tracked) = read_overrides(invocation)?;
    let templates = TemplateSet { overrides };
    let mut variants = Vec::new();
    for spec in passes::variants(&invocation.grid) {
        let name = spec.key.to_string();
        let subs = template::Substitutions { flags: &spec.flags, params: &spec.params, samples: &spec.samples };
        let fail = |msg: String| syn::Error::new(Span::call_site(), msg);
        let expanded =
            template::expand(&templates, spec.template, &subs).map_err(|e| fail(format!("{e} (variant `{name}`)")))?;
        // A module for the app's shader, not a pipeline of ssgi's own: validated
        // through its fragment entry point, which it then loses.
        let (wgsl, r, entry) = if spec.stage == Stage::Module {
            reflect::validate(&expanded, &name, spec.entry_point, naga::ShaderStage::Fragment).map_err(fail)?;
            let (wgsl, r) = reflect::app_module(&expanded, &name, spec.entry_point).map_err(fail)?;
            (wgsl, r, "")
        } else {
            let stage = match spec.stage {
                Stage::Vertex => naga::ShaderStage::Vertex,
                Stage::Fragment => naga::ShaderStage::Fragment,
                Stage::Compute | Stage::Module => naga::ShaderStage::Compute,
            };
            let r = reflect::validate(&expanded, &name, spec.entry_point, stage).map_err(fail)?;
            (expanded.source.clone(), r, spec.entry_point)
        };

        let key = debug_tokens(&spec.key)?;
        let stage = debug_tokens(&spec.stage)?;
        let template = spec.template;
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

    let grid = grid_tokens(&invocation.grid)?;
    let tracked = tracked.iter().map(|p| p.to_string_lossy().into_owned());
    Ok(quote! {
        {
            // Rebuild when an overriding template changes.
            #(const _: &[u8] = include_bytes!(#tracked);)*
            // The keys' enums, for the keys written as their Debug output.
            #[allow(unused_imports)]
            use ::ssgi::variant_key::{Axis::*, Estimator::*, Key::*, Signal::*, Upsampling};
            ::ssgi::registry::Registry::new(#grid, &[#(#variants),*])
        }
    })
}

/// `value` as the tokens of its `Debug` output: for the keys, a Rust
/// expression once the variants of their enums are in scope (derived, so a
/// new field or variant needs nothing here).
fn debug_tokens(value: &impl std::fmt::Debug) -> syn::Result<TokenStream> {
    format!("{value:?}").parse().map_err(|e| syn::Error::new(Span::call_site(), format!("{value:?}: {e}")))
}

/// The tokens of the grid as a `static` `ssgi::registry::Grid`.
fn grid_tokens(grid: &Grid) -> syn::Result<TokenStream> {
    let rust = grid.to_rust();
    let grid: TokenStream = rust.parse().map_err(|e| syn::Error::new(Span::call_site(), format!("{rust}: {e}")))?;
    Ok(quote! {
        {
            use ::ssgi::registry::Grid;
            use ::ssgi::variant_key::{Estimator, Method};
            use ::std::borrow::Cow;
            #grid
        }
    })
}
