//! A reproduction's write-up: `report.md`, `results.json` and PNG plots in one folder, each
//! written atomically (a crashed run never leaves half a report).

use crate::ReproError;
use crate::bars::BarChart;
use crate::frames::FrameGrid;
use crate::heatmap::HeatMaps;
use crate::plot::LinePlot;
use crate::scatter::Scatter;
use crate::visits::VisitMaps;
use closedloop_data::atomic::write_file;
use std::path::{Path, PathBuf};

/// One PNG of a report.
#[derive(Debug, Clone)]
pub enum Figure {
    /// Curves with ±std bands.
    Lines(LinePlot),
    /// Matrix heat maps.
    Heat(HeatMaps),
    /// Horizontal bars.
    Bars(BarChart),
    /// Camera frames.
    Frames(FrameGrid),
    /// Grouped 2-D points.
    Scatter(Scatter),
    /// 2-D visitation histograms.
    Visits(VisitMaps),
}

impl Figure {
    /// Renders to a PNG.
    pub fn render(&self, path: &Path) -> Result<(), ReproError> {
        match self {
            Figure::Lines(p) => p.render(path),
            Figure::Heat(h) => h.render(path),
            Figure::Bars(b) => b.render(path),
            Figure::Frames(f) => f.render(path),
            Figure::Scatter(s) => s.render(path),
            Figure::Visits(v) => v.render(path),
        }
    }
}

impl From<LinePlot> for Figure {
    fn from(p: LinePlot) -> Self {
        Figure::Lines(p)
    }
}

impl From<BarChart> for Figure {
    fn from(b: BarChart) -> Self {
        Figure::Bars(b)
    }
}

impl From<FrameGrid> for Figure {
    fn from(f: FrameGrid) -> Self {
        Figure::Frames(f)
    }
}

impl From<Scatter> for Figure {
    fn from(s: Scatter) -> Self {
        Figure::Scatter(s)
    }
}

impl From<VisitMaps> for Figure {
    fn from(v: VisitMaps) -> Self {
        Figure::Visits(v)
    }
}

impl From<HeatMaps> for Figure {
    fn from(h: HeatMaps) -> Self {
        Figure::Heat(h)
    }
}

/// A finished reproduction.
#[derive(Debug, Clone)]
pub struct Report {
    /// Markdown body (plots are referenced by file name).
    pub markdown: String,
    /// Machine-readable results.
    pub json: serde_json::Value,
    /// PNG file name → figure.
    pub plots: Vec<(String, Figure)>,
}

impl Report {
    /// Writes everything into `dir` (created if missing), the JSON as `results.json`;
    /// returns the written paths.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, ReproError> {
        self.write_as(dir, "results.json")
    }

    /// As [`Report::write`], with the JSON file called `json_name`.
    pub fn write_as(&self, dir: &Path, json_name: &str) -> Result<Vec<PathBuf>, ReproError> {
        std::fs::create_dir_all(dir)
            .map_err(|e| ReproError::Usage(format!("{}: {e}", dir.display())))?;
        let mut out = Vec::new();
        for (name, plot) in &self.plots {
            let target = dir.join(name);
            let tmp = dir.join(format!(".{name}.tmp.png"));
            plot.render(&tmp)?;
            std::fs::rename(&tmp, &target)
                .map_err(|e| ReproError::Usage(format!("{}: {e}", target.display())))?;
            out.push(target);
        }
        let md = dir.join("report.md");
        write_file(&md, self.markdown.as_bytes())?;
        out.push(md);
        let js = dir.join(json_name);
        write_file(&js, serde_json::to_string_pretty(&self.json)?.as_bytes())?;
        out.push(js);
        Ok(out)
    }
}
