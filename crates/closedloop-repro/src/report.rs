//! A reproduction's write-up: `report.md`, `results.json` and PNG plots in one folder, each
//! written atomically (a crashed run never leaves half a report).

use crate::ReproError;
use crate::plot::LinePlot;
use closedloop_data::atomic::write_file;
use std::path::{Path, PathBuf};

/// A finished reproduction.
#[derive(Debug, Clone)]
pub struct Report {
    /// Markdown body (plots are referenced by file name).
    pub markdown: String,
    /// Machine-readable results.
    pub json: serde_json::Value,
    /// PNG file name → plot.
    pub plots: Vec<(String, LinePlot)>,
}

impl Report {
    /// Writes everything into `dir` (created if missing); returns the written paths.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, ReproError> {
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
        let js = dir.join("results.json");
        write_file(&js, serde_json::to_string_pretty(&self.json)?.as_bytes())?;
        out.push(js);
        Ok(out)
    }
}
