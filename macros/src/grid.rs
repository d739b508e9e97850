//! The `variants!` grid: what the invocation asks for, checked against the
//! ranges each parameter allows.

use proc_macro2::Span;
use ssgi_templates::constants::{FILTER_KERNELS, SAMPLE_COUNTS, SCALES, TILE_SIZES, UPSAMPLE_KERNELS};
use ssgi_templates::variant_key::Estimator;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{bracketed, Ident, LitBool, LitInt, LitStr, Token};

/// A parsed and range-checked grid.
pub struct Grid {
    pub methods: Vec<String>,
    pub estimators: Vec<Estimator>,
    pub samples: Vec<u32>,
    pub filter_kernels: Vec<u32>,
    pub upsample_kernels: Vec<u32>,
    pub scales: Vec<u32>,
    pub tile_sizes: Vec<u32>,
    pub adaptive: bool,
    pub gbuffer: bool,
    /// Also generate the 2D filter (the separable x and y passes are the
    /// default filter), for comparison.
    pub filter_2d: bool,
    /// Also generate the generic variants (sample count, kernels and scale
    /// read from a uniform at run time), for comparison with the specialised ones.
    pub generic: bool,
    /// Also generate the texture fetch rate microbenchmark (for `ssgi bench`).
    pub fetch_rate: bool,
    /// Also generate temporal accumulation: the temporal pass, and the
    /// occlusion variants that take one subset of a larger set per frame.
    pub temporal: bool,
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

impl Parse for Grid {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let entries = Punctuated::<Entry, Token![,]>::parse_terminated(input)?;
        let mut grid = Grid {
            methods: Vec::new(),
            estimators: vec![Estimator::default()],
            samples: Vec::new(),
            filter_kernels: Vec::new(),
            upsample_kernels: Vec::new(),
            scales: vec![1],
            tile_sizes: vec![8],
            adaptive: false,
            gbuffer: false,
            filter_2d: false,
            generic: false,
            fetch_rate: false,
            temporal: false,
            template_dir: None,
        };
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
                        if s != "ssao" && s != "ssdo" {
                            return Err(syn::Error::new(m.span(), format!("unknown method `{s}`: expected `ssao` or `ssdo`")));
                        }
                        if grid.methods.contains(&s) {
                            return Err(syn::Error::new(m.span(), format!("`method` lists {s} twice")));
                        }
                        grid.methods.push(s);
                    }
                }
                "estimator" => {
                    let Value::Idents(items) = value else {
                        return Err(syn::Error::new(key.span(), "`estimator` takes a list of `point`, `thickness`, `reach`, `march`, `bitmask`"));
                    };
                    grid.estimators.clear();
                    for e in items {
                        let Some(estimator) = Estimator::from_name(&e.to_string()) else {
                            return Err(syn::Error::new(
                                e.span(),
                                format!("unknown estimator `{e}`: expected `point`, `thickness`, `reach`, `march` or `bitmask`"),
                            ));
                        };
                        if grid.estimators.contains(&estimator) {
                            return Err(syn::Error::new(e.span(), format!("`estimator` lists {e} twice")));
                        }
                        grid.estimators.push(estimator);
                    }
                    if grid.estimators.is_empty() {
                        return Err(syn::Error::new(key.span(), "`estimator` is empty: list `point`, `thickness`, `reach`, `march` or `bitmask`"));
                    }
                }
                "samples" => {
                    grid.samples = ints(
                        &key,
                        value,
                        &SAMPLE_COUNTS,
                        "sample counts are multiples of the Halton period 10, from 10 to 50",
                    )?
                }
                "filter_kernel" => {
                    grid.filter_kernels =
                        ints(&key, value, &FILTER_KERNELS, "filter kernels are odd, from 3 to 9 (1, no filter, needs no variant)")?
                }
                "upsample_kernel" => {
                    grid.upsample_kernels = ints(&key, value, &UPSAMPLE_KERNELS, "upsampling kernels are 2 (the bilinear footprint), 3 or 5")?
                }
                "scale" => grid.scales = ints(&key, value, &SCALES, "resolution scales are 1, 2 or 4 (full, 1/2, 1/4)")?,
                "tile_size" => grid.tile_sizes = ints(&key, value, &TILE_SIZES, "tile sizes are 8 or 16 pixels")?,
                "adaptive" => grid.adaptive = flag(&key, value)?,
                "gbuffer" => grid.gbuffer = flag(&key, value)?,
                "filter_2d" => grid.filter_2d = flag(&key, value)?,
                "generic" => grid.generic = flag(&key, value)?,
                "fetch_rate" => grid.fetch_rate = flag(&key, value)?,
                "temporal" => grid.temporal = flag(&key, value)?,
                "template_dir" => match value {
                    Value::Str(s) => grid.template_dir = Some((s.value(), s.span())),
                    _ => return Err(syn::Error::new(key.span(), "`template_dir` takes a string")),
                },
                _ => {
                    return Err(syn::Error::new(
                        key.span(),
                        format!(
                            "unknown grid key `{name}`: expected method, estimator, samples, filter_kernel, upsample_kernel, scale, tile_size, adaptive, gbuffer, filter_2d, generic, fetch_rate, temporal or template_dir"
                        ),
                    ))
                }
            }
        }
        if grid.methods.is_empty() {
            return Err(syn::Error::new(Span::call_site(), "the grid needs `method: [ssao, ssdo]` (one or both)"));
        }
        if grid.samples.is_empty() {
            return Err(syn::Error::new(
                Span::call_site(),
                "the grid needs `samples: [...]` (10 to 50, multiples of 10)",
            ));
        }
        if grid.scales.iter().any(|&s| s > 1) && grid.upsample_kernels.is_empty() {
            return Err(syn::Error::new(
                Span::call_site(),
                "a scale below full resolution needs `upsample_kernel: [3]` or `[3, 5]`",
            ));
        }
        if grid.adaptive && grid.samples.len() < 2 {
            return Err(syn::Error::new(Span::call_site(), "`adaptive: true` needs at least two sample counts"));
        }
        Ok(grid)
    }
}
