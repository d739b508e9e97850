//! The viewer's keys: what each does to the configuration or the view. A
//! key pressed in the window and a `key` line of a script go through the
//! same [`Action::for_key`], so a script replays exactly what a user does.

use ssgi::constants::{BITMASK_STEPS, MARCH_STEPS};
use ssgi::{Adaptive, Config, Estimator, Method, Outputs, Samples, Temporal};

/// The buffer the window shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Buffer {
    /// The lit composite (`final.png`).
    Final,
    /// The method's visibility (SSAO) or open fraction (SSDO).
    Occlusion,
    /// SSDO's indirect bounce.
    Bounce,
    /// The G-buffer's world normals.
    Normals,
    /// The G-buffer's view distance, near to far across the scene's bounds.
    Depth,
    /// The importance map, one value a tile (adaptive sampling).
    Importance,
    /// The sample count each tile took (adaptive sampling).
    Tiles,
    /// The bent normal's direction (Halton estimators, temporal off).
    BentNormals,
    /// A moving scene's motion vectors: each pixel's motion on screen since
    /// the last frame, as colour (`motion.png`).
    Motion,
}

impl Buffer {
    /// In key order (F1 to F9, and Tab's cycle).
    pub const ALL: [Buffer; 9] = [
        Buffer::Final,
        Buffer::Occlusion,
        Buffer::Bounce,
        Buffer::Normals,
        Buffer::Depth,
        Buffer::Importance,
        Buffer::Tiles,
        Buffer::BentNormals,
        Buffer::Motion,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Buffer::Final => "final",
            Buffer::Occlusion => "occlusion",
            Buffer::Bounce => "bounce",
            Buffer::Normals => "normals",
            Buffer::Depth => "depth",
            Buffer::Importance => "importance",
            Buffer::Tiles => "tiles",
            Buffer::BentNormals => "bent_normals",
            Buffer::Motion => "motion",
        }
    }

    fn index(self) -> usize {
        Buffer::ALL.iter().position(|&b| b == self).unwrap_or(0)
    }
}

/// What a key does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// None → SSAO → SSDO → none.
    CycleMethod,
    /// Uniform sampling at this count.
    Samples(u32),
    /// Adaptive sampling on or off.
    ToggleAdaptive,
    /// The adaptive budget, by this many samples a pixel.
    Budget(f32),
    /// 1 → 1/2 → 1/4 → 1.
    CycleScale,
    /// 1 (off) → 3 → 5 → 7 → 9 → 1.
    CycleFilter,
    /// 3 ↔ 5.
    CycleUpsample,
    /// Temporal accumulation on or off.
    ToggleTemporal,
    /// point → thickness → reach → march at 2, 4, 8 steps → bitmask at 2,
    /// 3, 6 steps (without temporal accumulation) → point.
    CycleEstimator,
    /// The back-face layer ([`Config::back_faces`]) on or off.
    ToggleBackFaces,
    /// Show this buffer.
    Show(Buffer),
    /// The next (+1) or previous (−1) buffer.
    NextBuffer(i32),
    /// Write the files of `ssgi render` and what the window shows.
    Screenshot,
    /// Print the configuration as `ssgi render` arguments and a `variants!` grid.
    PrintConfig,
    /// The key table on screen, or not.
    ToggleHelp,
    /// All text on screen, or none (the buffer alone).
    ToggleText,
    /// The scene's own camera again.
    ResetCamera,
    Quit,
}

/// Every key: its name (as a script writes it), and what it does.
pub const KEYS: [(&str, &str); 21] = [
    ("m", "method: none, SSAO, SSDO"),
    ("1 .. 5", "10, 20, 30, 40, 50 samples (uniform)"),
    ("a", "adaptive sampling on/off (per tile, from the importance map)"),
    ("[ ]", "adaptive budget -5 / +5 samples per pixel"),
    ("s", "scale: 1, 1/2, 1/4"),
    ("f", "filter kernel: off, 3, 5, 7, 9"),
    ("u", "upsampling kernel: 2 (bilinear footprint), 3, 5"),
    ("t", "temporal accumulation on/off"),
    ("e", "estimator: point, thickness, reach, march (2, 4, 8 steps), bitmask (2, 3, 6 steps)"),
    ("b", "back-face layer on/off (thickness, march, bitmask; no temporal)"),
    ("Tab", "next buffer (Shift+Tab: previous)"),
    ("F1 .. F9", "final, occlusion, bounce, normals, depth, importance, tiles, bent normals, motion vectors"),
    ("p", "screenshot: the files of ssgi render, and screen.png"),
    ("c", "print the configuration: ssgi render arguments, variants! grid"),
    ("h", "this key table on/off"),
    ("o", "all text on/off (the buffer alone)"),
    ("r", "reset the camera"),
    ("Esc, q", "quit"),
    ("left drag", "orbit about the scene's centre"),
    ("right drag", "pan (or Shift + left drag)"),
    ("wheel", "zoom"),
];

impl Action {
    /// The action of the key named `name` (a character, lower case, or
    /// `Tab`, `F1` … `F9`, `Escape`); `shift` for Shift+Tab.
    pub fn for_key(name: &str, shift: bool) -> Option<Action> {
        Some(match name {
            "m" => Action::CycleMethod,
            "1" | "2" | "3" | "4" | "5" => Action::Samples(10 * name.parse::<u32>().ok()?),
            "a" => Action::ToggleAdaptive,
            "[" => Action::Budget(-5.0),
            "]" => Action::Budget(5.0),
            "s" => Action::CycleScale,
            "f" => Action::CycleFilter,
            "u" => Action::CycleUpsample,
            "t" => Action::ToggleTemporal,
            "e" => Action::CycleEstimator,
            "b" => Action::ToggleBackFaces,
            "Tab" => Action::NextBuffer(if shift { -1 } else { 1 }),
            "p" => Action::Screenshot,
            "c" => Action::PrintConfig,
            "h" => Action::ToggleHelp,
            "o" => Action::ToggleText,
            "r" => Action::ResetCamera,
            "q" | "Escape" => Action::Quit,
            f if f.starts_with('F') => {
                let n: usize = f[1..].parse().ok()?;
                Action::Show(*Buffer::ALL.get(n.checked_sub(1)?)?)
            }
            _ => return None,
        })
    }
}

/// What the keys change: the configuration, the buffer shown, and what a
/// toggle must restore.
pub struct Controls {
    pub config: Config,
    pub buffer: Buffer,
    pub help: bool,
    pub text: bool,
    /// The uniform count adaptive sampling returns to.
    uniform: u32,
    /// The adaptive settings it starts with.
    adaptive: Adaptive,
    /// The temporal settings `t` turns on.
    pub temporal: Temporal,
}

impl Controls {
    pub fn new(config: Config) -> Self {
        let (uniform, adaptive) = match config.samples {
            Samples::Uniform(n) => (n, Adaptive::default()),
            Samples::Adaptive(a) => (a.counts.counts()[0], a),
        };
        Controls {
            config,
            buffer: Buffer::Final,
            help: false,
            text: true,
            uniform,
            adaptive,
            temporal: config.temporal.unwrap_or_default(),
        }
    }

    /// The configuration after `action` (the view's actions leave it as it is).
    pub fn configured(&mut self, action: Action) -> Config {
        let mut c = self.config;
        let next = |list: &[u32], v: u32| list[(list.iter().position(|&x| x == v).map_or(0, |i| i + 1)) % list.len()];
        match action {
            Action::CycleMethod => {
                c.method = match c.method {
                    Method::None => Method::Ssao,
                    Method::Ssao => Method::Ssdo,
                    Method::Ssdo => Method::None,
                }
            }
            Action::Samples(n) => {
                self.uniform = n;
                c.samples = Samples::Uniform(n);
            }
            Action::ToggleAdaptive => {
                c.samples = match c.samples {
                    Samples::Uniform(_) => Samples::Adaptive(self.adaptive),
                    Samples::Adaptive(a) => {
                        self.adaptive = a;
                        Samples::Uniform(self.uniform)
                    }
                }
            }
            Action::Budget(step) => {
                if let Samples::Adaptive(a) = &mut c.samples {
                    let counts = a.counts.counts();
                    let (lo, hi) = (counts[0] as f32, counts[counts.len() - 1] as f32);
                    a.budget = (a.budget + step).clamp(lo, hi);
                }
            }
            Action::CycleScale => c.scale = next(&[1, 2, 4], c.scale),
            Action::CycleFilter => c.filter_kernel = next(&[1, 3, 5, 7, 9], c.filter_kernel),
            Action::CycleUpsample => c.upsample_kernel = next(&[2, 3, 5], c.upsample_kernel),
            Action::CycleEstimator => {
                // Temporal accumulation takes subsets of a Halton set, which the bitmask lacks.
                let usable: Vec<(Estimator, u32)> = Estimator::ALL
                    .into_iter()
                    .filter(|e| c.temporal.is_none() || e.uses_halton_set())
                    // March and the bitmask once per step count, the others (no steps, 0) once.
                    .flat_map(|e| {
                        let steps: &[u32] = match e {
                            Estimator::March => &MARCH_STEPS,
                            Estimator::Bitmask => &BITMASK_STEPS,
                            _ => &[0],
                        };
                        steps.iter().map(move |&s| (e, s))
                    })
                    .collect();
                let now = (c.estimator, c.estimator.key_steps(c.march_steps, c.bitmask_steps));
                let at = usable.iter().position(|&pair| pair == now).map_or(0, |i| i + 1);
                let (estimator, steps) = usable[at % usable.len()];
                c.estimator = estimator;
                match estimator {
                    Estimator::March => c.march_steps = steps,
                    Estimator::Bitmask => c.bitmask_steps = steps,
                    _ => {}
                }
            }
            Action::ToggleBackFaces => c.back_faces = !c.back_faces,
            Action::ToggleTemporal => {
                c.temporal = match c.temporal {
                    Some(t) => {
                        self.temporal = t;
                        None
                    }
                    None => Some(self.temporal),
                }
            }
            Action::Show(b) => self.buffer = b,
            Action::NextBuffer(step) => {
                let n = Buffer::ALL.len() as i32;
                self.buffer = Buffer::ALL[(self.buffer.index() as i32 + step).rem_euclid(n) as usize];
            }
            Action::ToggleHelp => self.help = !self.help,
            Action::ToggleText => self.text = !self.text,
            Action::Screenshot | Action::PrintConfig | Action::ResetCamera | Action::Quit => {}
        }
        c.outputs = outputs_for(self.buffer, &c);
        c
    }
}

/// What the pipeline computes for `config` while `buffer` is shown: the
/// final image through the in-app resolve (the display pass lights it, so
/// there is no full-resolution pass of ssgi's), the occlusion and bounce
/// through the upsampling, and the bent normals beside the occlusion where
/// the configuration can make them; the other buffers keep its outputs.
pub fn outputs_for(buffer: Buffer, config: &Config) -> Outputs {
    let (method, current) = (config.method, config.outputs);
    let signals = Outputs { occlusion: true, bounce: true, ..Outputs::NONE };
    match buffer {
        // Without GI the composite lights the environment alone.
        Buffer::Final if method == Method::None => Outputs::LIGHTING,
        Buffer::Final => Outputs::AMBIENT,
        Buffer::Occlusion | Buffer::Bounce => signals,
        Buffer::BentNormals if config.estimator.uses_halton_set() && config.temporal.is_none() => {
            Outputs { bent_normals: method != Method::None, ..signals }
        }
        _ if method == Method::None && current.ambient => Outputs::LIGHTING,
        _ => current,
    }
}

/// One line for the window: method, samples, estimator, scale, kernels, temporal.
pub fn summary(config: &Config) -> String {
    let samples = match config.samples {
        Samples::Uniform(n) => format!("{n} samples"),
        Samples::Adaptive(a) => format!("adaptive, budget {}", a.budget),
    };
    let method = match config.method {
        Method::None => return "no GI (direct light and environment)".into(),
        Method::Ssao => "SSAO",
        Method::Ssdo => "SSDO",
    };
    let filter = match config.filter_kernel {
        1 => "off".to_string(),
        k => format!("{k}x{k}"),
    };
    let upsample = if config.scale > 1 { format!(", upsample {0}x{0}", config.upsample_kernel) } else { String::new() };
    let temporal = match config.temporal {
        Some(t) => format!("on ({} frames)", t.max_history),
        None => "off".into(),
    };
    let back = if config.back_faces { " + back faces" } else { "" };
    let steps = match config.estimator {
        Estimator::March => format!(" ({} steps)", config.march_steps),
        Estimator::Bitmask => format!(" ({} steps)", config.bitmask_steps),
        _ => String::new(),
    };
    format!(
        "{method}, {samples}, {}{steps} estimator{back}, scale 1/{}, filter {filter}{upsample}, temporal {temporal}",
        config.estimator, config.scale
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_key_has_an_action() {
        for name in
            ["m", "1", "5", "a", "[", "]", "s", "f", "u", "t", "e", "Tab", "F1", "F9", "p", "c", "h", "o", "r", "q"]
        {
            assert!(Action::for_key(name, false).is_some(), "{name}");
        }
        assert_eq!(Action::for_key("F10", false), None);
        assert_eq!(Action::for_key("F0", false), None);
        assert_eq!(Action::for_key("6", false), None);
    }

    #[test]
    fn toggles_restore_what_they_replaced() {
        let start = Config { samples: Samples::Uniform(30), ..Config::default() };
        let mut c = Controls::new(start);
        c.config = c.configured(Action::ToggleAdaptive);
        assert!(matches!(c.config.samples, Samples::Adaptive(_)));
        c.config = c.configured(Action::Budget(5.0));
        c.config = c.configured(Action::ToggleAdaptive);
        assert_eq!(c.config.samples, Samples::Uniform(30));
        // The adaptive budget set before is kept for the next toggle.
        c.config = c.configured(Action::ToggleAdaptive);
        assert!(matches!(c.config.samples, Samples::Adaptive(a) if a.budget == 35.0));
        for _ in 0..3 {
            c.config = c.configured(Action::CycleMethod);
        }
        assert_eq!(c.config.method, start.method);
        for _ in 0..5 {
            c.config = c.configured(Action::CycleFilter);
        }
        assert_eq!(c.config.filter_kernel, start.filter_kernel);
        c.configured(Action::NextBuffer(-1));
        assert_eq!(c.buffer, Buffer::Motion);
    }

    /// `e` visits every estimator and each of march's and the bitmask's step
    /// counts, and skips the bitmask while temporal accumulation (which
    /// needs a Halton set) is on.
    #[test]
    fn the_estimator_key_skips_what_temporal_accumulation_cannot_run() {
        let visited = |temporal| {
            let mut c = Controls::new(Config { temporal, ..Config::default() });
            (0..Estimator::ALL.len() + MARCH_STEPS.len() + BITMASK_STEPS.len() - 2)
                .map(|_| {
                    c.config = c.configured(Action::CycleEstimator);
                    let steps = c.config.estimator.key_steps(c.config.march_steps, c.config.bitmask_steps);
                    (c.config.estimator, steps)
                })
                .collect::<Vec<_>>()
        };
        let all = visited(None);
        assert!(Estimator::ALL.iter().all(|e| all.iter().any(|(v, _)| v == e)), "{all:?}");
        assert!(MARCH_STEPS.iter().all(|&n| all.contains(&(Estimator::March, n))), "{all:?}");
        assert!(BITMASK_STEPS.iter().all(|&n| all.contains(&(Estimator::Bitmask, n))), "{all:?}");
        // Back where it started: the cycle has one entry a step count.
        assert_eq!(all.last(), Some(&(Config::default().estimator, Config::default().march_steps)), "{all:?}");
        let with_temporal = visited(Some(ssgi::Temporal::default()));
        assert!(!with_temporal.iter().any(|(e, _)| *e == Estimator::Bitmask), "{with_temporal:?}");
        assert!(with_temporal.iter().any(|(e, _)| *e == Estimator::Point), "{with_temporal:?}");
    }
}
