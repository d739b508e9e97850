//! The `variants!` invocation parsed into its grid (ssgi-templates' `Grid`,
//! which the registry hands to the runtime, and which knows each key's
//! range): this module reads the tokens and points each error at its own.

use proc_macro2::Span;
use ssgi_templates::grid::{self, Grid};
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

impl Value {
    /// Where each item of a list stands, for errors about one item.
    fn item_spans(&self) -> Vec<Span> {
        match self {
            Value::Idents(items) => items.iter().map(Ident::span).collect(),
            Value::Ints(items) => items.iter().map(LitInt::span).collect(),
            Value::Bool(_) | Value::Str(_) => Vec::new(),
        }
    }

    fn into_grid_value(self) -> syn::Result<grid::Value> {
        Ok(match self {
            Value::Idents(items) => grid::Value::Names(items.iter().map(Ident::to_string).collect()),
            Value::Ints(items) => {
                grid::Value::Numbers(items.iter().map(LitInt::base10_parse).collect::<syn::Result<_>>()?)
            }
            Value::Bool(b) => grid::Value::Switch(b.value),
            Value::Str(s) => grid::Value::Text(s.value()),
        })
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

impl Parse for Invocation {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let entries = Punctuated::<Entry, Token![,]>::parse_terminated(input)?;
        let mut grid = Grid::empty();
        let mut template_dir = None;
        let mut seen: Vec<String> = Vec::new();
        for Entry { key, value } in entries {
            let name = key.to_string();
            if seen.contains(&name) {
                return Err(syn::Error::new(key.span(), format!("`{name}` is given twice")));
            }
            seen.push(name.clone());
            if name == "template_dir" {
                let Value::Str(dir) = value else {
                    return Err(syn::Error::new(key.span(), "`template_dir` takes a string"));
                };
                template_dir = Some((dir.value(), dir.span()));
                continue;
            }
            if !Grid::KEYS.contains(&name.as_str()) {
                let keys = Grid::KEYS.join(", ");
                return Err(syn::Error::new(
                    key.span(),
                    format!("unknown grid key `{name}`: expected {keys} or template_dir"),
                ));
            }
            let spans = value.item_spans();
            grid.set(&name, value.into_grid_value()?).map_err(|e| {
                let span = e.item.and_then(|i| spans.get(i).copied()).unwrap_or(key.span());
                syn::Error::new(span, e.message)
            })?;
        }
        grid.check().map_err(|message| syn::Error::new(Span::call_site(), message))?;
        Ok(Invocation { grid, template_dir })
    }
}
