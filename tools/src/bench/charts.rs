//! The bench's charts, as SVG and PNG with the bundled font: one
//! [`Figure`] per kind of chart, drawn on either backend by [`plot`].

use super::report::label;
use super::results::{Record, Results};
use crate::Error;
use std::path::{Path, PathBuf};

/// Indices of the records on the Pareto front (no other is both faster and more accurate).
pub fn pareto_front(records: &[&Record]) -> Vec<usize> {
    pareto_front_by(records, |r| r.rmse)
}

/// The Pareto front of time against the error `error`.
pub(super) fn pareto_front_by(records: &[&Record], error: fn(&Record) -> f32) -> Vec<usize> {
    (0..records.len())
        .filter(|&i| {
            let (ms, e) = (records[i].ms, error(records[i]));
            !records
                .iter()
                .enumerate()
                .any(|(j, r)| j != i && r.ms <= ms && error(r) <= e && (r.ms < ms || error(r) < e))
        })
        .collect()
}

/// A Pareto chart per scene (x = GI ms, log; y = RMSE), as PNG and SVG.
pub fn charts(results: &Results, out: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    let scenes: std::collections::BTreeSet<String> = results.records.iter().map(|r| r.scene.clone()).collect();
    for scene in scenes {
        let records: Vec<&Record> = results.records.iter().filter(|r| r.scene == scene).collect();
        // SSAO and SSDO are judged on different quantities: one front each.
        let mut front = Vec::new();
        for method in ["ssao", "ssdo"] {
            let idx: Vec<usize> = (0..records.len()).filter(|&i| records[i].method == method).collect();
            let subset: Vec<&Record> = idx.iter().map(|&i| records[i]).collect();
            front.extend(pareto_front(&subset).into_iter().map(|k| idx[k]));
        }
        let truth = Axis { file: "pareto", y: |r| r.rmse, what: "RMSE to the ray-traced ground truth" };
        written.extend(chart(out, &scene, &records, &front, &truth)?);
        // Time against the sampling error, where the sample counts show; the
        // converged configuration is its reference (0) and is left out.
        let sampled: Vec<&Record> = records.iter().copied().filter(|r| r.rmse_vs_converged > 0.0).collect();
        let mut front = Vec::new();
        for method in ["ssao", "ssdo"] {
            let idx: Vec<usize> = (0..sampled.len()).filter(|&i| sampled[i].method == method).collect();
            let subset: Vec<&Record> = idx.iter().map(|&i| sampled[i]).collect();
            front.extend(pareto_front_by(&subset, |r| r.rmse_vs_converged).into_iter().map(|k| idx[k]));
        }
        let sampling = Axis {
            file: "sampling",
            y: |r| r.rmse_vs_converged,
            what: "sampling error (RMSE to the converged screen-space result)",
        };
        written.extend(chart(out, &scene, &sampled, &front, &sampling)?);
    }
    Ok(written)
}

/// What a chart plots against the GI time.
struct Axis {
    /// File name prefix: `<file>-<scene>.png`.
    file: &'static str,
    y: fn(&Record) -> f32,
    what: &'static str,
}

/// A chart that can draw itself on any plotters backend.
pub(super) trait Figure {
    fn draw<DB: plotters::prelude::DrawingBackend>(
        &self,
        root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static;
}

struct Pareto<'a> {
    scene: &'a str,
    records: &'a [&'a Record],
    front: &'a [usize],
    axis: &'a Axis,
}

impl Figure for Pareto<'_> {
    fn draw<DB: plotters::prelude::DrawingBackend>(
        &self,
        root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        draw_pareto(root, self.scene, self.records, self.front, self.axis)
    }
}

/// The frame every bench chart of an x from 0 against an f32 error draws its
/// series in: a chart on `area` over `x` and `y`, captioned, its mesh drawn
/// and its axes described (`[x, y]`).
pub(super) fn panel<'a, DB: plotters::prelude::DrawingBackend>(
    area: &'a plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    (caption, font): (&str, u32),
    x: std::ops::Range<f64>,
    y: std::ops::Range<f32>,
    [x_desc, y_desc]: [&str; 2],
) -> Result<Panel<'a, DB>, String>
where
    DB::ErrorType: 'static,
{
    use plotters::prelude::*;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", font))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(x, y)
        .map_err(|e| e.to_string())?;
    chart.configure_mesh().x_desc(x_desc).y_desc(y_desc).draw().map_err(|e| e.to_string())?;
    Ok(chart)
}

/// A [`panel`]'s chart.
pub(super) type Panel<'a, DB> = plotters::prelude::ChartContext<
    'a,
    DB,
    plotters::coord::cartesian::Cartesian2d<
        plotters::coord::types::RangedCoordf64,
        plotters::coord::types::RangedCoordf32,
    >,
>;

/// The legend of `chart`'s labelled series, boxed, at `position`.
pub(super) fn legend<'a, DB: plotters::prelude::DrawingBackend + 'a>(
    chart: &mut Panel<'a, DB>,
    position: plotters::prelude::SeriesLabelPosition,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    use plotters::prelude::*;
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())
}

/// One chart as SVG and PNG.
fn chart(out: &Path, scene: &str, records: &[&Record], front: &[usize], axis: &Axis) -> Result<Vec<PathBuf>, Error> {
    plot(out, &format!("{}-{scene}", axis.file), (1000, 640), &Pareto { scene, records, front, axis })
}

/// `figure` as `<file>.svg` and `<file>.png` in `out`, `w` × `h`.
pub(super) fn plot(out: &Path, file: &str, (w, h): (u32, u32), figure: &impl Figure) -> Result<Vec<PathBuf>, Error> {
    use plotters::prelude::*;
    static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
    let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    let svg = out.join(format!("{file}.svg"));
    figure
        .draw(SVGBackend::new(&svg, (w, h)).into_drawing_area())
        .map_err(|message| Error::Output { path: svg.clone(), message })?;
    let mut buffer = vec![0u8; (w * h * 3) as usize];
    let png = out.join(format!("{file}.png"));
    figure
        .draw(BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area())
        .map_err(|message| Error::Output { path: png.clone(), message })?;
    let img = image::RgbImage::from_raw(w, h, buffer)
        .ok_or_else(|| Error::Output { path: png.clone(), message: "chart buffer size".into() })?;
    // Charts are committed: the encoder's best compression (lossless) keeps them small.
    crate::output::write_atomic(&png, |tmp| {
        use image::codecs::png::{CompressionType, FilterType, PngEncoder};
        let file = std::fs::File::create(tmp).map_err(|e| e.to_string())?;
        let encoder =
            PngEncoder::new_with_quality(std::io::BufWriter::new(file), CompressionType::Best, FilterType::Adaptive);
        img.write_with_encoder(encoder).map_err(|e| e.to_string())
    })?;
    Ok(vec![svg, png])
}

fn draw_pareto<DB: plotters::prelude::DrawingBackend>(
    root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    scene: &str,
    records: &[&Record],
    front: &[usize],
    axis: &Axis,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    use plotters::prelude::*;
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let xmax = records.iter().fold(0.0f64, |b, r| b.max(r.ms)) * 1.15;
    let y = axis.y;
    let (ymin, ymax) = records.iter().fold((f32::MAX, 0.0f32), |(a, b), r| (a.min(y(r)), b.max(y(r))));
    let pad = ((ymax - ymin) * 0.1).max(1e-3);
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{scene}: GI time against {}", axis.what), ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0f64..xmax.max(1e-3), (ymin - pad).max(0.0)..ymax + pad)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("GI time, ms (median per pass, summed)")
        .y_desc(if axis.file == "pareto" { "RMSE" } else { "RMSE vs converged" })
        .draw()
        .map_err(|e| e.to_string())?;
    for (method, color) in [("ssao", BLUE), ("ssdo", RED)] {
        let pts: Vec<(f64, f32)> = records.iter().filter(|r| r.method == method).map(|r| (r.ms, y(r))).collect();
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.mix(0.6).filled())))
            .map_err(|e| e.to_string())?
            .label(method.to_uppercase())
            .legend(move |(x, y)| Circle::new((x, y), 4, color.filled()));
        let mut line: Vec<(f64, f32)> =
            front.iter().map(|&i| records[i]).filter(|r| r.method == method).map(|r| (r.ms, y(r))).collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart.draw_series(LineSeries::new(line.clone(), color.stroke_width(2))).map_err(|e| e.to_string())?;
        chart.draw_series(line.iter().map(|&p| Cross::new(p, 6, BLACK.stroke_width(2)))).map_err(|e| e.to_string())?;
    }
    for &i in front {
        let r = records[i];
        chart
            .draw_series(std::iter::once(Text::new(label(r), (r.ms, y(r)), ("sans-serif", 11))))
            .map_err(|e| e.to_string())?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}
