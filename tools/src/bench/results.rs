//! The bench's typed records and their `results.json`.

use super::fetch;
use super::ratio::Ratio;
use crate::Error;
use ssgi::{Adaptive, Config, Method, Outputs, SampleSet, Samples, Shader};
use std::path::{Path, PathBuf};

/// One configuration's measurements.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Record {
    pub scene: String,
    pub faces: usize,
    pub method: String,
    /// A number, or "adaptive".
    pub samples: SampleCount,
    /// Adaptive: the sample counts tiles may get.
    pub counts: Option<Vec<u32>>,
    pub budget: Option<f32>,
    /// Mean samples per covered pixel (the uniform count, or the adaptive frame's).
    pub mean_samples: f64,
    pub scale: u32,
    pub filter: u32,
    /// "separable", "2d", or "off" (kernel 1).
    #[serde(default = "two_d")]
    pub filter_mode: String,
    pub upsample: u32,
    /// "specialised" (one variant per configuration) or "generic" (samples,
    /// kernels and scale in a uniform).
    pub shader: String,
    /// The outputs the timed pipeline computed (`ssgi render --outputs`):
    /// "final", the lit composite alone through the fused resolve. The error
    /// is judged on the same frame's full-resolution signals, from a second
    /// pipeline of the same configuration.
    #[serde(default = "all_outputs")]
    pub outputs: String,
    /// Total of the GI passes, median ms per pass summed.
    pub ms: f64,
    pub gbuffer_ms: f64,
    /// Per pass: (name, median ms).
    pub passes: Vec<(String, f64)>,
    /// Errors against the ray-traced ground truth.
    pub rmse: f32,
    pub bias: f32,
    pub p99: f32,
    pub ssim: f32,
    /// RMSE against the converged screen-space result (50 samples, full
    /// resolution, unfiltered): the error the speed-ups add.
    pub rmse_vs_converged: f32,
    /// Separable filter: RMSE against the 2D filter's output of the same configuration.
    #[serde(default)]
    pub rmse_vs_2d: Option<f32>,
    pub gpu_bytes: u64,
    /// Each pass against the time its texture fetches take at the measured rate.
    #[serde(default)]
    pub fetch_bounds: Vec<fetch::PassBound>,
    /// Mean FLIP of the final image (the composite) against the composite
    /// of the ground truth's ambient light, as the PNG previews show them.
    #[serde(default)]
    pub flip: Option<f32>,
}

fn two_d() -> String {
    "2d".into()
}

/// Records from before outputs could be chosen timed every output.
fn all_outputs() -> String {
    "final,occlusion,bounce".into()
}

/// A record's samples per pixel: a count, or "adaptive" (its counts and
/// budget beside it in the record). In JSON a number or the string.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "serde_json::Value", into = "serde_json::Value")]
pub enum SampleCount {
    Uniform(u32),
    Adaptive,
}

impl From<SampleCount> for serde_json::Value {
    fn from(s: SampleCount) -> Self {
        match s {
            SampleCount::Uniform(n) => n.into(),
            SampleCount::Adaptive => "adaptive".into(),
        }
    }
}

impl TryFrom<serde_json::Value> for SampleCount {
    type Error = String;
    fn try_from(v: serde_json::Value) -> Result<Self, String> {
        match v {
            serde_json::Value::String(s) if s == "adaptive" => Ok(SampleCount::Adaptive),
            v => v
                .as_u64()
                .and_then(|n| u32::try_from(n).ok())
                .map(SampleCount::Uniform)
                .ok_or_else(|| format!("samples: {v} is neither a count nor \"adaptive\"")),
        }
    }
}

impl std::fmt::Display for SampleCount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SampleCount::Uniform(n) => write!(f, "{n}"),
            SampleCount::Adaptive => f.write_str("\"adaptive\""),
        }
    }
}

/// A scene's ground truth, as recorded.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct TruthInfo {
    pub scene: String,
    pub samples: u32,
    pub ao_noise: f32,
    pub ambient_noise: f32,
    pub cached: bool,
    pub seconds: f64,
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Results {
    /// The command line that made these results.
    #[serde(default)]
    pub command: String,
    pub device: String,
    pub width: u32,
    pub height: u32,
    pub frames: usize,
    pub ground_truth: Vec<TruthInfo>,
    /// The adapter's texture fetch rates, measured in the same run.
    #[serde(default)]
    pub fetch_rates: Vec<fetch::FetchRate>,
    pub records: Vec<Record>,
    /// Every ratio the report states, each from interleaved rounds.
    #[serde(default)]
    pub ratios: Vec<Ratio>,
}

/// The most accurate record of `scene` whose GI time fits `budget_ms`.
/// Generic records are left out: they are measured only for comparison.
pub fn tune<'a>(results: &'a Results, scene: &str, budget_ms: f64) -> Option<&'a Record> {
    results
        .records
        .iter()
        .filter(|r| r.scene == scene && r.ms <= budget_ms && r.shader == "specialised")
        .min_by(|a, b| a.rmse.total_cmp(&b.rmse))
}

/// The configuration a record was measured with.
pub fn config_for(record: &Record) -> Result<Config, Error> {
    let method: Method = record.method.parse().map_err(|e: String| Error::invalid("method", &record.method, e))?;
    let samples = match (&record.counts, record.budget) {
        (Some(c), Some(b)) => {
            Samples::Adaptive(Adaptive { counts: SampleSet::new(c)?, budget: b, ..Adaptive::default() })
        }
        _ => match record.samples {
            SampleCount::Uniform(n) => Samples::Uniform(n),
            SampleCount::Adaptive => {
                return Err(Error::invalid("samples", "adaptive", "an adaptive record without its counts and budget"))
            }
        },
    };
    Ok(Config {
        method,
        samples,
        scale: record.scale,
        filter_kernel: record.filter,
        upsample_kernel: record.upsample,
        filter_2d: record.filter_mode == "2d",
        shader: if record.shader == "generic" { Shader::Generic } else { Shader::Specialised },
        // The outputs it was timed with (records from before outputs were
        // chosen timed every output).
        outputs: record.outputs.parse().unwrap_or(Outputs::ALL),
        ..Config::default()
    })
}

/// `--report`: the results a bench wrote to `out/results.json` (`what`
/// names the kind in the error).
pub fn read_results<T: serde::de::DeserializeOwned>(out: &Path, what: &str) -> Result<T, Error> {
    let path = out.join("results.json");
    let text = std::fs::read_to_string(&path).map_err(|source| Error::Io { path: path.clone(), source })?;
    serde_json::from_str(&text).map_err(|e| Error::Output { path, message: format!("not {what} results file: {e}") })
}

/// Writes a bench's results to `out/results.json`.
pub fn write_results<T: serde::Serialize>(out: &Path, results: &T) -> Result<(), Error> {
    let path = out.join("results.json");
    std::fs::create_dir_all(out).map_err(|source| Error::Io { path: out.to_path_buf(), source })?;
    let json = serde_json::to_string_pretty(results)
        .map_err(|e| Error::Output { path: path.clone(), message: e.to_string() })?;
    crate::output::write_atomic(&path, |tmp| std::fs::write(tmp, &json).map_err(|e| e.to_string()))
}

/// This run's command line, as results record it.
pub fn command_line() -> String {
    let command: Vec<String> = std::env::args().skip(1).collect();
    format!("ssgi {}", command.join(" "))
}

/// What every bench's results do: travel as `results.json`, and report
/// themselves as `results.md` and charts.
pub trait BenchResults: serde::Serialize + serde::de::DeserializeOwned {
    /// What a results.json of this kind is, for the error when a file is not
    /// one ("a bench", "an estimator", "a temporal").
    const KIND: &'static str;
    /// The command line that made them.
    fn command_mut(&mut self) -> &mut String;
    fn markdown(&self) -> String;
    /// Writes the charts into `out`, returning their paths (none by default).
    fn charts(&self, _out: &Path) -> Result<Vec<PathBuf>, Error> {
        Ok(Vec::new())
    }
    /// One line: what was measured, given how many charts were written.
    fn summary(&self, charts: usize) -> String;
}

/// A bench run as `ssgi bench` runs it: with `report`, the results an
/// earlier run wrote to `out/results.json`; else `run`'s, stamped with this
/// command line and written there. Then results.md and the charts, from
/// those results alone.
pub fn run_or_report<R: BenchResults>(
    out: &Path,
    report: bool,
    run: impl FnOnce() -> Result<R, Error>,
) -> Result<R, Error> {
    let results = if report {
        read_results(out, R::KIND)?
    } else {
        let mut results = run()?;
        *results.command_mut() = command_line();
        write_results(out, &results)?;
        results
    };
    let path = out.join("results.md");
    let md = results.markdown();
    crate::output::write_atomic(&path, |tmp| std::fs::write(tmp, &md).map_err(|e| e.to_string()))?;
    let charts = results.charts(out)?;
    println!("{}; wrote results.md and {} charts to {}", results.summary(charts.len()), charts.len(), out.display());
    Ok(results)
}

impl BenchResults for Results {
    const KIND: &'static str = "a bench";
    fn command_mut(&mut self) -> &mut String {
        &mut self.command
    }
    fn markdown(&self) -> String {
        super::report::markdown(self)
    }
    fn charts(&self, out: &Path) -> Result<Vec<PathBuf>, Error> {
        super::charts::charts(self, out)
    }
    fn summary(&self, _: usize) -> String {
        let scenes: std::collections::BTreeSet<_> = self.records.iter().map(|r| &r.scene).collect();
        format!("{} configurations on {} scenes", self.records.len(), scenes.len())
    }
}
