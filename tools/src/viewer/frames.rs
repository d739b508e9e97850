//! What `frames.json` records of a `ssgi view` run: every frame's times,
//! every event, and each configuration's steady frames summed up.

use crate::timing;

/// One frame's times, as frames.json records them.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FrameRecord {
    pub frame: u32,
    /// This frame, from its start to the end of its present (the G-buffer,
    /// the GI, the display pass, present, and the viewer's own work), ms.
    pub frame_ms: f64,
    /// From this frame's start to the next's (events, script and
    /// screenshots included), ms; null for the last.
    pub interval_ms: Option<f64>,
    /// The G-buffer's time (the scene's raster passes).
    pub gbuffer_ms: f64,
    /// The GI passes' time, summed.
    pub gi_ms: f64,
    /// The display pass, present and the wait for them.
    pub display_ms: f64,
    pub buffer: &'static str,
    /// The GI passes it ran (with the final image shown, none at full
    /// resolution: the display pass lights it with the in-app resolve).
    pub passes: Vec<&'static str>,
    /// Variants compiled before this frame (its configuration's first frame).
    pub compiled: usize,
    pub config: String,
}

/// What happened, in order, as frames.json records it.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Event {
    /// The frame it happened before.
    pub frame: u32,
    pub kind: &'static str,
    pub detail: String,
    /// `compiled`: the variants it compiled (none: a switch to known ones).
    pub variants: Vec<&'static str>,
    /// `compiled`: building the pipeline and its first (warm-up) frame, ms.
    pub ms: Option<f64>,
}

/// The steady frames of a run (each configuration's after its first),
/// as frames.json sums them up: quartiles (25 %, median, 75 %).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Steady {
    pub config: String,
    pub frames: usize,
    /// Each frame's time over its G-buffer + GI time.
    pub frame_over_work: [f64; 3],
    pub display_ms: [f64; 3],
    pub frame_ms: [f64; 3],
}

impl Steady {
    pub(super) fn of(records: &[&FrameRecord], config: &str) -> Self {
        let quartiles = |f: fn(&FrameRecord) -> f64| -> [f64; 3] {
            let mut v: Vec<f64> = records.iter().map(|r| f(r)).collect();
            v.sort_by(|a, b| a.total_cmp(b));
            [0.25, 0.5, 0.75].map(|q| timing::quantile(&v, q))
        };
        Steady {
            config: config.to_string(),
            frames: records.len(),
            frame_over_work: quartiles(|r| r.frame_ms / (r.gbuffer_ms + r.gi_ms)),
            display_ms: quartiles(|r| r.display_ms),
            frame_ms: quartiles(|r| r.frame_ms),
        }
    }
}
