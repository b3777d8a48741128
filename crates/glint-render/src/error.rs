//! The renderer's error type, [`RenderError`].

use thiserror::Error;

/// Everything the renderer reports instead of panicking.
#[derive(Debug, Error)]
pub enum RenderError {
    /// No backend tried (`GLINT_BACKEND`, `WGPU_BACKEND` or the defaults) offered an adapter.
    #[error(
        "no GPU adapter found for backends {backends}: rendering needs a Vulkan or GL driver. \
         On a machine without a GPU install Mesa's software drivers \
         (`apt-get install mesa-vulkan-drivers`) or pick a backend with GLINT_BACKEND=vulkan|gl"
    )]
    NoAdapter {
        /// The backends tried, in order (their `Debug` forms joined by ", then ").
        backends: String,
    },
    /// `GLINT_BACKEND` is set to a name Glint does not know; holds the value as set.
    #[error("unknown GLINT_BACKEND value {0:?}: use vulkan, gl, metal or dx12")]
    UnknownBackend(String),
    /// Opening a device on the chosen adapter failed.
    #[error("could not open a device on {adapter}: {source}")]
    Device {
        /// The adapter's name.
        adapter: String,
        /// wgpu's reason.
        source: wgpu::RequestDeviceError,
    },
    /// A camera's output size (or the image given to `Renderer::render_image`) has a side of 0.
    #[error("camera output size {width}×{height} is empty: both sides must be at least 1 pixel")]
    ZeroSize {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// A side of a camera's output size (or of the image given to `Renderer::render_image`)
    /// exceeds the device's largest 2D texture.
    #[error(
        "camera output size {width}×{height} exceeds the device limit of {limit} pixels a side"
    )]
    TooLarge {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// The device's `max_texture_dimension_2d`, in pixels.
        limit: u32,
    },
    /// A read names a camera the renderer holds no frame of (never rendered, or gone from the
    /// scene since); holds the camera's entity.
    #[error("no camera {0:?} was rendered in the last frame")]
    UnknownCamera(hecs::Entity),
    /// Input that does not fit together (`Renderer::render_image`'s depth does not have one
    /// value per pixel); holds what is wrong.
    #[error("bad input: {0}")]
    BadInput(String),
    /// There is no camera to render, where a caller needs a frame (`Renderer::render` itself
    /// returns no frames then).
    #[error("the scene has no camera to render")]
    NoCamera,
    /// Copying a texture back to the CPU failed, or the target asked for is missing,
    /// multisampled or of an unexpected size; holds the reason.
    #[error("reading back from the GPU failed: {0}")]
    Readback(String),
}
