//! The wgpu instance, adapter, device and queue, created without a window.

use crate::error::RenderError;

/// The GPU Glint renders with.
pub struct GpuContext {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    /// The device was opened with timestamp queries, so passes can be timed on the GPU.
    pub timestamps: bool,
}

/// Backends to try: `GLINT_BACKEND=vulkan|gl|metal|dx12` wins, then wgpu's own `WGPU_BACKEND`,
/// then every backend wgpu was built with.
fn backends_from_env() -> Result<Option<wgpu::Backends>, RenderError> {
    let Ok(name) = std::env::var("GLINT_BACKEND") else {
        return Ok(None);
    };
    let backends = match name.trim().to_ascii_lowercase().as_str() {
        "" => return Ok(None),
        "vulkan" | "vk" => wgpu::Backends::VULKAN,
        "gl" | "gles" | "opengl" => wgpu::Backends::GL,
        "metal" => wgpu::Backends::METAL,
        "dx12" => wgpu::Backends::DX12,
        _ => return Err(RenderError::UnknownBackend(name)),
    };
    Ok(Some(backends))
}

impl GpuContext {
    /// Opens the best adapter without a surface. Blocks until the device is ready.
    pub fn headless() -> Result<Self, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if let Some(backends) = backends_from_env()? {
            desc.backends = backends;
        }
        let backends = desc.backends;
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|_| RenderError::NoAdapter {
            backends: format!("{backends:?}"),
        })?;
        Self::from_adapter(instance, adapter)
    }

    /// Opens a device on `adapter` with the features Glint uses where they are offered.
    pub fn from_adapter(
        instance: wgpu::Instance,
        adapter: wgpu::Adapter,
    ) -> Result<Self, RenderError> {
        let info = adapter.get_info();
        let timestamps = adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        let mut required_features = wgpu::Features::empty();
        if timestamps {
            required_features |= wgpu::Features::TIMESTAMP_QUERY;
        }
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("glint device"),
            required_features,
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|source| RenderError::Device {
            adapter: info.name.clone(),
            source,
        })?;
        log::info!(
            "glint: rendering on {} ({:?}, driver {} {})",
            info.name,
            info.backend,
            info.driver,
            info.driver_info
        );
        Ok(Self {
            instance,
            adapter,
            device,
            queue,
            info,
            timestamps,
        })
    }

    /// "name (backend)", for logs and reports.
    pub fn adapter_name(&self) -> String {
        format!("{} ({:?})", self.info.name, self.info.backend)
    }
}
