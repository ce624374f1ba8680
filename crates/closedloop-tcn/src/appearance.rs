//! Nuisance factors of the multi-view pouring data (thesis Sec. 5.4.1: "randomised
//! backgrounds, lighting, textures"): per sequence, the colours of the three walls, the
//! table (its material multiplies the checker texture) and the source container, the two
//! lights' intensities and the fixed camera's placement (±3 cm). Colours are drawn in HSV
//! with the hue circle cut into twelve 30° bands; training sequences use eight of them and
//! held-out (validation / test) sequences the other four, so evaluation sees appearances
//! that training never did. Everything is an [`Override`] of the scene, so physics is
//! untouched. It does not randomise textures' patterns or the beads' colour (the task's
//! content).

use crate::TcnError;
use closedloop_core::seed::Rng;
use closedloop_sim::overrides::Param;
use closedloop_sim::probe::{ObjKind, names};
use closedloop_sim::{Override, Scene};
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// Which hue bands a sequence's colours come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Palette {
    /// Bands 0, 2, 3, 5, 6, 8, 9, 11 (of twelve).
    Train,
    /// Bands 1, 4, 7, 10.
    HeldOut,
}

impl Palette {
    /// Whether hue band `band` (0..12) belongs to this palette.
    pub fn has_band(self, band: usize) -> bool {
        (band % 3 == 1) == (self == Palette::HeldOut)
    }
}

/// Half-range of the fixed camera's displacement (m).
pub const CAMERA_JITTER_M: f64 = 0.03;
const WALLS: [&str; 3] = ["wall_back", "wall_left", "wall_right"];

fn hsv(h: f64, s: f64, v: f64) -> [f64; 3] {
    let c = v * s;
    let hp = (h.rem_euclid(1.0)) * 6.0;
    let x = c * (1.0 - (hp % 2.0 - 1.0).abs());
    let (r, g, b) = match hp as usize {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    [r + m, g + m, b + m]
}

/// A colour of `palette`: hue from one of its bands, saturation in [0.2, 0.7], value in
/// `value`.
pub fn colour(palette: Palette, value: (f64, f64), rng: &mut Rng) -> [f64; 3] {
    let bands: Vec<usize> = (0..12).filter(|&b| palette.has_band(b)).collect();
    let band = bands[rng.random_range(0..bands.len())];
    let hue = (band as f64 + rng.random_range(0.0..1.0)) / 12.0;
    hsv(
        hue,
        rng.random_range(0.2..0.7),
        rng.random_range(value.0..value.1),
    )
}

/// The overrides of one sequence's appearance, for the `pour_v1` scene's names: walls,
/// table material, the source's base and wall segments, the lights `sun` and `lamp`, and
/// the `fixed` camera.
pub fn sample(scene: &Scene, palette: Palette, rng: &mut Rng) -> Result<Vec<Override>, TcnError> {
    let rgba = |c: [f64; 3]| vec![c[0], c[1], c[2], 1.0];
    let mut out = Vec::new();
    for wall in WALLS {
        out.push(Override {
            param: Param::GeomRgba,
            object: wall.into(),
            value: rgba(colour(palette, (0.45, 0.95), rng)),
        });
    }
    out.push(Override {
        param: Param::MaterialRgba,
        object: "table".into(),
        value: rgba(colour(palette, (0.6, 1.0), rng)),
    });
    let cup = rgba(colour(palette, (0.35, 0.85), rng));
    let cup_geoms: Vec<String> = names(&scene.model, ObjKind::Geom)
        .into_iter()
        .filter(|g| g == "source_base" || g.starts_with("source_wall"))
        .collect();
    if cup_geoms.is_empty() {
        return Err(TcnError::Mismatch(
            "the scene has no source_base / source_wall<k> geoms to recolour".into(),
        ));
    }
    for g in cup_geoms {
        out.push(Override {
            param: Param::GeomRgba,
            object: g,
            value: cup.clone(),
        });
    }
    for (light, range) in [("sun", (0.3, 0.7)), ("lamp", (0.05, 0.45))] {
        let v = rng.random_range(range.0..range.1);
        out.push(Override {
            param: Param::LightDiffuse,
            object: light.into(),
            value: vec![v; 3],
        });
    }
    let base = Override {
        param: Param::CameraPos,
        object: "fixed".into(),
        value: vec![0.0; 3],
    }
    .current(&scene.model)?;
    out.push(Override {
        param: Param::CameraPos,
        object: "fixed".into(),
        value: base
            .iter()
            .map(|x| x + rng.random_range(-CAMERA_JITTER_M..CAMERA_JITTER_M))
            .collect(),
    });
    Ok(out)
}
