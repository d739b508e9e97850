//! `ssgi bench` and `ssgi tune`, in parts: the shared core (cases, the
//! ray-traced truth, judging), one module per experiment (the sweep, the
//! estimators, temporal accumulation, the in-app resolve, bent normals, the
//! back-face layer; the fetch rate and the interleaved
//! ratios they time with), the typed results, the report and the charts.

pub mod back_faces;
pub mod bent_normals;
mod charts;
mod core;
pub mod estimators;
pub mod fetch;
pub mod in_app;
pub mod ratio;
mod report;
mod results;
mod sweep;
pub mod temporal;

pub use charts::{charts, pareto_front};
pub use ratio::Ratio;
pub use report::markdown;
pub use results::{
    command_line, config_for, read_results, run_or_report, tune, write_results, BenchResults, Record, Results,
    SampleCount, TruthInfo,
};
pub use sweep::{run, Options, Sweep};
