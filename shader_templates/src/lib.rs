//! The WGSL templates of ssgi's shader variants, and the Rust that the
//! generator (`ssgi-macros`, at compile time) and the runtime (`ssgi`) share,
//! so that what one generates is what the other asks for:
//!
//! - [`TEMPLATES`]: every template's text, baked in, so the macro never reads
//!   a user's directory;
//! - [`halton`]: the sample sets the variants bake in and the CPU reference reads;
//! - [`variant_key`]: the typed key of every variant;
//! - [`grid`]: what a `variants!` invocation asks for, and [`passes`]: each
//!   pass's declaration of the variants a grid makes of it;
//! - [`uniforms`]: the uniform structs, whose WGSL twins the generator checks;
//! - [`constants`]: the constants and ranges that the CPU side and the WGSL
//!   share, substituted into the templates through `//#param`.
//!
//! The directives the templates use are described in this crate's README.

#![warn(missing_docs)]

pub mod constants;
pub mod grid;
pub mod halton;
pub mod passes;
pub mod uniforms;
pub mod variant_key;

/// Every template: file name → WGSL text with `//#` directives, in name
/// order (every `*.wgsl` of this crate, listed by its build script).
pub const TEMPLATES: &[(&str, &str)] = include!(concat!(env!("OUT_DIR"), "/templates.rs"));

/// The text of template `name` (`"ssao.wgsl"`), if there is one.
pub fn template(name: &str) -> Option<&'static str> {
    TEMPLATES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}
