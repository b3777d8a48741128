use thiserror::Error;

/// Everything the renderer reports instead of panicking.
#[derive(Debug, Error)]
pub enum RenderError {
    #[error(
        "no GPU adapter found for backends {backends}: rendering needs a Vulkan or GL driver. \
         On a machine without a GPU install Mesa's software drivers \
         (`apt-get install mesa-vulkan-drivers`) or pick a backend with GLINT_BACKEND=vulkan|gl"
    )]
    NoAdapter { backends: String },
    #[error("unknown GLINT_BACKEND value {0:?}: use vulkan, gl, metal or dx12")]
    UnknownBackend(String),
    #[error("could not open a device on {adapter}: {source}")]
    Device {
        adapter: String,
        source: wgpu::RequestDeviceError,
    },
    #[error("camera output size {width}×{height} is empty: both sides must be at least 1 pixel")]
    ZeroSize { width: u32, height: u32 },
    #[error(
        "camera output size {width}×{height} exceeds the device limit of {limit} pixels a side"
    )]
    TooLarge { width: u32, height: u32, limit: u32 },
    #[error("no camera {0:?} was rendered in the last frame")]
    UnknownCamera(hecs::Entity),
    #[error("bad input: {0}")]
    BadInput(String),
    #[error("the scene has no camera to render")]
    NoCamera,
    #[error("reading back from the GPU failed: {0}")]
    Readback(String),
}
