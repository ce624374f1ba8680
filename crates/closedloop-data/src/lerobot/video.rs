//! Video features of LeRobot v3.0 datasets (`dtype: video`, LeRobot's default for cameras).
//!
//! A camera's frames live in MP4 files under the `video_path` template
//! (`videos/<key>/chunk-XXX/file-YYY.mp4`), several episodes per file one after another; an
//! episode's frames are those between its `videos/<key>/from_timestamp` and `to_timestamp`
//! in the episode table, and the frame of a data row is the one shown at
//! `from_timestamp + timestamp`, matched to within [`TIMESTAMP_TOLERANCE_S`] as LeRobot's
//! own decoder does (a row with no frame there is an error, not a nearest guess).
//!
//! Decoding and encoding go through FFmpeg's own libraries (libavformat, libavcodec,
//! libswscale, through `ffmpeg-next`, from Debian's packages), so every codec the system's
//! FFmpeg decodes is read: LeRobot's default AV1 (`libsvtav1` written, `libdav1d` read),
//! H.264, HEVC. Frames come out as RGB8, row-major `[height, width, 3]`. [`encode`] writes
//! frames the way LeRobot's encoder does (AV1 through `libsvtav1`, `yuv420p`, GOP 2,
//! CRF 30). Video compression is lossy: decoded frames are close to, not equal to, the
//! frames that were encoded. Audio streams are ignored.

use crate::DataError;
use ffmpeg::format::Pixel;
use ffmpeg::software::scaling::{context::Context as Scaler, flag::Flags};
use ffmpeg::util::frame::video::Video as Frame;
use ffmpeg_next as ffmpeg;
use std::path::Path;
use std::sync::OnceLock;

/// How far (s) a decoded frame's time may be from the time a data row asks for
/// (LeRobot's default `tolerance_s`).
pub const TIMESTAMP_TOLERANCE_S: f64 = 1e-4;

/// The codec [`encode`] uses by default (LeRobot's default `vcodec`).
pub const DEFAULT_CODEC: &str = "libsvtav1";

/// Every frame of a video file, decoded to RGB8.
#[derive(Debug, Clone, PartialEq)]
pub struct DecodedVideo {
    /// Frame width in pixels.
    pub width: usize,
    /// Frame height in pixels.
    pub height: usize,
    /// The codec's FFmpeg name (`av1`, `h264`, ...).
    pub codec: String,
    /// Each frame's presentation time (s), ascending.
    pub times: Vec<f64>,
    /// Each frame's RGB8 pixels, `height × width × 3` bytes.
    pub frames: Vec<Vec<u8>>,
}

impl DecodedVideo {
    /// The index of the frame shown at `t` seconds, if one lies within
    /// [`TIMESTAMP_TOLERANCE_S`] of it.
    pub fn frame_at(&self, t: f64) -> Option<usize> {
        let i = self.times.partition_point(|&x| x < t);
        [i.checked_sub(1), Some(i)]
            .into_iter()
            .flatten()
            .filter(|&k| k < self.times.len())
            .min_by(|&a, &b| {
                (self.times[a] - t)
                    .abs()
                    .total_cmp(&(self.times[b] - t).abs())
            })
            .filter(|&k| (self.times[k] - t).abs() <= TIMESTAMP_TOLERANCE_S)
    }
}

/// Starts FFmpeg once per process; every call reports the outcome of that start (a
/// failed start is not forgotten by later calls).
fn init() -> Result<(), DataError> {
    static INIT: OnceLock<Result<(), String>> = OnceLock::new();
    INIT.get_or_init(|| {
        let started = ffmpeg::init().map_err(|e| format!("FFmpeg failed to start: {e}"));
        // Failures come back as errors naming the file; FFmpeg's own log would repeat them.
        ffmpeg::log::set_level(ffmpeg::log::Level::Quiet);
        started
    })
    .clone()
    .map_err(DataError::Video)
}

fn err(path: &Path, what: &str, e: ffmpeg::Error) -> DataError {
    DataError::Invalid {
        path: path.to_path_buf(),
        message: format!("video: {what}: {e}"),
    }
}

/// Copies an RGB24 frame's rows (FFmpeg pads each row to its line size).
fn packed_rgb(frame: &Frame) -> Vec<u8> {
    let (w, h, stride) = (
        frame.width() as usize,
        frame.height() as usize,
        frame.stride(0),
    );
    let data = frame.data(0);
    let mut out = Vec::with_capacity(w * h * 3);
    for row in 0..h {
        out.extend_from_slice(&data[row * stride..row * stride + w * 3]);
    }
    out
}

/// Decodes every frame of the first video stream of `path`.
pub fn decode(path: &Path) -> Result<DecodedVideo, DataError> {
    init()?;
    let mut input = ffmpeg::format::input(path).map_err(|e| err(path, "cannot open", e))?;
    let stream = input
        .streams()
        .best(ffmpeg::media::Type::Video)
        .ok_or_else(|| DataError::Invalid {
            path: path.to_path_buf(),
            message: "video: the file holds no video stream".into(),
        })?;
    let (index, time_base) = (stream.index(), stream.time_base());
    let context = ffmpeg::codec::context::Context::from_parameters(stream.parameters())
        .map_err(|e| err(path, "unreadable stream parameters", e))?;
    let id = context.id();
    // FFmpeg's native AV1 decoder needs a hardware accelerator; dav1d is the software one.
    let dav1d = (id == ffmpeg::codec::Id::AV1)
        .then(|| ffmpeg::decoder::find_by_name("libdav1d"))
        .flatten();
    let no_decoder = |e| err(path, &format!("no decoder for {id:?} in this FFmpeg"), e);
    let codec = dav1d
        .or_else(|| ffmpeg::decoder::find(id))
        .ok_or(ffmpeg::Error::DecoderNotFound)
        .map_err(no_decoder)?;
    let opened = context.decoder().open_as(codec).map_err(no_decoder)?;
    let mut decoder = opened
        .video()
        .map_err(|e| err(path, "not a video decoder", e))?;
    let (width, height) = (decoder.width() as usize, decoder.height() as usize);
    let mut scaler: Option<(Pixel, Scaler)> = None;
    let mut out = DecodedVideo {
        width,
        height,
        codec: format!("{id:?}").to_lowercase(),
        times: Vec::new(),
        frames: Vec::new(),
    };
    let seconds =
        |ts: i64| ts as f64 * f64::from(time_base.numerator()) / f64::from(time_base.denominator());
    let mut drain =
        |decoder: &mut ffmpeg::decoder::Video, out: &mut DecodedVideo| -> Result<(), DataError> {
            let mut frame = Frame::empty();
            while decoder.receive_frame(&mut frame).is_ok() {
                if frame.width() as usize != width || frame.height() as usize != height {
                    return Err(DataError::Invalid {
                        path: path.to_path_buf(),
                        message: format!(
                            "video: frame {} is {}x{}, the stream's first is {width}x{height}",
                            out.frames.len(),
                            frame.width(),
                            frame.height()
                        ),
                    });
                }
                if scaler.as_ref().is_none_or(|(f, _)| *f != frame.format()) {
                    let s = Scaler::get(
                        frame.format(),
                        frame.width(),
                        frame.height(),
                        Pixel::RGB24,
                        frame.width(),
                        frame.height(),
                        Flags::BILINEAR,
                    )
                    .map_err(|e| err(path, "no conversion to RGB", e))?;
                    scaler = Some((frame.format(), s));
                }
                let mut rgb = Frame::empty();
                if let Some((_, s)) = scaler.as_mut() {
                    s.run(&frame, &mut rgb)
                        .map_err(|e| err(path, "conversion to RGB failed", e))?;
                }
                let ts = frame
                    .timestamp()
                    .or(frame.pts())
                    .unwrap_or(out.frames.len() as i64);
                out.times.push(seconds(ts));
                out.frames.push(packed_rgb(&rgb));
            }
            Ok(())
        };
    for (s, packet) in input.packets() {
        if s.index() == index {
            decoder.send_packet(&packet).map_err(|e| {
                err(
                    path,
                    &format!("corrupt packet after frame {}", out.frames.len()),
                    e,
                )
            })?;
            drain(&mut decoder, &mut out)?;
        }
    }
    decoder
        .send_eof()
        .map_err(|e| err(path, "cannot flush the decoder", e))?;
    drain(&mut decoder, &mut out)?;
    if out.frames.is_empty() {
        return Err(DataError::Invalid {
            path: path.to_path_buf(),
            message: "video: no frame could be decoded".into(),
        });
    }
    // Presentation order (B-frames arrive out of order).
    let mut order: Vec<usize> = (0..out.times.len()).collect();
    order.sort_by(|&a, &b| out.times[a].total_cmp(&out.times[b]));
    out.times = order.iter().map(|&i| out.times[i]).collect();
    let mut frames: Vec<Option<Vec<u8>>> = out.frames.into_iter().map(Some).collect();
    out.frames = order.iter().filter_map(|&i| frames[i].take()).collect();
    Ok(out)
}

/// Writes `frames` (RGB8, `height × width × 3` bytes each) to the MP4 file `path` at `fps`
/// frames per second with `codec` (an FFmpeg encoder name, e.g. [`DEFAULT_CODEC`]), frame
/// `k` shown at `k / fps` s. yuv420p needs even sizes; SVT-AV1 needs at least 64×64.
pub fn encode(
    path: &Path,
    width: usize,
    height: usize,
    fps: u32,
    codec: &str,
    frames: &[&[u8]],
) -> Result<(), DataError> {
    init()?;
    if width % 2 == 1 || height % 2 == 1 || fps == 0 {
        return Err(DataError::Usage(format!(
            "video: {width}x{height} at {fps} fps cannot be encoded as yuv420p (even sizes, fps > 0)"
        )));
    }
    if let Some((k, f)) = frames
        .iter()
        .enumerate()
        .find(|(_, f)| f.len() != width * height * 3)
    {
        return Err(DataError::Usage(format!(
            "video: frame {k} has {} bytes, {width}x{height} RGB needs {}",
            f.len(),
            width * height * 3
        )));
    }
    let encoder_codec = ffmpeg::encoder::find_by_name(codec)
        .ok_or_else(|| DataError::Video(format!("this FFmpeg has no '{codec}' encoder")))?;
    let mut output = ffmpeg::format::output(path).map_err(|e| err(path, "cannot create", e))?;
    let global_header = output
        .format()
        .flags()
        .contains(ffmpeg::format::Flags::GLOBAL_HEADER);
    let rate = ffmpeg::Rational(fps as i32, 1);
    let time_base = ffmpeg::Rational(1, fps as i32);
    let mut enc = ffmpeg::codec::context::Context::new_with_codec(encoder_codec)
        .encoder()
        .video()
        .map_err(|e| err(path, "not a video encoder", e))?;
    enc.set_width(width as u32);
    enc.set_height(height as u32);
    enc.set_format(Pixel::YUV420P);
    enc.set_time_base(time_base);
    enc.set_frame_rate(Some(rate));
    if global_header {
        enc.set_flags(ffmpeg::codec::Flags::GLOBAL_HEADER);
    }
    let mut options = ffmpeg::Dictionary::new();
    options.set("g", "2");
    options.set("crf", "30");
    if codec == "libsvtav1" {
        options.set("preset", "12");
    }
    let mut enc = enc
        .open_as_with(encoder_codec, options)
        .map_err(|e| err(path, &format!("cannot open the {codec} encoder"), e))?;
    {
        let mut stream = output
            .add_stream(encoder_codec)
            .map_err(|e| err(path, "cannot add a stream", e))?;
        stream.set_parameters(&enc);
        stream.set_time_base(time_base);
        stream.set_avg_frame_rate(rate);
    }
    output
        .write_header()
        .map_err(|e| err(path, "cannot write the header", e))?;
    let stream_tb = output.stream(0).map(|s| s.time_base()).unwrap_or(time_base);
    let mut scaler = Scaler::get(
        Pixel::RGB24,
        width as u32,
        height as u32,
        Pixel::YUV420P,
        width as u32,
        height as u32,
        Flags::BILINEAR,
    )
    .map_err(|e| err(path, "no conversion from RGB", e))?;
    let write = |enc: &mut ffmpeg::encoder::Video,
                 output: &mut ffmpeg::format::context::Output|
     -> Result<(), DataError> {
        let mut packet = ffmpeg::Packet::empty();
        while enc.receive_packet(&mut packet).is_ok() {
            packet.set_stream(0);
            packet.rescale_ts(time_base, stream_tb);
            packet
                .write_interleaved(output)
                .map_err(|e| err(path, "cannot write a packet", e))?;
        }
        Ok(())
    };
    let mut rgb = Frame::new(Pixel::RGB24, width as u32, height as u32);
    for (k, pixels) in frames.iter().enumerate() {
        let stride = rgb.stride(0);
        let data = rgb.data_mut(0);
        for row in 0..height {
            data[row * stride..row * stride + width * 3]
                .copy_from_slice(&pixels[row * width * 3..(row + 1) * width * 3]);
        }
        let mut yuv = Frame::empty();
        scaler
            .run(&rgb, &mut yuv)
            .map_err(|e| err(path, "conversion to yuv420p failed", e))?;
        yuv.set_pts(Some(k as i64));
        enc.send_frame(&yuv)
            .map_err(|e| err(path, &format!("cannot encode frame {k}"), e))?;
        write(&mut enc, &mut output)?;
    }
    enc.send_eof()
        .map_err(|e| err(path, "cannot flush the encoder", e))?;
    write(&mut enc, &mut output)?;
    output
        .write_trailer()
        .map_err(|e| err(path, "cannot finish the file", e))
}
