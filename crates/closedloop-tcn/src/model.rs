//! The trained object and what evaluation embeds with: a TCN (closedloop-nets) plus, for
//! shuffle & learn, its order classifier; the image → tensor conversion; embedding whole
//! sequences in batches; and the checkpoint folder (`model.safetensors` with the TCN's
//! tensors under `tcn.*`, `config.json` with kind `tcn`, the net config and the method).
//! The baselines without training — an untrained trunk, raw pixels, random vectors — are
//! [`Embedder`]s too, so every metric treats them alike.

use crate::TcnError;
use crate::dataset::SequenceSet;
use crate::sampling::FrameRef;
use burn::module::Module;
use burn::tensor::{Device, Tensor};
use closedloop_core::seed::rng_from_seed;
use closedloop_data::Checkpoint;
use closedloop_nets::convert::{tensor, values};
use closedloop_nets::{NamedTensors, OrderClassifier, Tcn, TcnConfig, load_named, named_tensors};
use std::path::{Path, PathBuf};

/// A TCN and, for shuffle & learn, its order head.
#[derive(Module, Debug)]
pub struct TcnModel {
    /// The embedding network.
    pub tcn: Tcn,
    /// Shuffle & learn's classifier (None otherwise).
    pub order: Option<OrderClassifier>,
}

/// `frames` of `set` as a `[n, 3, h, w]` tensor in [−1, 1].
pub fn images(
    set: &SequenceSet,
    frames: &[FrameRef],
    device: &Device,
) -> Result<Tensor<4>, TcnError> {
    let rgb: Vec<&[u8]> = frames
        .iter()
        .map(|f| set.sequences[f.seq].views[f.view][f.t].as_slice())
        .collect();
    rgb_tensor(&rgb, set.height, set.width, device)
}

/// RGB frames (`h × w × 3` bytes each) as a `[n, 3, h, w]` tensor in [−1, 1].
pub fn rgb_tensor(
    frames: &[&[u8]],
    h: usize,
    w: usize,
    device: &Device,
) -> Result<Tensor<4>, TcnError> {
    let mut flat = vec![0f32; frames.len() * 3 * h * w];
    for (i, rgb) in frames.iter().enumerate() {
        if rgb.len() != 3 * h * w {
            return Err(TcnError::Mismatch(format!(
                "a frame of {} bytes where {w}x{h} RGB needs {}",
                rgb.len(),
                3 * h * w
            )));
        }
        let out = &mut flat[i * 3 * h * w..(i + 1) * 3 * h * w];
        for (p, px) in rgb.chunks_exact(3).enumerate() {
            for c in 0..3 {
                out[c * h * w + p] = f32::from(px[c]) / 127.5 - 1.0;
            }
        }
    }
    Ok(tensor(flat, [frames.len(), 3, h, w], device)?)
}

/// Frames per forward pass when embedding: a whole 5 s view at 20 fps is one batch (which
/// matters on an autodiff device, where batch norm uses the batch's statistics).
pub const EMBED_BATCH: usize = 128;

/// Something that maps a frame to a vector.
pub enum Embedder {
    /// A TCN (trained or not), on an inference device: batch norm uses the running
    /// averages of training. (On an autodiff device it uses each batch's statistics, a
    /// batch being up to [`EMBED_BATCH`] frames: the per-video diagnosis of `eval tcn
    /// --batch-stats`. A TCN `with_instance_norm` normalises each frame by its own
    /// statistics on any device.)
    Net(Box<Tcn>, Device),
    /// The image itself, box-downsampled to `side × side` RGB.
    Pixels(usize),
    /// An i.i.d. Gaussian vector of this size per frame (nearest neighbours are then
    /// uniformly random frames: the thesis' "Random" baseline).
    Random(usize, u64),
}

/// Embeddings of every frame: `out[seq][view][t]`.
pub type SetEmbeddings = Vec<Vec<Vec<Vec<f32>>>>;

impl Embedder {
    /// Embeds every frame of every view of `set` (one batch per view, up to [`EMBED_BATCH`]).
    pub fn embed_set(&self, set: &SequenceSet) -> Result<SetEmbeddings, TcnError> {
        let mut out: SetEmbeddings = Vec::with_capacity(set.sequences.len());
        for (s, seq) in set.sequences.iter().enumerate() {
            let mut per_view = Vec::with_capacity(seq.views.len());
            for view in 0..seq.views.len() {
                let refs: Vec<FrameRef> = (0..seq.len())
                    .map(|t| FrameRef { seq: s, view, t })
                    .collect();
                per_view.push(self.embed(set, &refs)?);
            }
            out.push(per_view);
        }
        Ok(out)
    }

    /// Embeds the given frames of `set`.
    pub fn embed(&self, set: &SequenceSet, frames: &[FrameRef]) -> Result<Vec<Vec<f32>>, TcnError> {
        if let Embedder::Random(d, seed) = self {
            return Ok(frames
                .iter()
                .map(|f| {
                    random_vector(
                        *d,
                        *seed ^ ((f.seq as u64) << 40) ^ ((f.view as u64) << 32) ^ f.t as u64,
                    )
                })
                .collect());
        }
        let rgb: Vec<&[u8]> = frames
            .iter()
            .map(|f| set.sequences[f.seq].views[f.view][f.t].as_slice())
            .collect();
        self.embed_rgb(&rgb, set.width, set.height)
    }

    /// Embeds RGB frames of `width × height` (a random embedder draws from each frame's
    /// bytes, so equal frames get equal vectors).
    pub fn embed_rgb(
        &self,
        frames: &[&[u8]],
        width: usize,
        height: usize,
    ) -> Result<Vec<Vec<f32>>, TcnError> {
        match self {
            Embedder::Net(net, device) => {
                let mut out = Vec::with_capacity(frames.len());
                for chunk in frames.chunks(EMBED_BATCH) {
                    let e = net.forward(rgb_tensor(chunk, height, width, device)?)?;
                    let [_, d] = e.dims();
                    out.extend(values(e)?.chunks(d).map(<[f32]>::to_vec));
                }
                Ok(out)
            }
            Embedder::Pixels(side) => Ok(frames
                .iter()
                .map(|f| pixels(f, width, height, *side))
                .collect()),
            Embedder::Random(d, seed) => Ok(frames
                .iter()
                .map(|f| {
                    let h = f
                        .iter()
                        .fold(*seed, |h, &b| h.rotate_left(5) ^ u64::from(b));
                    random_vector(*d, h)
                })
                .collect()),
        }
    }
}

fn random_vector(d: usize, key: u64) -> Vec<f32> {
    let mut rng = rng_from_seed(key);
    (0..d)
        .map(|_| closedloop_core::seed::standard_normal(&mut rng) as f32)
        .collect()
}

fn pixels(rgb: &[u8], width: usize, height: usize, side: usize) -> Vec<f32> {
    let side = side.max(1);
    let mut out = vec![0f32; side * side * 3];
    let mut count = vec![0f32; side * side];
    for y in 0..height {
        for x in 0..width {
            let cell = (y * side / height) * side + x * side / width;
            count[cell] += 1.0;
            for c in 0..3 {
                out[cell * 3 + c] += f32::from(rgb[(y * width + x) * 3 + c]) / 255.0;
            }
        }
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v /= count[i / 3].max(1.0);
    }
    out
}

/// Writes a TCN checkpoint folder.
pub fn save_tcn(
    dir: &Path,
    net: &Tcn,
    net_config: &TcnConfig,
    extra: serde_json::Value,
    metrics: &serde_json::Value,
) -> Result<PathBuf, TcnError> {
    let tensors: NamedTensors = named_tensors(net)?
        .into_iter()
        .map(|(k, v)| (format!("tcn.{k}"), v))
        .collect();
    let config = serde_json::json!({
        "kind": "tcn",
        "net": net_config,
        "training": extra,
    });
    Ok(Checkpoint::save(dir, &tensors, &config, metrics)?)
}

/// Loads a TCN checkpoint onto `device`; the stored net config rebuilds the architecture
/// and every tensor must match it. `expect_embedding`, when given, must equal the stored
/// embedding size.
pub fn load_tcn(
    dir: &Path,
    device: &Device,
    expect_embedding: Option<usize>,
) -> Result<(Tcn, TcnConfig), TcnError> {
    let ck = Checkpoint::load(dir)?;
    if ck.config.get("kind").and_then(|k| k.as_str()) != Some("tcn") {
        return Err(TcnError::Mismatch(format!(
            "{}: not a TCN checkpoint (kind {:?})",
            dir.display(),
            ck.config.get("kind")
        )));
    }
    let cfg: TcnConfig = serde_json::from_value(ck.config["net"].clone())?;
    if let Some(d) = expect_embedding.filter(|d| *d != cfg.embedding) {
        return Err(TcnError::Mismatch(format!(
            "{}: the embedding has {} dimensions, {d} were expected",
            dir.display(),
            cfg.embedding
        )));
    }
    let tensors: NamedTensors = ck
        .tensors
        .into_iter()
        .filter_map(|(k, v)| k.strip_prefix("tcn.").map(|k| (k.to_string(), v)))
        .collect();
    let net = load_named(cfg.init(device)?, &tensors)?;
    Ok((net, cfg))
}
