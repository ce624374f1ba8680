//! `closedloop render`: frames from a scene's camera. One frame → PNG; `--frames N` → an
//! animated GIF (or, with an output containing `{}`, numbered PNGs) of the task's scripted
//! controller (or zero controls with `--policy zero`, or a trained PPO/TRPO policy's
//! deterministic actions with `--checkpoint RUN/final`) from `reset(--seed)`.

use crate::Global;
use anyhow::{Context, Result, bail};
use clap::Args;
use closedloop_core::Env;
use closedloop_data::atomic::write_file;
use closedloop_sim::render::CameraSel;
use closedloop_sim::{MujocoEnv, OffscreenCamera, Override, Scene};
use std::path::PathBuf;

/// Arguments of `render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Scene name (scenes/<name>.xml) or path to any MJCF file.
    #[arg(long)]
    pub scene: String,
    /// Camera name, or `free` for MuJoCo's default free camera.
    #[arg(long, default_value = "free")]
    pub camera: String,
    /// Image size WIDTHxHEIGHT (at most the scene's offwidth x offheight).
    #[arg(long, default_value = "128x128", value_parser = parse_size)]
    pub size: (usize, usize),
    /// Number of frames (one per control step).
    #[arg(long, default_value_t = 1)]
    pub frames: usize,
    /// Controls while rendering several frames.
    #[arg(long, value_enum, default_value_t = RenderPolicy::Scripted)]
    pub policy: RenderPolicy,
    /// Or a PPO/TRPO checkpoint (e.g. checkpoints/RUN/final) whose deterministic actions
    /// drive the scene (it must have been trained on this scene).
    #[arg(long, conflicts_with = "policy")]
    pub checkpoint: Option<PathBuf>,
    /// Also write the depth image (metres mapped to 8-bit grey, near = white) here.
    #[arg(long)]
    pub depth: Option<PathBuf>,
    /// Parameter overrides, e.g. joint.damping:joint0=0.5 (repeatable).
    #[arg(long = "override", value_name = "PARAM:OBJECT=VALUE")]
    pub overrides: Vec<Override>,
    /// Output: .png for one frame, .gif for several, or a pattern with {} for PNG frames.
    #[arg(long)]
    pub out: PathBuf,
}

/// Controls applied while rendering several frames.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum RenderPolicy {
    /// The task's scripted controller.
    Scripted,
    /// Zero controls.
    Zero,
}

/// Parses `WIDTHxHEIGHT`.
pub fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("'{s}' is not WIDTHxHEIGHT"))?;
    let p = |t: &str| {
        t.parse::<usize>()
            .map_err(|_| format!("'{t}' in '{s}' is not a positive integer"))
            .and_then(|v| {
                if v == 0 {
                    Err("size must be positive".into())
                } else {
                    Ok(v)
                }
            })
    };
    Ok((p(w)?, p(h)?))
}

/// Runs `render`.
pub fn run(g: Global, a: RenderArgs) -> Result<()> {
    let out = a.out.to_string_lossy().to_string();
    let pattern = out.contains("{}");
    let gif = out.ends_with(".gif");
    if a.frames == 0 {
        bail!("--frames must be at least 1");
    }
    if !pattern && !gif && !out.ends_with(".png") {
        bail!("--out must end in .png or .gif, or contain {{}} for numbered PNG frames");
    }
    if a.frames > 1 && !pattern && !gif {
        bail!(
            "{} frames need a .gif output or a pattern with {{}}",
            a.frames
        );
    }
    let scene = Scene::load(&a.scene)?;
    let mut env = MujocoEnv::new(&scene, &a.overrides)?;
    let trained = match &a.checkpoint {
        None => None,
        Some(dir) => {
            let p = super::ppo_run::load(dir)?;
            if p.task != scene.name {
                bail!(
                    "{} was trained on '{}', not on the scene '{}'",
                    dir.display(),
                    p.task,
                    scene.name
                );
            }
            Some(p)
        }
    };
    let cam_sel = CameraSel::by_name(env.model(), &a.camera)?;
    let (w, h) = a.size;
    let mut cam = OffscreenCamera::new(env.model(), w, h, a.depth.is_some())?;
    let mut obs = env.reset(g.seed)?;
    let pb = crate::progress::bar(a.frames as u64, "render", g.quiet || a.frames < 30);
    let mut frames = Vec::with_capacity(a.frames);
    let mut first_depth = None;
    for i in 0..a.frames {
        if i > 0 {
            let action = match (&trained, a.policy) {
                (Some(p), _) => closedloop_rl::eval::act(&p.model, &p.normalizer, &obs)?,
                (None, RenderPolicy::Scripted) => env.scripted_action(),
                (None, RenderPolicy::Zero) => vec![0.0; env.spec().action.dim()],
            };
            let step = env.step(&action)?;
            obs = step.obs.clone();
            if step.outcome.is_done() {
                obs = env.reset(g.seed.wrapping_add(i as u64))?;
            }
        }
        let img = cam.render(env.data_mut(), cam_sel)?;
        if first_depth.is_none() {
            first_depth = img.depth.clone();
        }
        frames.push(img.to_rgb_image());
        pb.inc(1);
    }
    pb.finish_and_clear();
    if pattern {
        for (i, f) in frames.iter().enumerate() {
            let path = PathBuf::from(out.replace("{}", &format!("{i:04}")));
            write_file(&path, &png_bytes(f)?)?;
        }
    } else if gif {
        write_file(&a.out, &gif_bytes(&frames, env.spec().dt_s)?)?;
    } else {
        write_file(&a.out, &png_bytes(&frames[0])?)?;
    }
    if let (Some(path), Some(depth)) = (&a.depth, first_depth) {
        write_file(path, &png_bytes(&depth_to_grey(&depth, w, h))?)?;
    }
    if !g.quiet {
        println!(
            "wrote {} frame(s) {w}x{h} from camera '{}' of {} to {}",
            a.frames, a.camera, scene.name, out
        );
    }
    Ok(())
}

fn png_bytes(img: &image::RgbImage) -> Result<Vec<u8>> {
    let mut buf = std::io::Cursor::new(Vec::new());
    img.write_to(&mut buf, image::ImageFormat::Png)
        .context("PNG encoding")?;
    Ok(buf.into_inner())
}

fn gif_bytes(frames: &[image::RgbImage], dt_s: f64) -> Result<Vec<u8>> {
    use image::codecs::gif::{GifEncoder, Repeat};
    let mut buf = Vec::new();
    {
        let mut enc = GifEncoder::new_with_speed(&mut buf, 10);
        enc.set_repeat(Repeat::Infinite).context("GIF encoding")?;
        let delay = image::Delay::from_numer_denom_ms((dt_s * 1000.0).round().max(10.0) as u32, 1);
        for f in frames {
            let rgba = image::DynamicImage::ImageRgb8(f.clone()).to_rgba8();
            enc.encode_frame(image::Frame::from_parts(rgba, 0, 0, delay))
                .context("GIF encoding")?;
        }
    }
    Ok(buf)
}

fn depth_to_grey(depth: &[f32], w: usize, h: usize) -> image::RgbImage {
    let finite = depth.iter().copied().filter(|d| d.is_finite());
    let (lo, hi) = finite.fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), d| {
        (l.min(d), h.max(d))
    });
    let span = (hi - lo).max(1e-6);
    image::RgbImage::from_fn(w as u32, h as u32, |x, y| {
        let d = depth[y as usize * w + x as usize];
        let v = (255.0 * (1.0 - (d - lo) / span)).clamp(0.0, 255.0) as u8;
        image::Rgb([v, v, v])
    })
}
