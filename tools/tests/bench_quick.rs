//! `ssgi bench --quick` and `ssgi tune`, run as a user would: the outputs'
//! structure and sanity. Never timings (this machine is shared and noisy).

use std::process::Command;

fn ssgi(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args(args)
        .env("NODEVICE_SELECT", "1")
        .output()
        .unwrap_or_else(|e| panic!("running ssgi: {e}"));
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn field<'a>(record: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    record.get(name).unwrap_or_else(|| panic!("record without `{name}`: {record}"))
}

/// Whether the bench's line for `scene`'s 64-ray truth says it came from the
/// cache (`None`: no such line).
fn truth_cached(stderr: &str, scene: &str) -> Option<bool> {
    let line = stderr.lines().find(|l| l.starts_with(&format!("ground truth {scene}: 64 rays/px")))?;
    Some(line.ends_with("cached"))
}

#[test]
fn bench_quick_writes_sane_results_and_tune_picks_from_them() {
    let dir = std::env::temp_dir().join(format!("ssgi-bench-quick-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (out, cache) = (dir.join("out"), dir.join("cache"));
    let (out_s, cache_s) = (out.to_string_lossy().into_owned(), cache.to_string_lossy().into_owned());
    // The upsampling kernels first, on cornell alone: it traces cornell's
    // truth, which the sweep after it then finds in the cache.
    let upsampling = dir.join("upsampling").to_string_lossy().into_owned();
    let args = ["bench", "--quick", "--upsampling", "--scenes", "cornell", "--out", &upsampling, "--cache", &cache_s];
    let (code, _, stderr) = ssgi(&args);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(truth_cached(&stderr, "cornell"), Some(false), "{stderr}");
    let json: serde_json::Value = serde_json::from_slice(
        &std::fs::read(dir.join("upsampling").join("results.json")).unwrap_or_else(|e| panic!("{e}")),
    )
    .unwrap_or_else(|e| panic!("upsampling results.json: {e}"));
    let records = json["records"].as_array().unwrap_or_else(|| panic!("no upsampling records"));
    for method in ["ssao", "ssdo"] {
        // The converged reference configuration, then kernels 2, 3 and 5 at half resolution.
        let kernels: Vec<_> = records
            .iter()
            .filter(|r| r["method"] == method && r["scale"] == 2)
            .map(|r| r["upsample"].as_u64().unwrap_or(0))
            .collect();
        assert_eq!(kernels, [2, 3, 5], "{method}: {records:?}");
    }

    let (code, stdout, stderr) = ssgi(&["bench", "--quick", "--out", &out_s, "--cache", &cache_s]);
    assert_eq!(code, 0, "stdout: {stdout}\nstderr: {stderr}");
    // The sweep finds cornell's truth in the cache and traces the boxes'.
    assert_eq!(truth_cached(&stderr, "cornell"), Some(true), "{stderr}");
    assert_eq!(truth_cached(&stderr, "boxes"), Some(false), "{stderr}");

    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap_or_else(|e| panic!("{e}")))
            .unwrap_or_else(|e| panic!("results.json: {e}"));
    let records = json["records"].as_array().unwrap_or_else(|| panic!("no records"));
    let scenes = ["cornell", "boxes"];
    assert_eq!(records.len(), 2 * 13, "13 configurations per scene");
    for r in records {
        assert!(scenes.contains(&field(r, "scene").as_str().unwrap_or("")), "{r}");
        assert!(["ssao", "ssdo"].contains(&field(r, "method").as_str().unwrap_or("")), "{r}");
        let samples = field(r, "samples");
        assert!(samples.as_u64().is_some_and(|n| [10, 50].contains(&n)) || samples == "adaptive", "{r}");
        assert_eq!(field(r, "budget").is_null(), samples != "adaptive", "{r}");
        assert!(["specialised", "generic"].contains(&field(r, "shader").as_str().unwrap_or("")), "{r}");
        for key in ["scale", "filter", "upsample"] {
            assert!(field(r, key).as_u64().is_some_and(|v| (1..=9).contains(&v)), "{key}: {r}");
        }
        let ms = field(r, "ms").as_f64().unwrap_or(-1.0);
        assert!(ms.is_finite() && ms > 0.0, "ms: {r}");
        let rmse = field(r, "rmse").as_f64().unwrap_or(-1.0);
        assert!(rmse.is_finite() && rmse > 0.0 && rmse < 1.0, "rmse: {r}");
        let ssim = field(r, "ssim").as_f64().unwrap_or(-2.0);
        assert!((-1.0..=1.0).contains(&ssim), "ssim: {r}");
        assert!(field(r, "p99").as_f64().is_some_and(|p| p >= 0.0 && p.is_finite()), "{r}");
        assert!(field(r, "gpu_bytes").as_u64().is_some_and(|b| b > 0), "{r}");
        let mean = field(r, "mean_samples").as_f64().unwrap_or(0.0);
        assert!((10.0..=50.0).contains(&mean), "mean samples: {r}");
        // Timed computing the lit composite alone: the fused resolve at a reduced scale.
        assert_eq!(field(r, "outputs"), "final", "{r}");
        let passes = field(r, "passes").to_string();
        let scale = field(r, "scale").as_u64().unwrap_or(0);
        assert_eq!(passes.contains("\"resolve\""), scale > 1, "{r}");
        assert!(!passes.contains("\"upsample\""), "{r}");
        assert!(field(r, "rmse_vs_converged").as_f64().is_some_and(|e| e.is_finite() && e >= 0.0), "{r}");
    }
    // Every ratio comes from interleaved rounds, with its spread; the control
    // (a pipeline against itself) and the fused resolve are among them.
    let ratios = json["ratios"].as_array().unwrap_or_else(|| panic!("no ratios"));
    for scene in scenes {
        for name in [
            "ssdo: A / A (control)",
            "ssdo: full / half resolution",
            "ssdo: separate upsample + composite / fused resolve",
            "ssao: generic / specialised at 50 samples",
            "SSDO / SSAO",
        ] {
            let r = ratios.iter().find(|r| r["scene"] == scene && r["name"] == name && r["pass"] == "GI");
            let r = r.unwrap_or_else(|| panic!("{scene}: no ratio `{name}`"));
            let (q1, median, q3) = (r["q1"].as_f64(), r["ratio"].as_f64(), r["q3"].as_f64());
            assert!(matches!((q1, median, q3), (Some(a), Some(m), Some(b)) if a > 0.0 && a <= m && m <= b), "{r}");
            assert_eq!(r["rounds"], 3, "{r}");
        }
    }
    // The converged configuration is judged, like every other, against the
    // 250-sample reference (the five 50-sample phases), not against itself:
    // its own sampling error is measured, not zero.
    for scene in scenes {
        let converged =
            records.iter().find(|r| r["scene"] == scene && r["samples"] == 50 && r["scale"] == 1 && r["filter"] == 1);
        let error = converged.and_then(|r| r["rmse_vs_converged"].as_f64());
        assert!(error.is_some_and(|e| e > 0.0 && e < 0.2), "{scene}: converged record's sampling error {error:?}");
    }
    // Each generic record has a specialised twin that computes the same thing.
    let same = |a: &serde_json::Value, b: &serde_json::Value| {
        ["scene", "method", "samples", "scale", "filter", "upsample", "filter_mode"].iter().all(|k| a[k] == b[k])
    };
    let generic: Vec<_> = records.iter().filter(|r| r["shader"] == "generic").collect();
    assert_eq!(generic.len(), 2 * 2, "one generic record per scene and method");
    for g in generic {
        let twin = records.iter().find(|s| s["shader"] == "specialised" && same(s, g));
        let twin = twin.unwrap_or_else(|| panic!("no specialised twin of {g}"));
        let (a, b) = (twin["rmse"].as_f64().unwrap_or(-1.0), g["rmse"].as_f64().unwrap_or(1.0));
        assert!((a - b).abs() < 1e-4, "generic RMSE {b} against specialised {a}: {g}");
    }
    for t in json["ground_truth"].as_array().unwrap_or_else(|| panic!("no ground truth")) {
        let noise = t["ao_noise"].as_f64().unwrap_or(-1.0);
        assert!(noise > 0.0 && noise < 0.2, "ground-truth noise: {t}");
        assert_eq!(t["samples"], 64);
    }
    let md = std::fs::read_to_string(out.join("results.md")).unwrap_or_else(|e| panic!("{e}"));
    assert!(md.contains("## Table 1") && md.contains("| cornell |") && md.contains("## All configurations"), "{md}");
    assert!(md.contains("## Specialised against generic") && md.contains("| samples | 50 |"), "{md}");
    assert!(md.contains("## Ratios") && md.contains("separate upsample + composite / fused resolve"), "{md}");
    for scene in scenes {
        // Time against the error to the truth, and against the sampling error.
        for chart in ["pareto", "sampling"] {
            for ext in ["png", "svg"] {
                let path = out.join(format!("{chart}-{scene}.{ext}"));
                let len = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
                assert!(len > 1000, "{} is missing or empty", path.display());
            }
            let png = image::open(out.join(format!("{chart}-{scene}.png"))).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!((png.width(), png.height()), (1000, 640));
        }
    }

    // Tune picks from the results, prints the grid and emits its variants.
    let results = out.join("results.json");
    let emit = dir.join("emit");
    let (code, stdout, stderr) = ssgi(&[
        "tune",
        "--scene",
        "cornell",
        "--budget-ms",
        "1e9",
        "--results",
        &results.to_string_lossy(),
        "--emit",
        &emit.to_string_lossy(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("ssgi::variants! {") && stdout.contains("method: ["), "{stdout}");
    let files = std::fs::read_dir(&emit).map(|d| d.count()).unwrap_or(0);
    assert!(files >= 10 && files.is_multiple_of(5), "{files} files emitted");
    let (code, _, stderr) =
        ssgi(&["tune", "--scene", "cornell", "--budget-ms", "0.0001", "--results", &results.to_string_lossy()]);
    assert_eq!(code, 1);
    assert!(stderr.contains("`budget-ms` = 0.0001") && stderr.contains("at least"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `ssgi bench --quick --scene` on an OBJ given by a path with folders,
/// relative (to the working directory) and absolute: the truth pictures are
/// named by the scene (its file name), not by the path. The upsampling
/// sweep judges its scene as the main sweep does (the same `SceneJudge`,
/// which writes them) in a quarter of the main quick sweep's time.
#[test]
fn bench_takes_a_mesh_by_a_path_with_folders() {
    let dir = std::env::temp_dir().join(format!("ssgi-bench-path-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let absolute = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/CornellBox-Original.obj");
    for (run, path) in [("relative", "assets/CornellBox-Original.obj"), ("absolute", absolute)] {
        let (out, cache) = (dir.join(run), dir.join("cache"));
        let out_s = out.to_string_lossy().into_owned();
        let cache_s = cache.to_string_lossy().into_owned();
        let args = ["bench", "--quick", "--upsampling", "--scene", path, "--size", "48x36", "--gt-samples", "16"];
        let output = Command::new(env!("CARGO_BIN_EXE_ssgi"))
            .args(args)
            .args(["--out", &out_s, "--cache", &cache_s])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("NODEVICE_SELECT", "1")
            .output()
            .unwrap_or_else(|e| panic!("running ssgi: {e}"));
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(0), "{run} path {path}: {stderr}");
        for truth in ["truth-CornellBox-Original.obj-ao.png", "truth-CornellBox-Original.obj-ssdo.png"] {
            assert!(out.join(truth).is_file(), "{run} path {path}: no {truth} in {out_s}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `ssgi bench --estimators --quick` on any OBJ file (here one the
/// estimators were not tuned on, standing on a ground plane): every setting
/// judged for both methods, a choice from them, the truth's noise checked
/// against a 4×-ray truth, and the report's charts.
#[test]
fn estimator_bench_runs_on_any_obj() {
    let dir = std::env::temp_dir().join(format!("ssgi-bench-estimators-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (out, cache) = (dir.join("out"), dir.join("cache"));
    let (out_s, cache_s) = (out.to_string_lossy().into_owned(), cache.to_string_lossy().into_owned());
    let obj = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/CornellBox-Original.obj");
    let scene = "CornellBox-Original.obj";
    let args = ["bench", "--estimators", "--quick", "--scene", obj, "--floor", "--truth-check", obj];
    let (code, stdout, stderr) = ssgi(&[&args[..], &["--out", &out_s, "--cache", &cache_s]].concat());
    assert_eq!(code, 0, "stdout: {stdout}\nstderr: {stderr}");
    let text = std::fs::read_to_string(out.join("results.json")).unwrap_or_else(|e| panic!("results.json: {e}"));
    let results: serde_json::Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("results.json: {e}"));
    // Point and reach at 2 biases, thickness, march and bitmask at 2
    // thicknesses × 2 biases, both methods.
    let errors = field(&results, "errors").as_array().cloned().unwrap_or_default();
    assert_eq!(errors.len(), 2 * (2 * 2 + 3 * 2 * 2), "{text}");
    for e in &errors {
        assert_eq!(field(e, "scene"), scene, "{e}");
        let rmse = field(e, "rmse").as_f64().unwrap_or(-1.0);
        assert!(rmse > 0.0 && rmse < 1.0, "rmse: {e}");
        assert!(field(e, "mean_error").as_f64().is_some_and(|b| b.abs() <= rmse + 1e-6), "bias: {e}");
    }
    let estimator = field(field(&results, "choice"), "estimator").as_str().unwrap_or("");
    assert!(["point", "thickness", "reach", "march", "bitmask"].contains(&estimator), "{text}");
    // Each estimator's best setting, timed against point and over the sample counts.
    assert_eq!(field(&results, "best").as_array().map(Vec::len), Some(5), "{text}");
    let ratios = field(&results, "ratios").as_array().map(Vec::len);
    assert_eq!(
        ratios,
        Some(5 * 2 * 2),
        "each estimator against point (point: the A / A control) × two methods × (pass, GI)"
    );
    assert_eq!(field(&results, "timed").as_array().map(Vec::len), Some(5 * 2 * 4), "{text}");
    let check = &field(&results, "truth_checks")[0];
    assert_eq!(field(check, "reference_samples"), 4 * 64, "{check}");
    for i in 0..2 {
        let (estimated, measured) = (check["estimated"][i].as_f64(), check["measured"][i].as_f64());
        assert!(estimated.is_some_and(|v| v > 0.0) && measured.is_some_and(|v| v.is_finite()), "{check}");
    }
    let md = std::fs::read_to_string(out.join("results.md")).unwrap_or_else(|e| panic!("results.md: {e}"));
    assert!(md.contains("## Targets") && md.contains(&format!("| {scene} | ssdo |")), "{md}");
    for chart in [format!("estimators-{scene}.png"), format!("pareto-estimators-{scene}.svg")] {
        let len = std::fs::metadata(out.join(&chart)).map(|m| m.len()).unwrap_or(0);
        assert!(len > 1000, "{chart} is missing or empty");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `ssgi bench --in-app --quick`: the marginal cost of each case, and a lever
/// timed on both paths, each ratio a finite median within its quartiles.
#[test]
fn in_app_bench_times_each_case_and_lever_on_both_paths() {
    let dir = std::env::temp_dir().join(format!("ssgi-bench-in-app-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.to_string_lossy().into_owned();
    let (code, _, stderr) = ssgi(&["bench", "--in-app", "--quick", "--out", &out]);
    assert_eq!(code, 0, "{stderr}");
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("results.json")).unwrap_or_else(|e| panic!("{e}")))
            .unwrap_or_else(|e| panic!("in-app results.json: {e}"));
    let records = json["records"].as_array().unwrap_or_else(|| panic!("no records: {json}"));
    assert_eq!(records.len(), 2, "{json}");
    // The app's pass is timed with GI, without it (unoccluded) and flat.
    for r in records {
        for pass in ["app_pass_ms", "unoccluded_pass_ms", "flat_pass_ms"] {
            assert!(field(r, pass).as_f64().is_some_and(|ms| ms > 0.0), "{pass}: {r}");
        }
        assert!(field(field(r, "marginal_over_flat_ms"), "median").as_f64().is_some_and(f64::is_finite), "{r}");
    }
    let levers = json["levers"].as_array().unwrap_or_else(|| panic!("no levers: {json}"));
    assert_eq!(levers.len(), 1, "{json}");
    let lever = &levers[0];
    assert_eq!(field(lever, "lever"), "full / half");
    for path in ["standalone", "in_app"] {
        let spread = field(lever, path);
        let [median, q1, q3] = ["median", "q1", "q3"].map(|k| field(spread, k).as_f64().unwrap_or(f64::NAN));
        assert!(median.is_finite() && median > 0.0 && q1 <= median && median <= q3, "{path}: {spread}");
        let ms = field(lever, &format!("{path}_ms"));
        assert!(ms[0].as_f64().is_some_and(|a| a > 0.0) && ms[1].as_f64().is_some_and(|b| b > 0.0), "{path}: {ms}");
    }
    let md = std::fs::read_to_string(dir.join("results.md")).unwrap_or_else(|e| panic!("{e}"));
    assert!(md.contains("## The paper's levers on both paths") && md.contains("| cornell | full / half |"), "{md}");
    let _ = std::fs::remove_dir_all(&dir);
}
