//! The `variants!` invocation parsed into its grid (ssgi-templates' `Grid`,
//! which the registry hands to the runtime), checked against the ranges each
//! parameter allows.

use proc_macro2::Span;
use ssgi_templates::constants::{
    BITMASK_STEPS, DEFAULT_BITMASK_STEPS, DEFAULT_MARCH_STEPS, FILTER_KERNELS, MARCH_STEPS, SAMPLE_COUNTS, SCALES,
    TILE_SIZES, UPSAMPLE_KERNELS,
};
use ssgi_templates::grid::Grid;
use ssgi_templates::variant_key::{Estimator, Method};
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{bracketed, Ident, LitBool, LitInt, LitStr, Token};

/// A parsed and range-checked invocation: the grid, and where templates
/// that replace the bundled ones are.
pub struct Invocation {
    pub grid: Grid,
    /// Directory (relative to the invoking source file) whose templates replace
    /// the bundled ones of the same name.
    pub template_dir: Option<(String, Span)>,
}

enum Value {
    Idents(Vec<Ident>),
    Ints(Vec<LitInt>),
    Bool(LitBool),
    Str(LitStr),
}

impl Parse for Value {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        if input.peek(LitBool) {
            return Ok(Value::Bool(input.parse()?));
        }
        if input.peek(LitStr) {
            return Ok(Value::Str(input.parse()?));
        }
        let content;
        bracketed!(content in input);
        if content.peek(LitInt) {
            let items = Punctuated::<LitInt, Token![,]>::parse_terminated(&content)?;
            Ok(Value::Ints(items.into_iter().collect()))
        } else {
            let items = Punctuated::<Ident, Token![,]>::parse_terminated(&content)?;
            Ok(Value::Idents(items.into_iter().collect()))
        }
    }
}

struct Entry {
    key: Ident,
    value: Value,
}

impl Parse for Entry {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let key = input.parse()?;
        input.parse::<Token![:]>()?;
        Ok(Entry { key, value: input.parse()? })
    }
}

fn ints(key: &Ident, value: Value, allowed: &[u32], rule: &str) -> syn::Result<Vec<u32>> {
    let Value::Ints(items) = value else {
        return Err(syn::Error::new(key.span(), format!("`{key}` takes a list of numbers: {rule}")));
    };
    let mut out = Vec::new();
    for item in items {
        let v: u32 = item.base10_parse()?;
        if !allowed.contains(&v) {
            return Err(syn::Error::new(item.span(), format!("`{key}: {v}` is out of range: {rule}")));
        }
        if out.contains(&v) {
            return Err(syn::Error::new(item.span(), format!("`{key}` lists {v} twice")));
        }
        out.push(v);
    }
    if out.is_empty() {
        return Err(syn::Error::new(key.span(), format!("`{key}` is empty: {rule}")));
    }
    out.sort_unstable();
    Ok(out)
}

fn flag(key: &Ident, value: Value) -> syn::Result<bool> {
    match value {
        Value::Bool(b) => Ok(b.value),
        _ => Err(syn::Error::new(key.span(), format!("`{key}` takes `true` or `false`"))),
    }
}

impl Parse for Invocation {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let entries = Punctuated::<Entry, Token![,]>::parse_terminated(input)?;
        let mut methods = Vec::new();
        let mut estimators = vec![Estimator::default()];
        let mut march_steps = vec![DEFAULT_MARCH_STEPS];
        let mut bitmask_steps = vec![DEFAULT_BITMASK_STEPS];
        let (mut samples, mut filter_kernels, mut upsample_kernels) = (Vec::new(), Vec::new(), Vec::new());
        let (mut scales, mut tile_sizes) = (vec![1], vec![8]);
        let [mut adaptive, mut gbuffer, mut filter_2d, mut generic, mut fetch_rate, mut temporal, mut bent_normals, mut back_faces] =
            [false; 8];
        let mut template_dir = None;
        let mut seen: Vec<String> = Vec::new();
        for Entry { key, value } in entries {
            let name = key.to_string();
            if seen.contains(&name) {
                return Err(syn::Error::new(key.span(), format!("`{name}` is given twice")));
            }
            seen.push(name.clone());
            match name.as_str() {
                "method" => {
                    let Value::Idents(items) = value else {
                        return Err(syn::Error::new(key.span(), "`method` takes a list of `ssao`, `ssdo`"));
                    };
                    for m in items {
                        let s = m.to_string();
                        let method = match s.as_str() {
                            "ssao" => Method::Ssao,
                            "ssdo" => Method::Ssdo,
                            _ => {
                                return Err(syn::Error::new(m.span(), format!("unknown method `{s}`: expected `ssao` or `ssdo`")))
                            }
                        };
                        if methods.contains(&method) {
                            return Err(syn::Error::new(m.span(), format!("`method` lists {s} twice")));
                        }
                        methods.push(method);
                    }
                }
                "estimator" => {
                    let Value::Idents(items) = value else {
                        return Err(syn::Error::new(key.span(), "`estimator` takes a list of `point`, `thickness`, `reach`, `march`, `bitmask`"));
                    };
                    estimators.clear();
                    for e in items {
                        let Some(estimator) = Estimator::from_name(&e.to_string()) else {
                            return Err(syn::Error::new(
                                e.span(),
                                format!("unknown estimator `{e}`: expected `point`, `thickness`, `reach`, `march` or `bitmask`"),
                            ));
                        };
                        if estimators.contains(&estimator) {
                            return Err(syn::Error::new(e.span(), format!("`estimator` lists {e} twice")));
                        }
                        estimators.push(estimator);
                    }
                    if estimators.is_empty() {
                        return Err(syn::Error::new(key.span(), "`estimator` is empty: list `point`, `thickness`, `reach`, `march` or `bitmask`"));
                    }
                }
                "march_steps" => {
                    march_steps = ints(&key, value, &MARCH_STEPS, "the march estimator takes 2, 4 or 8 steps per radius")?
                }
                "bitmask_steps" => {
                    bitmask_steps =
                        ints(&key, value, &BITMASK_STEPS, "the bitmask estimator takes 2, 3 or 6 steps per slice side")?
                }
                "samples" => {
                    samples = ints(
                        &key,
                        value,
                        &SAMPLE_COUNTS,
                        "sample counts are multiples of the Halton period 10, from 10 to 50",
                    )?
                }
                "filter_kernel" => {
                    filter_kernels =
                        ints(&key, value, &FILTER_KERNELS, "filter kernels are odd, from 3 to 9 (1, no filter, needs no variant)")?
                }
                "upsample_kernel" => {
                    upsample_kernels = ints(&key, value, &UPSAMPLE_KERNELS, "upsampling kernels are 2 (the bilinear footprint), 3 or 5")?
                }
                "scale" => scales = ints(&key, value, &SCALES, "resolution scales are 1, 2 or 4 (full, 1/2, 1/4)")?,
                "tile_size" => tile_sizes = ints(&key, value, &TILE_SIZES, "tile sizes are 8 or 16 pixels")?,
                "adaptive" => adaptive = flag(&key, value)?,
                "gbuffer" => gbuffer = flag(&key, value)?,
                "filter_2d" => filter_2d = flag(&key, value)?,
                "generic" => generic = flag(&key, value)?,
                "fetch_rate" => fetch_rate = flag(&key, value)?,
                "temporal" => temporal = flag(&key, value)?,
                "bent_normals" => bent_normals = flag(&key, value)?,
                "back_faces" => back_faces = flag(&key, value)?,
                "template_dir" => match value {
                    Value::Str(s) => template_dir = Some((s.value(), s.span())),
                    _ => return Err(syn::Error::new(key.span(), "`template_dir` takes a string")),
                },
                _ => {
                    return Err(syn::Error::new(
                        key.span(),
                        format!(
                            "unknown grid key `{name}`: expected method, estimator, march_steps, bitmask_steps, samples, filter_kernel, upsample_kernel, scale, tile_size, adaptive, gbuffer, filter_2d, generic, fetch_rate, temporal, bent_normals, back_faces or template_dir"
                        ),
                    ))
                }
            }
        }
        if methods.is_empty() {
            return Err(syn::Error::new(Span::call_site(), "the grid needs `method: [ssao, ssdo]` (one or both)"));
        }
        if samples.is_empty() {
            return Err(syn::Error::new(
                Span::call_site(),
                "the grid needs `samples: [...]` (10 to 50, multiples of 10)",
            ));
        }
        if scales.iter().any(|&s| s > 1) && upsample_kernels.is_empty() {
            return Err(syn::Error::new(
                Span::call_site(),
                "a scale below full resolution needs `upsample_kernel: [3]` or `[3, 5]`",
            ));
        }
        if adaptive && samples.len() < 2 {
            return Err(syn::Error::new(Span::call_site(), "`adaptive: true` needs at least two sample counts"));
        }
        if march_steps != [DEFAULT_MARCH_STEPS] && !estimators.contains(&Estimator::March) {
            return Err(syn::Error::new(Span::call_site(), "`march_steps` needs `march` in `estimator`"));
        }
        if bitmask_steps != [DEFAULT_BITMASK_STEPS] && !estimators.contains(&Estimator::Bitmask) {
            return Err(syn::Error::new(Span::call_site(), "`bitmask_steps` needs `bitmask` in `estimator`"));
        }
        let grid = Grid {
            methods: methods.into(),
            estimators: estimators.into(),
            march_steps: march_steps.into(),
            bitmask_steps: bitmask_steps.into(),
            samples: samples.into(),
            filter_kernels: filter_kernels.into(),
            upsample_kernels: upsample_kernels.into(),
            scales: scales.into(),
            tile_sizes: tile_sizes.into(),
            adaptive,
            gbuffer,
            filter_2d,
            generic,
            fetch_rate,
            temporal,
            bent_normals,
            back_faces,
        };
        Ok(Invocation { grid, template_dir })
    }
}
