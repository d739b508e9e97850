//! Lists every template (each `*.wgsl` beside this crate's manifest) for
//! `TEMPLATES`, each baked in by `include_str!`: a new template needs no
//! registration, and the crate ships the list its package holds.

use std::fmt::Write;
use std::path::PathBuf;
use std::{env, fs, io};

fn main() -> io::Result<()> {
    let var =
        |name: &str| env::var_os(name).map(PathBuf::from).ok_or_else(|| io::Error::other(format!("{name} unset")));
    let dir = var("CARGO_MANIFEST_DIR")?;
    let mut names = Vec::new();
    for entry in fs::read_dir(&dir)? {
        let name = entry?.file_name().into_string().map_err(|n| io::Error::other(format!("{n:?}: not UTF-8")))?;
        if name.ends_with(".wgsl") {
            names.push(name);
        }
    }
    names.sort();
    let mut list = String::from("&[\n");
    for name in &names {
        let _ = writeln!(list, "    ({name:?}, include_str!({:?})),", dir.join(name));
    }
    list.push(']');
    fs::write(var("OUT_DIR")?.join("templates.rs"), list)?;
    // A directory: cargo reruns this when anything in it changes.
    println!("cargo::rerun-if-changed=.");
    Ok(())
}
