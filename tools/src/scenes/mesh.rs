//! OBJ loading (plain or gzipped) into one indexed triangle mesh, robust to
//! the defects of real scans: missing normals, degenerate and duplicate
//! triangles (the dragon's back-to-back slivers), missing material files.

use crate::Error;
use glam::Vec3;
use std::collections::HashSet;
use std::io::Read;
use std::path::Path;

/// An indexed triangle mesh with per-vertex normals and albedo.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub albedo: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
    pub report: LoadReport,
}

/// What loading found and repaired.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct LoadReport {
    /// Triangles in the file (after triangulation).
    pub faces_in_file: usize,
    /// Zero-area triangles, or triangles repeating a vertex, dropped.
    pub degenerate_removed: usize,
    /// Triangles on the same three vertices as an earlier one (either
    /// winding), dropped.
    pub duplicates_removed: usize,
    /// Vertex normals were computed (the file had none).
    pub normals_computed: bool,
    /// Problems that did not stop loading (a missing MTL file, say).
    pub warnings: Vec<String>,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Axis-aligned bounds (min, max).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.positions.iter().fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| {
            let p = Vec3::from(*p);
            (lo.min(p), hi.max(p))
        })
    }

    /// Appends `other`, offsetting its indices.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        self.positions.extend(&other.positions);
        self.normals.extend(&other.normals);
        self.albedo.extend(&other.albedo);
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }
}

const DEFAULT_ALBEDO: [f32; 3] = [0.75, 0.75, 0.75];

/// Loads an `.obj` or `.obj.gz` file. Materials are read from the MTL files
/// it names, next to it; when one is missing, its surfaces get a grey albedo
/// and the report says so.
pub fn load_obj(path: &Path) -> Result<Mesh, Error> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    let text = if path.extension().is_some_and(|e| e == "gz") {
        let mut out = Vec::new();
        flate2::read::GzDecoder::new(&bytes[..])
            .read_to_end(&mut out)
            .map_err(|e| Error::Mesh { path: path.to_path_buf(), message: format!("not a valid gzip file: {e}") })?;
        out
    } else {
        bytes
    };
    let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let warnings = std::cell::RefCell::new(Vec::new());
    let mesh = parse_obj(&text, |mtl| {
        let p = dir.join(mtl);
        match std::fs::read(&p) {
            Ok(b) => Some(b),
            Err(e) => {
                warnings.borrow_mut().push(format!("material file {}: {e}; using a grey albedo", p.display()));
                None
            }
        }
    })
    .map_err(|message| Error::Mesh { path: path.to_path_buf(), message })?;
    let mut mesh = mesh;
    mesh.report.warnings.extend(warnings.into_inner());
    Ok(mesh)
}

/// OBJ statements ssgi accepts; other keywords are malformed lines.
const STATEMENTS: &[&str] = &[
    "v",
    "vn",
    "vt",
    "vp",
    "f",
    "l",
    "p",
    "o",
    "g",
    "s",
    "mg",
    "usemtl",
    "mtllib",
    "cstype",
    "deg",
    "curv",
    "curv2",
    "surf",
    "parm",
    "trim",
    "hole",
    "scrv",
    "sp",
    "end",
    "bmat",
    "step",
    "con",
    "lod",
    "ctech",
    "stech",
    "bevel",
    "c_interp",
    "d_interp",
    "shadow_obj",
    "trace_obj",
];

/// Checks OBJ text line by line, so that a bad file is reported with the
/// line that is wrong (tobj's own errors do not name one).
fn check_lines(text: &str) -> Result<(), String> {
    let mut vertices: i64 = 0;
    for (i, raw) in text.lines().enumerate() {
        let n = i + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut tokens = line.split_whitespace();
        let Some(keyword) = tokens.next() else { continue };
        let args: Vec<&str> = tokens.collect();
        match keyword {
            "v" => {
                if args.len() < 3 {
                    return Err(format!("line {n}: a vertex needs 3 coordinates: `{line}`"));
                }
                for a in &args[..3] {
                    let v: f32 = a.parse().map_err(|_| format!("line {n}: `{a}` is not a number: `{line}`"))?;
                    if !v.is_finite() {
                        return Err(format!("line {n}: coordinate `{a}` is not finite: `{line}`"));
                    }
                }
                vertices += 1;
            }
            "f" => {
                if args.len() < 3 {
                    return Err(format!("line {n}: a face needs at least 3 vertices: `{line}`"));
                }
                for a in &args {
                    let first = a.split('/').next().unwrap_or("");
                    let index: i64 =
                        first.parse().map_err(|_| format!("line {n}: `{a}` is not a vertex index: `{line}`"))?;
                    let resolved = if index < 0 { vertices + index + 1 } else { index };
                    if index == 0 || resolved < 1 || resolved > vertices {
                        return Err(format!(
                            "line {n}: face refers to vertex {index}, but {vertices} vertices are defined before it"
                        ));
                    }
                }
            }
            k if STATEMENTS.contains(&k) => {}
            k => return Err(format!("line {n}: unknown statement `{k}`: `{line}`")),
        }
    }
    Ok(())
}

/// Parses OBJ text; `mtl` returns the bytes of a named material file.
pub fn parse_obj(text: &[u8], mtl: impl Fn(&str) -> Option<Vec<u8>>) -> Result<Mesh, String> {
    let utf8 = std::str::from_utf8(text).map_err(|e| format!("not a text file: {e}"))?;
    check_lines(utf8)?;
    let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
    let (models, materials) = tobj::load_obj_buf(&mut &text[..], &options, |p| {
        let name = p.to_string_lossy().into_owned();
        match mtl(&name) {
            Some(bytes) => tobj::load_mtl_buf(&mut &bytes[..]),
            None => Err(tobj::LoadError::OpenFileFailed),
        }
    })
    .map_err(|e| format!("not a valid OBJ file: {e}"))?;
    let materials = materials.unwrap_or_default();

    let mut raw = Mesh::default();
    let mut has_normals = true;
    for model in &models {
        let m = &model.mesh;
        let albedo =
            m.material_id.and_then(|id| materials.get(id)).and_then(|mat| mat.diffuse).unwrap_or(DEFAULT_ALBEDO);
        let base = raw.positions.len();
        let count = m.positions.len() / 3;
        for v in 0..count {
            let p = [m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]];
            if p.iter().any(|c| !c.is_finite()) {
                return Err(format!("model `{}`, vertex {}: coordinate {p:?} is not finite", model.name, v + 1));
            }
            raw.positions.push(p);
            raw.albedo.push(albedo);
        }
        if m.normals.len() == m.positions.len() {
            raw.normals.extend(m.normals.chunks_exact(3).map(|n| [n[0], n[1], n[2]]));
        } else {
            has_normals = false;
            raw.normals.extend(std::iter::repeat_n([0.0; 3], count));
        }
        for &i in &m.indices {
            if i as usize >= count {
                return Err(format!("model `{}`: face index {} is out of range ({count} vertices)", model.name, i + 1));
            }
            raw.indices.push(base as u32 + i);
        }
    }
    if raw.indices.is_empty() {
        return Err("no triangles: the file has no faces".to_string());
    }
    raw.report.faces_in_file = raw.indices.len() / 3;
    clean_triangles(&mut raw);
    if raw.indices.is_empty() {
        return Err("no triangles left: every face is degenerate".to_string());
    }
    if !has_normals
        || raw.normals.iter().any(|n| !Vec3::from(*n).is_finite() || Vec3::from(*n).length_squared() < 1e-12)
    {
        compute_normals(&mut raw);
        raw.report.normals_computed = true;
    }
    Ok(raw)
}

/// Drops degenerate triangles and repeated ones (same vertex set, either
/// winding: the back-to-back slivers of the Stanford scans would otherwise
/// z-fight and flip shading normals).
fn clean_triangles(mesh: &mut Mesh) {
    let mut seen = HashSet::new();
    let mut kept = Vec::with_capacity(mesh.indices.len());
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]];
        let (pa, pb, pc) = (
            Vec3::from(mesh.positions[a as usize]),
            Vec3::from(mesh.positions[b as usize]),
            Vec3::from(mesh.positions[c as usize]),
        );
        if a == b || b == c || a == c || (pb - pa).cross(pc - pa).length_squared() == 0.0 {
            mesh.report.degenerate_removed += 1;
            continue;
        }
        let mut key = [a, b, c];
        key.sort_unstable();
        if !seen.insert(key) {
            mesh.report.duplicates_removed += 1;
            continue;
        }
        kept.extend_from_slice(t);
    }
    mesh.indices = kept;
}

/// Area-weighted vertex normals; a vertex no face reaches gets +y.
pub fn compute_normals(mesh: &mut Mesh) {
    let mut acc = vec![Vec3::ZERO; mesh.positions.len()];
    for t in mesh.indices.chunks_exact(3) {
        let p = |i: u32| Vec3::from(mesh.positions[i as usize]);
        let n = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
        for &i in t {
            acc[i as usize] += n;
        }
    }
    mesh.normals = acc.into_iter().map(|n| n.try_normalize().unwrap_or(Vec3::Y).to_array()).collect();
}
