//! Figures built from library results (no physics: only arranging numbers for plots).

use crate::report::plot::{Figure, FigureKind, Series, Style};
use anyhow::{Context, Result};
use whirl::identify::Identification;

/// The measured-versus-fitted film force increment of an identification (the paper's
/// Figs. 10–11), as one figure with f_x and f_y.
pub fn fit_figure(id: &Identification, fig_id: &str, title: &str) -> Figure {
    let t0 = id.times.first().copied().unwrap_or(0.0);
    let t: Vec<f64> = id.times.iter().map(|v| (v - t0) * 1e3).collect();
    let mut series = Vec::new();
    for (i, name) in ["f_x", "f_y"].iter().enumerate() {
        series.push(Series {
            label: format!("{name} measured"),
            x: t.clone(),
            y: id.measured[i].clone(),
            style: Style::Line,
        });
        series.push(Series {
            label: format!("{name} fitted ({})", id.basis.name()),
            x: t.clone(),
            y: id.fitted[i].clone(),
            style: Style::Dashed,
        });
    }
    Figure {
        id: fig_id.to_string(),
        title: title.to_string(),
        x_label: "time from start of fit (ms)".into(),
        y_label: "film force increment f / W (–)".into(),
        kind: FigureKind::Lines,
        series,
        log_y: false,
    }
}

/// Writes the fit figure to `path` (its stem names the SVG and PNG in its folder).
pub fn write_fit_figure(id: &Identification, path: &std::path::Path) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .context("--plot needs a file name")?;
    let fig = fit_figure(
        id,
        stem,
        &format!(
            "Measured and fitted film force, {} basis order {}",
            id.basis.name(),
            id.order
        ),
    );
    crate::report::plot::write_figure(&fig, dir)
}
