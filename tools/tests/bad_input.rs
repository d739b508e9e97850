//! Bad input to the tools gets a typed error that names what is wrong and
//! what to do: malformed meshes, unknown scenes, no adapter, bad command-line
//! values, frames over the memory budget. Nothing panics and no output is
//! left half-written.

use ssgi_tools::scenes::{load_obj, parse_obj, Scene};
use std::path::Path;

fn parse(text: &str) -> Result<ssgi_tools::scenes::Mesh, String> {
    parse_obj(text.as_bytes(), |_| None)
}

fn expect_error(text: &str, needle: &str) {
    match parse(text) {
        Err(e) => assert!(e.contains(needle), "error `{e}` should mention `{needle}`"),
        Ok(m) => panic!("{text:?} loaded ({} triangles), expected an error mentioning `{needle}`", m.triangle_count()),
    }
}

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

#[test]
fn a_missing_file_names_the_path() {
    let err = load_obj(Path::new("/nonexistent/mesh.obj")).map(|_| ()).map_err(|e| e.to_string());
    assert!(matches!(&err, Err(e) if e.contains("/nonexistent/mesh.obj")), "{err:?}");
    let scene = Scene::load("/nonexistent/mesh.obj.gz").map(|_| ()).map_err(|e| e.to_string());
    assert!(matches!(&scene, Err(e) if e.contains("/nonexistent/mesh.obj.gz")), "{scene:?}");
}

#[test]
fn an_empty_file_has_no_triangles() {
    expect_error("", "no faces");
    expect_error("# only a comment\n", "no faces");
}

#[test]
fn malformed_lines_name_the_line() {
    expect_error("v 0 0 0\nv 1 zero 0\n", "line 2: `zero` is not a number");
    expect_error("v 0 0\n", "line 1: a vertex needs 3 coordinates");
    expect_error(&format!("{TRIANGLE}f 1 2\n"), "line 5: a face needs at least 3 vertices");
    expect_error(&format!("{TRIANGLE}frobnicate 1\n"), "line 5: unknown statement `frobnicate`");
    expect_error(&format!("{TRIANGLE}f 1 x 3\n"), "line 5: `x` is not a vertex index");
}

#[test]
fn non_finite_coordinates_name_the_line() {
    expect_error("v 0 nan 0\n", "line 1: coordinate `nan` is not finite");
    expect_error("v inf 0 0\n", "line 1: coordinate `inf` is not finite");
}

#[test]
fn out_of_range_indices_name_the_line() {
    expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "line 4: face refers to vertex 4, but 3 vertices are defined");
    expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\n", "line 4: face refers to vertex -4");
    expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "line 4: face refers to vertex 0");
}

#[test]
fn degenerate_and_duplicate_triangles_are_dropped_and_counted() {
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n\
                f 1 2 3\nf 1 3 2\nf 2 3 1\nf 1 2 4\nf 1 1 2\nv 0 2 0\nf 1 2 5\n";
    let mesh = parse(text).unwrap_or_else(|e| panic!("{e}"));
    // Kept: 1 2 3 and 1 2 5. Duplicates (either winding): 1 3 2, 2 3 1.
    // Degenerate: 1 2 4 (collinear, zero area), 1 1 2 (repeated vertex).
    assert_eq!(mesh.triangle_count(), 2);
    assert_eq!(mesh.report.duplicates_removed, 2);
    assert_eq!(mesh.report.degenerate_removed, 2);
    assert!(mesh.report.normals_computed);
    assert!(mesh.normals.iter().all(|n| n.iter().all(|c| c.is_finite())));
}

#[test]
fn every_face_degenerate_is_an_error() {
    expect_error("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "every face is degenerate");
}

#[test]
fn a_missing_material_file_is_a_warning_with_a_grey_albedo() {
    let dir = std::env::temp_dir().join(format!("ssgi-missing-mtl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let path = dir.join("mesh.obj");
    std::fs::write(&path, format!("mtllib nowhere.mtl\nusemtl red\n{TRIANGLE}")).unwrap_or_else(|e| panic!("{e}"));
    let mesh = load_obj(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(mesh.triangle_count(), 1);
    assert!(mesh.report.warnings.iter().any(|w| w.contains("nowhere.mtl")), "{:?}", mesh.report.warnings);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_shipped_meshes_load_with_their_known_defects_repaired() {
    // The Buddha has 24 duplicate triangles; the dragon's were removed upstream.
    let buddha = Scene::load("buddha").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(buddha.mesh.report.faces_in_file, 100_000);
    assert_eq!(buddha.mesh.report.duplicates_removed, 24);
    let dragon =
        load_obj(&ssgi_tools::scenes::assets_dir().join("dragon_vrip_res4.obj.gz")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(dragon.report.faces_in_file, 11_102);
    assert_eq!(dragon.report.duplicates_removed, 502);
    for mesh in [&buddha.mesh, &dragon] {
        assert!(mesh.report.normals_computed, "the scans have no normals");
        assert!(mesh.normals.iter().flatten().all(|c| c.is_finite()));
    }
    let cornell = Scene::load("cornell").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(cornell.mesh.triangle_count(), 30);
    assert!(cornell.mesh.albedo.iter().any(|a| a[0] > 0.6 && a[1] < 0.1), "the red wall keeps its material");
    assert_eq!(Scene::boxes().mesh.triangle_count(), 2294);
}

#[test]
fn an_unknown_scene_says_what_is_accepted() {
    let err = Scene::load("teapot").map(|_| ()).map_err(|e| e.to_string());
    assert_eq!(
        err,
        Err("unknown scene `teapot`: expected dragon, buddha, cornell, boxes, cornell-moving, or a path to an .obj or .obj.gz file"
            .into())
    );
}

#[test]
fn no_adapter_says_how_to_install_software_vulkan() {
    // A backend with no adapter on Linux: the CLI must fail with the hint, not panic.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args(["render", "--scene", "cornell", "--size", "8x8", "--out"])
        .arg(std::env::temp_dir().join("ssgi-no-adapter"))
        .env("WGPU_BACKEND", "metal")
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    assert!(stderr.contains("no GPU adapter found") && stderr.contains("mesa-vulkan-drivers"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// Runs `ssgi render ARGS --out DIR`, under `ulimit -v KIB` if given, and
/// returns its stderr after checking that it failed (exit code 1) and left
/// nothing in DIR.
fn failed_render(name: &str, args: &[&str], address_space_kib: Option<u64>) -> String {
    let dir = std::env::temp_dir().join(format!("ssgi-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let ssgi = env!("CARGO_BIN_EXE_ssgi");
    let mut command = match address_space_kib {
        Some(kib) => {
            let mut sh = std::process::Command::new("sh");
            sh.arg("-c").arg(format!(r#"ulimit -v {kib} && exec "$0" "$@""#)).arg(ssgi);
            sh
        }
        None => std::process::Command::new(ssgi),
    };
    let out = command.arg("render").args(args).arg("--out").arg(&dir).output().unwrap_or_else(|e| panic!("{e}"));
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    let files: Vec<_> = std::fs::read_dir(&dir).map(|d| d.flatten().map(|e| e.path()).collect()).unwrap_or_default();
    assert!(files.is_empty(), "left behind: {files:?}");
    stderr
}

#[test]
fn a_failed_render_leaves_no_output_file() {
    let stderr = failed_render("failed-render", &["--scene", "/nonexistent.obj", "--size", "8x8"], None);
    assert!(stderr.contains("/nonexistent.obj"));
}

#[test]
fn render_over_the_memory_budget_fails_cleanly() {
    let args = ["--scene", "boxes", "--size", "8192x8192", "--memory-budget-mib", "256"];
    let stderr = failed_render("oom-render", &args, None);
    assert!(stderr.contains("out of memory") && stderr.contains("8192x8192"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// A real refusal by the driver: under a 3.5 GB address-space limit the
/// G-buffer (1.5 GiB, allocated first) fits and lavapipe's allocation of the
/// pipeline (3.5 GiB) fails, and the error scope around it turns that into the same
/// typed error (the host-memory check passes, since /proc/meminfo does not
/// see the limit).
#[test]
fn a_driver_that_refuses_the_allocation_is_out_of_memory() {
    let args = ["--scene", "boxes", "--size", "8192x8192", "--scale", "1"];
    let stderr = failed_render("oom-driver", &args, Some(3_500_000));
    assert!(
        stderr.contains("out of memory: the GI pipeline at 8192x8192") && stderr.contains("driver refused"),
        "{stderr}"
    );
}

#[test]
fn an_unknown_output_on_the_command_line_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("ssgi-bad-outputs-{}", std::process::id()));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args(["render", "--scene", "cornell", "--size", "8x8", "--outputs", "final,halo", "--out"])
        .arg(&dir)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("unknown output `halo`"), "{stderr}");
    assert!(!dir.exists(), "{} was created", dir.display());
}
