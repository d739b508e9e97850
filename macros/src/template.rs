//! The template preprocessor. Directives are WGSL line comments, so a template
//! read without substitutions is still WGSL (see shader_templates/README.md):
//!
//! - `//#include FILE` inlines another template;
//! - `//#if FLAG` (or `//#if !FLAG`), `//#else`, `//#endif` keep or drop lines
//!   by the variant's flags; a flag that no pass's declaration sets
//!   ([`known_flags`]) is an error;
//! - `const NAME: T = DEFAULT; //#param` takes the variant's value of NAME,
//!   or the shared constant NAME (`ssgi_templates::constants::WGSL`);
//! - `//#unroll COUNT` … `//#endunroll` repeats its body once per sample, each
//!   copy in its own block that redefines `SAMPLE` as that sample's literal;
//!   in a generic variant (flag `generic`) it is one loop over the uniform
//!   `generic.samples` instead (see generic.wgsl).

use std::collections::{BTreeMap, BTreeSet};
use std::sync::OnceLock;

/// The flags a template may test: those some pass's declaration sets
/// ([`ssgi_templates::passes::flags`]), found once.
fn known_flags() -> &'static BTreeSet<&'static str> {
    static FLAGS: OnceLock<BTreeSet<&'static str>> = OnceLock::new();
    FLAGS.get_or_init(ssgi_templates::passes::flags)
}

/// Where a generated line came from, for error messages.
#[derive(Clone, Debug)]
pub struct Origin {
    pub file: String,
    pub line: usize,
}

/// A generated WGSL module and the template line of each of its lines.
pub struct Expanded {
    pub source: String,
    pub origins: Vec<Origin>,
}

/// What a variant substitutes into its template.
pub struct Substitutions<'a> {
    pub flags: &'a [&'a str],
    pub params: &'a BTreeMap<&'static str, String>,
    /// The literal of each sample, for `//#unroll`.
    pub samples: &'a [String],
}

/// Template sources by file name.
pub trait Templates {
    /// The template's text and the path to name in messages.
    fn get(&self, name: &str) -> Option<(String, String)>;
}

fn error(origin: &Origin, msg: impl std::fmt::Display) -> String {
    format!("{}:{}: {}", origin.file, origin.line, msg)
}

/// Reads `file` with its includes, as lines with their origins.
fn read_lines(
    templates: &dyn Templates,
    file: &str,
    depth: usize,
    out: &mut Vec<(String, Origin)>,
) -> Result<(), String> {
    let (text, path) = templates.get(file).ok_or_else(|| format!("shader_templates/{file}: no such template"))?;
    for (i, line) in text.lines().enumerate() {
        let origin = Origin { file: path.clone(), line: i + 1 };
        if let Some(rest) = line.trim().strip_prefix("//#include ") {
            if depth > 8 {
                return Err(error(&origin, "includes nest more than 8 deep"));
            }
            read_lines(templates, rest.trim(), depth + 1, out).map_err(|e| error(&origin, e))?;
        } else {
            out.push((line.to_string(), origin));
        }
    }
    Ok(())
}

/// Expands template `file` for one variant.
pub fn expand(templates: &dyn Templates, file: &str, subs: &Substitutions) -> Result<Expanded, String> {
    let mut lines = Vec::new();
    read_lines(templates, file, 0, &mut lines)?;

    let mut out = Expanded { source: String::new(), origins: Vec::new() };
    let push = |out: &mut Expanded, text: &str, origin: &Origin| {
        out.source.push_str(text);
        out.source.push('\n');
        out.origins.push(origin.clone());
    };
    // Stack of (keeping this branch, an enclosing branch is dropped, opened at).
    let mut conditions: Vec<(bool, bool, Origin)> = Vec::new();
    let mut unroll: Option<(Vec<(String, Origin)>, Origin)> = None;
    let mut used_params: Vec<&str> = Vec::new();
    for (line, origin) in &lines {
        let trimmed = line.trim();
        if let Some(flag) = trimmed.strip_prefix("//#if ") {
            // `//#if FLAG` or `//#if !FLAG`; a flag no variant sets is a typo.
            let (negated, flag) = match flag.trim().strip_prefix('!') {
                Some(f) => (true, f.trim()),
                None => (false, flag.trim()),
            };
            if !known_flags().contains(flag) {
                let known: Vec<_> = known_flags().iter().copied().collect();
                return Err(error(
                    origin,
                    format!("unknown flag `{flag}`: no pass's declaration sets it (flags: {})", known.join(", ")),
                ));
            }
            let outer_dropped = conditions.iter().any(|(keep, dropped, _)| !keep || *dropped);
            conditions.push((subs.flags.contains(&flag) != negated, outer_dropped, origin.clone()));
            continue;
        }
        if trimmed == "//#else" {
            let top = conditions.last_mut().ok_or_else(|| error(origin, "`//#else` without `//#if`"))?;
            top.0 = !top.0;
            continue;
        }
        if trimmed == "//#endif" {
            conditions.pop().ok_or_else(|| error(origin, "`//#endif` without `//#if`"))?;
            continue;
        }
        if conditions.iter().any(|(keep, dropped, _)| !keep || *dropped) {
            continue;
        }
        if let Some(count) = trimmed.strip_prefix("//#unroll ") {
            if unroll.is_some() {
                return Err(error(origin, "`//#unroll` blocks do not nest"));
            }
            if count.trim() != "SAMPLE_COUNT" {
                return Err(error(origin, "`//#unroll` repeats over SAMPLE_COUNT only"));
            }
            unroll = Some((Vec::new(), origin.clone()));
            continue;
        }
        if trimmed == "//#endunroll" {
            let (body, _) = unroll.take().ok_or_else(|| error(origin, "`//#endunroll` without `//#unroll`"))?;
            if subs.flags.contains(&"generic") {
                // The generic variant: one loop over the sample set in the uniform.
                push(
                    &mut out,
                    "    for (var sample_index = 0u; sample_index < SAMPLE_COUNT; sample_index++) {",
                    origin,
                );
                push(&mut out, "    let SAMPLE = generic.samples[sample_index];", origin);
                for (text, o) in &body {
                    push(&mut out, text, o);
                }
                push(&mut out, "    }", origin);
                continue;
            }
            if subs.samples.is_empty() {
                return Err(error(origin, "`//#unroll` in a pass that has no sample set"));
            }
            for (i, sample) in subs.samples.iter().enumerate() {
                push(&mut out, &format!("    {{ // sample {i}"), origin);
                push(&mut out, &format!("    let SAMPLE = {sample};"), origin);
                for (text, o) in &body {
                    push(&mut out, text, o);
                }
                push(&mut out, "    }", origin);
            }
            continue;
        }
        if let Some((body, _)) = unroll.as_mut() {
            body.push((line.clone(), origin.clone()));
            continue;
        }
        if trimmed.ends_with("//#param") {
            let (name, value) = substitute_param(line, subs.params).map_err(|e| error(origin, e))?;
            used_params.push(name);
            push(&mut out, &value, origin);
            continue;
        }
        if trimmed.starts_with("//#") {
            return Err(error(origin, format!("unknown directive `{trimmed}`")));
        }
        push(&mut out, line, origin);
    }
    if let Some((_, _, origin)) = conditions.last() {
        return Err(error(origin, "`//#if` without `//#endif`"));
    }
    if let Some((_, origin)) = unroll {
        return Err(error(&origin, "`//#unroll` without `//#endunroll`"));
    }
    for name in subs.params.keys() {
        if !used_params.contains(name) {
            return Err(format!("shader_templates/{file}: the variant sets `{name}`, which the template does not declare with `//#param`"));
        }
    }
    Ok(out)
}

/// Rewrites `const NAME: T = DEFAULT; //#param` with the variant's value.
fn substitute_param(line: &str, params: &BTreeMap<&'static str, String>) -> Result<(&'static str, String), String> {
    let decl = line.trim().strip_prefix("const ").ok_or("`//#param` marks a `const NAME: T = VALUE;` line")?;
    let name = decl.split(|c: char| c == ':' || c == '=' || c.is_whitespace()).next().unwrap_or("");
    let eq = line.find('=').ok_or("`//#param` line has no `=`")?;
    if let Some((key, value)) = params.get_key_value(name) {
        return Ok((*key, format!("{}= {value};", &line[..eq])));
    }
    // A constant the CPU side shares: the same value in every variant.
    let (key, value) = ssgi_templates::constants::WGSL
        .iter()
        .find(|(n, _)| *n == name)
        .ok_or_else(|| format!("the template declares `//#param {name}`, which this pass does not set"))?;
    Ok((*key, format!("{}= {value}u;", &line[..eq])))
}
