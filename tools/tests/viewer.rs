//! The viewer in a real window: `ssgi view --script` under Xvfb (xvfb-run)
//! on lavapipe. The window opens and presents, each buffer key changes what
//! it shows (and shows what `ssgi render` writes for that buffer), a resize
//! keeps rendering at the new size, a switch back to compiled variants
//! compiles nothing, and the screenshot's final image is `ssgi render`'s
//! for the configuration the viewer prints.

use std::path::{Path, PathBuf};
use std::process::Command;

const SSGI: &str = env!("CARGO_BIN_EXE_ssgi");

const BUFFERS: [&str; 9] =
    ["final", "occlusion", "bounce", "normals", "depth", "importance", "tiles", "bent_normals", "motion"];

/// The script: samples 20, back to 10 and to 20 again (a screenshot to
/// compare with `ssgi render`), then each buffer with the text off (F1–F9;
/// adaptive sampling on for the importance map and the tiles), a resize, and
/// a screenshot with the text for the README.
fn script() -> String {
    let mut s = String::from("key o\nkey 2\nwait 1\nkey 1\nwait 1\nkey 2\nwait 1\nscreenshot samples20\nkey 1\n");
    for (i, name) in BUFFERS.iter().enumerate() {
        if *name == "importance" {
            s.push_str("key a\n");
        }
        s.push_str(&format!("key F{}\nscreenshot {name}\n", i + 1));
    }
    s.push_str("key a\nkey F1\nresize 400x300\nwait 2\nscreenshot resized\n");
    s.push_str("key o\norbit 25 10\nwait 1\nscreenshot text\nprint\n");
    s
}

fn png(path: &Path) -> image::RgbImage {
    match image::open(path) {
        Ok(i) => i.to_rgb8(),
        Err(e) => panic!("{}: {e}", path.display()),
    }
}

/// Per-channel absolute differences of two images of one size, in 1/255 steps.
fn differences(a: &image::RgbImage, b: &image::RgbImage) -> Vec<u8> {
    assert_eq!(a.dimensions(), b.dimensions());
    a.as_raw().iter().zip(b.as_raw()).map(|(x, y)| x.abs_diff(*y)).collect()
}

fn run(command: &mut Command, what: &str) -> String {
    let output = match command.output() {
        Ok(o) => o,
        Err(e) => panic!("{what}: {e} (xvfb-run and xauth are installed by scripts/setup.sh)"),
    };
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "{what} failed: {}\n{stdout}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    stdout
}

fn json(path: &Path) -> serde_json::Value {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => panic!("{}: {e}", path.display()),
    };
    match serde_json::from_str(&text) {
        Ok(v) => v,
        Err(e) => panic!("{}: {e}", path.display()),
    }
}

/// Runs `ssgi view --scene SCENE --size 320x240 --script` under Xvfb in a
/// fresh folder `name` of the test's temporary directory; returns that
/// folder, the viewer's `--out` in it, and what it printed.
fn view(name: &str, scene: &str, script: &str) -> (PathBuf, PathBuf, String) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("out");
    if let Err(e) = std::fs::create_dir_all(&out) {
        panic!("{}: {e}", out.display());
    }
    let script_path = dir.join("script.txt");
    if let Err(e) = std::fs::write(&script_path, script) {
        panic!("{e}");
    }
    let stdout = run(
        Command::new("xvfb-run")
            .args(["-a", "-s", "-screen 0 1280x1024x24", SSGI, "view", "--scene", scene, "--size", "320x240"])
            .arg("--script")
            .arg(&script_path)
            .arg("--out")
            .arg(&out),
        &format!("xvfb-run ssgi view --scene {scene}"),
    );
    (dir, out, stdout)
}

#[test]
fn the_scripted_viewer_shows_every_buffer_resizes_and_matches_render() {
    let (dir, out, stdout) = view("viewer", "cornell", &script());

    // The window opened and presented: what it showed was copied back.
    let shown: Vec<image::RgbImage> = BUFFERS.iter().map(|b| png(&out.join(b).join("screen.png"))).collect();
    assert_eq!(shown[0].dimensions(), (320, 240));

    // Each buffer key changes what is shown.
    for i in 0..BUFFERS.len() {
        for j in i + 1..BUFFERS.len() {
            let changed = differences(&shown[i], &shown[j]).iter().filter(|&&d| d > 2).count();
            assert!(changed > 1000, "{} and {} look the same ({changed} channels differ)", BUFFERS[i], BUFFERS[j]);
        }
    }
    // ... and shows the buffer as `ssgi render` writes it (the display
    // pass's tone map and ramps are the PNG writer's, to a rounding step).
    let same_as_render = [0, 1, 2, 3, 7];
    for (name, shown) in same_as_render.map(|i| (BUFFERS[i], &shown[i])) {
        let written = png(&out.join(name).join(format!("{name}.png")));
        let d = differences(shown, &written);
        let max = d.iter().copied().max().unwrap_or(0);
        assert!(max <= 1, "{name}: the window differs from {name}.png by up to {max}/255");
    }

    // A resize keeps rendering, at the new size.
    let resized = png(&out.join("resized").join("screen.png"));
    assert_eq!(resized.dimensions(), (400, 300));
    let resized_final = png(&out.join("resized").join("final.png"));
    let d = differences(&resized, &resized_final);
    assert!(d.iter().all(|&x| x <= 1), "the resized window does not show its final image");
    assert!(resized.as_raw().iter().any(|&c| c != resized.as_raw()[0]), "the resized window is blank");

    // Switching back to variants already compiled compiles nothing.
    let frames = json(&out.join("frames.json"));
    let compiles: Vec<&serde_json::Value> = match frames["events"].as_array() {
        Some(e) => e.iter().filter(|e| e["kind"] == "compiled").collect(),
        None => panic!("frames.json has no events"),
    };
    let variants = |e: &serde_json::Value| -> Vec<String> {
        e["variants"]
            .as_array()
            .map(|v| v.iter().filter_map(|s| s.as_str().map(String::from)).collect())
            .unwrap_or_default()
    };
    let twenty: Vec<&&serde_json::Value> =
        compiles.iter().filter(|e| e["detail"].as_str().is_some_and(|d| d.starts_with("SSDO, 20 samples"))).collect();
    assert_eq!(twenty.len(), 2, "{compiles:?}");
    // The final image is shown: SSDO's summed signal, for the in-app resolve.
    assert_eq!(variants(twenty[0]), ["ssdo_ambient_s20"], "the first switch to 20 samples compiles its variant alone");
    assert!(variants(twenty[1]).is_empty(), "the second switch to 20 samples compiled {:?}", variants(twenty[1]));
    assert!(stdout.contains("compiled ssdo_ambient_s20 in"), "{stdout}");
    // Showing the final image runs no full-resolution pass of ssgi's: the display pass lights it.
    let shown_final = frames["frames"].as_array().and_then(|f| f.iter().find(|f| f["buffer"] == "final")).cloned();
    let passes = shown_final.map(|f| f["passes"].clone()).unwrap_or_default();
    for pass in ["resolve", "composite", "upsample"] {
        assert!(!passes.to_string().contains(pass), "the final image ran {pass}: {passes}");
    }

    // The screenshot's final image is `ssgi render`'s for the printed configuration.
    let summary = json(&out.join("samples20").join("summary.json"));
    let reproduce = match summary["reproduce"].as_str() {
        Some(r) => r.to_string(),
        None => panic!("the screenshot at the scene's camera has no `reproduce` command"),
    };
    assert!(stdout.contains("# as ssgi render arguments"), "{stdout}");
    assert!(stdout.contains("ssgi::variants! {"), "{stdout}");
    let mut args = reproduce.split_whitespace();
    assert_eq!((args.next(), args.next()), (Some("ssgi"), Some("render")), "{reproduce}");
    let rendered = dir.join("render");
    run(Command::new(SSGI).arg("render").args(args).arg("--out").arg(&rendered), &reproduce);
    let viewer_final = png(&out.join("samples20").join("final.png"));
    let render_final = png(&rendered.join("final.png"));
    let d = differences(&viewer_final, &render_final);
    let max = d.iter().copied().max().unwrap_or(0);
    let mean = d.iter().map(|&x| f64::from(x)).sum::<f64>() / d.len() as f64;
    assert!(max <= 1 && mean < 0.05, "viewer vs `{reproduce}`: max {max}/255, mean {mean:.3}/255");
}

#[test]
fn the_viewer_shows_a_moving_scenes_motion_vectors_as_render_writes_them() {
    let (_, out, _) = view("viewer-motion", "cornell-moving", "key o\nkey F9\nwait 1\nscreenshot motion\n");
    let shown = png(&out.join("motion").join("screen.png"));
    let written = png(&out.join("motion").join("motion.png"));
    let max = differences(&shown, &written).into_iter().max().unwrap_or(0);
    assert!(max <= 1, "the window differs from motion.png by up to {max}/255");
    // The block slides sideways, the camera is still: grey everywhere but
    // on the block, which moves one way (red off its grey, green on it).
    let moving: Vec<&image::Rgb<u8>> = written.pixels().filter(|p| p.0 != [128, 128, 128]).collect();
    let pixels = (320 * 240) as usize;
    assert!(moving.len() * 100 > pixels && moving.len() * 4 < pixels, "{} of {pixels} pixels moved", moving.len());
    let sideways = moving.iter().filter(|p| p.0[1].abs_diff(128) <= 2 && p.0[0].abs_diff(128) > 20).count();
    assert!(sideways * 10 > moving.len() * 9, "{sideways} of {} moving pixels move sideways", moving.len());
}

#[test]
fn the_viewer_page_lists_every_key() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/viewer.md");
    let readme = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    for (key, what) in ssgi_tools::viewer::controls::KEYS {
        let row = format!("| `{key}` | {what} |");
        assert!(readme.contains(&row), "docs/viewer.md lacks the key row {row}");
    }
}
