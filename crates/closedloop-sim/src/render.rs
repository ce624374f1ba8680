//! Offscreen rendering through EGL (mujoco-rs's renderer): RGB and depth images from any
//! named camera, or MuJoCo's default free camera. On CPU machines EGL is Mesa's software
//! driver (llvmpipe); on GPU machines the NVIDIA driver's EGL is used, with no code change.
//!
//! The renderer holds an OpenGL context, which is bound to the thread that made it, so an
//! [`OffscreenCamera`] is `!Send`: make one per thread. [`project`] is the pinhole model of
//! a MuJoCo camera, used to check that objects appear where they should.

use crate::SimError;
use crate::probe::{ObjKind, lookup, model_name};
use crate::task::Data;
use mujoco_rs::prelude::{MjModel, MjvCamera};
use mujoco_rs::renderer::MjRenderer;

/// Which camera to render from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CameraSel {
    /// A camera of the model, by id.
    Fixed(usize),
    /// MuJoCo's default free camera looking at the model's centre.
    Free,
}

impl CameraSel {
    /// Resolves a camera name; `free` selects the free camera.
    pub fn by_name(model: &MjModel, name: &str) -> Result<Self, SimError> {
        if name == "free" {
            return Ok(CameraSel::Free);
        }
        lookup(model, ObjKind::Camera, name).map(CameraSel::Fixed)
    }
}

/// One rendered frame. Rows run top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraImage {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// RGB bytes, `height × width × 3`.
    pub rgb: Vec<u8>,
    /// Depth in metres along the optical axis, `height × width`, when requested.
    pub depth: Option<Vec<f32>>,
}

impl CameraImage {
    /// The RGB triple at pixel column `u`, row `v`.
    pub fn pixel(&self, u: usize, v: usize) -> [u8; 3] {
        let i = 3 * (v * self.width + u);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// As an `image` buffer, for PNG/GIF encoding.
    pub fn to_rgb_image(&self) -> image::RgbImage {
        image::RgbImage::from_raw(self.width as u32, self.height as u32, self.rgb.clone())
            .unwrap_or_else(|| image::RgbImage::new(self.width as u32, self.height as u32))
    }
}

/// An offscreen renderer of a fixed size for one model.
pub struct OffscreenCamera {
    renderer: MjRenderer,
    width: usize,
    height: usize,
    depth: bool,
}

impl std::fmt::Debug for OffscreenCamera {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "OffscreenCamera({}x{}, depth {})",
            self.width, self.height, self.depth
        )
    }
}

impl OffscreenCamera {
    /// A renderer of `width × height` pixels; the size must fit the model's offscreen buffer
    /// (`<visual><global offwidth offheight>`).
    pub fn new(
        model: &MjModel,
        width: usize,
        height: usize,
        depth: bool,
    ) -> Result<Self, SimError> {
        let global = &model.vis().global;
        let (max_w, max_h) = (
            global.offwidth.max(0) as usize,
            global.offheight.max(0) as usize,
        );
        if width == 0 || height == 0 || width > max_w || height > max_h {
            return Err(SimError::ImageTooLarge {
                width,
                height,
                max_width: max_w,
                max_height: max_h,
                model: model_name(model),
            });
        }
        let renderer = MjRenderer::builder()
            .width(width as u32)
            .height(height as u32)
            .rgb(true)
            .depth(depth)
            .build(model)
            .map_err(|e| {
                SimError::Render(format!(
                    "{e} ({e:?}); is EGL installed? run scripts/setup.sh"
                ))
            })?;
        Ok(Self {
            renderer,
            width,
            height,
            depth,
        })
    }

    /// Image width.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Image height.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Renders the current state of `data` from `camera`.
    pub fn render(&mut self, data: &mut Data, camera: CameraSel) -> Result<CameraImage, SimError> {
        let cam = match camera {
            CameraSel::Fixed(id) => {
                if id >= data.model().ffi().ncam as usize {
                    return Err(SimError::Render(format!("camera id {id} out of range")));
                }
                MjvCamera::new_fixed(id)
            }
            CameraSel::Free => MjvCamera::new_free(data.model()),
        };
        self.renderer.set_camera(cam);
        self.renderer
            .sync_data(data)
            .map_err(|e| SimError::Render(e.to_string()))?;
        self.renderer
            .render()
            .map_err(|e| SimError::Render(e.to_string()))?;
        let rgb = self
            .renderer
            .rgb_flat()
            .ok_or_else(|| SimError::Render("no RGB buffer".into()))?
            .to_vec();
        let depth = if self.depth {
            self.renderer.depth_flat().map(<[f32]>::to_vec)
        } else {
            None
        };
        Ok(CameraImage {
            width: self.width,
            height: self.height,
            rgb,
            depth,
        })
    }
}

/// A thread's cameras, keyed by (model key, width, height).
type ThreadCameras = std::cell::RefCell<Vec<((usize, usize, usize), OffscreenCamera)>>;

thread_local! {
    static CAMERAS: ThreadCameras = const { std::cell::RefCell::new(Vec::new()) };
}

/// Renders `data` from `camera` with this thread's camera for the model and size, made on
/// first use and kept for the thread's lifetime (an EGL context is bound to its thread, so
/// worker threads that step environments in parallel each get their own).
pub fn render_on_thread(
    data: &mut Data,
    camera: CameraSel,
    width: usize,
    height: usize,
) -> Result<CameraImage, SimError> {
    // The geom and body counts guard against a new model reusing a freed one's address.
    let f = data.model().ffi();
    let key = (
        f as *const _ as usize ^ ((f.ngeom as usize) << 48) ^ ((f.nbody as usize) << 40),
        width,
        height,
    );
    CAMERAS.with(|cams| {
        let mut cams = cams.borrow_mut();
        let i = match cams.iter().position(|(k, _)| *k == key) {
            Some(i) => i,
            None => {
                let cam = OffscreenCamera::new(data.model(), width, height, false)?;
                cams.push((key, cam));
                cams.len() - 1
            }
        };
        cams[i].1.render(data, camera)
    })
}

/// Projects a world point into pixel coordinates (u right, v down, origin top-left) of
/// camera `cam` for an image of `width × height`; `None` behind the camera. MuJoCo cameras
/// look along their −z axis with +y up; `fovy` is the vertical field of view in degrees.
pub fn project(
    data: &Data,
    cam: usize,
    point: [f64; 3],
    width: usize,
    height: usize,
) -> Option<(f64, f64)> {
    let pos = data.cam_xpos()[cam];
    let r = data.cam_xmat()[cam];
    let d = [point[0] - pos[0], point[1] - pos[1], point[2] - pos[2]];
    let c = |j: usize| r[j] * d[0] + r[3 + j] * d[1] + r[6 + j] * d[2];
    let (xc, yc, zc) = (c(0), c(1), c(2));
    if zc >= 0.0 {
        return None;
    }
    let fovy = data.model().cam_fovy()[cam].to_radians();
    let f = 0.5 * height as f64 / (0.5 * fovy).tan();
    Some((
        0.5 * width as f64 + f * xc / -zc,
        0.5 * height as f64 - f * yc / -zc,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{MujocoEnv, Scene};
    use closedloop_core::Env;

    fn is_red(p: [u8; 3]) -> bool {
        p[0] > 100 && p[0] as u16 > 3 * p[1] as u16 && p[0] as u16 > 3 * p[2] as u16
    }

    /// The red target is drawn where the pinhole projection of its mocap position says, in
    /// both cameras, and the depth there matches the camera-to-target distance.
    #[test]
    fn target_appears_where_the_camera_model_projects_it() {
        let scene = Scene::load("reacher_v1").expect("scene");
        let mut env = MujocoEnv::new(&scene, &[]).expect("env");
        env.reset(2).expect("reset");
        let (w, h) = (160, 120);
        let mut cam = OffscreenCamera::new(env.model(), w, h, true).expect("EGL renderer");
        let target = env
            .model()
            .name_to_id(mujoco_rs::prelude::MjtObjBase::mjOBJ_BODY, "target")
            .expect("target");
        for name in ["top", "side"] {
            let sel = CameraSel::by_name(env.model(), name).expect("camera");
            let CameraSel::Fixed(id) = sel else {
                unreachable!()
            };
            let img = cam.render(env.data_mut(), sel).expect("render");
            assert_eq!(img.rgb.len(), w * h * 3);
            let p = env.data().xpos()[target];
            let (u, v) = project(env.data(), id, p, w, h).expect("in front of the camera");
            let px = img.pixel(u.round() as usize, v.round() as usize);
            assert!(
                is_red(px),
                "{name}: pixel at target ({u:.1},{v:.1}) is {px:?}"
            );
            let depth = img.depth.as_ref().expect("depth")
                [v.round() as usize * w + u.round() as usize] as f64;
            let cpos = env.data().cam_xpos()[id];
            let range =
                ((p[0] - cpos[0]).powi(2) + (p[1] - cpos[1]).powi(2) + (p[2] - cpos[2]).powi(2))
                    .sqrt();
            assert!(
                depth < range && depth > range - 0.05,
                "{name}: depth {depth} vs range {range}"
            );
            let red = img
                .rgb
                .chunks(3)
                .filter(|c| is_red([c[0], c[1], c[2]]))
                .count();
            assert!(red > 4 && red < w * h / 10, "{name}: {red} red pixels");
        }
        assert!(matches!(
            OffscreenCamera::new(env.model(), 4096, 64, false),
            Err(SimError::ImageTooLarge { .. })
        ));
        assert!(
            CameraSel::by_name(env.model(), "nope")
                .unwrap_err()
                .to_string()
                .contains("top, side")
        );
    }

    /// Appearance overrides change what a camera sees and nothing else: one camera renders
    /// two models that differ in a wall's colour and a light's, and only the overridden
    /// model's image turns red.
    #[test]
    fn appearance_overrides_recolour_the_image() {
        let scene = Scene::load("pour_v1").expect("scene");
        let ovs: Vec<crate::Override> = [
            "geom.rgba:wall_left=1,0,0,1",
            "light.diffuse:sun=0.9,0.9,0.9",
        ]
        .iter()
        .map(|s| s.parse().expect("parses"))
        .collect();
        let mut plain = MujocoEnv::new(&scene, &[]).expect("env");
        let mut red = MujocoEnv::new(&scene, &ovs).expect("env");
        plain.reset(0).expect("reset");
        red.reset(0).expect("reset");
        assert_eq!(plain.get_state(), red.get_state(), "physics untouched");
        let (w, h) = (64, 48);
        let mut cam = OffscreenCamera::new(plain.model(), w, h, false).expect("EGL renderer");
        let sel = CameraSel::by_name(plain.model(), "moving").expect("camera");
        let count = |img: &CameraImage| {
            img.rgb
                .chunks(3)
                .filter(|c| is_red([c[0], c[1], c[2]]))
                .count()
        };
        let a = count(&cam.render(plain.data_mut(), sel).expect("render"));
        let b = count(&cam.render(red.data_mut(), sel).expect("render"));
        assert!(
            a < w * h / 50 && b > w * h / 10,
            "red pixels: plain {a}, overridden {b}"
        );
        assert!(
            "geom.rgba:wall_left=2,0,0,1"
                .parse::<crate::Override>()
                .expect("parses")
                .validate()
                .is_err()
        );
    }
}
