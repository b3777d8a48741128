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

/// The backends to try, in order: `GLINT_BACKEND=vulkan|gl|metal|dx12` alone where it is set,
/// else wgpu's own `WGPU_BACKEND` alone where that is set, else the primary backends (Vulkan,
/// Metal, DX12) and only then GL. GL comes last and apart because merely creating a GL instance
/// probes for displays (EGL, Wayland), which a headless renderer does not need and which prints
/// errors on a machine without them.
pub fn backend_choices() -> Result<Vec<wgpu::Backends>, RenderError> {
    let name = std::env::var("GLINT_BACKEND").unwrap_or_default();
    let backends = match name.trim().to_ascii_lowercase().as_str() {
        "" if std::env::var_os("WGPU_BACKEND").is_some() => wgpu::Backends::from_env(),
        "" => return Ok(vec![wgpu::Backends::PRIMARY, wgpu::Backends::SECONDARY]),
        "vulkan" | "vk" => Some(wgpu::Backends::VULKAN),
        "gl" | "gles" | "opengl" => Some(wgpu::Backends::GL),
        "metal" => Some(wgpu::Backends::METAL),
        "dx12" => Some(wgpu::Backends::DX12),
        _ => return Err(RenderError::UnknownBackend(name)),
    };
    Ok(vec![backends.unwrap_or(wgpu::Backends::all())])
}

/// Where the choice is Vulkan alone, a Vulkan instance without the platform surface extensions
/// (Xlib, XCB, Wayland), wrapped for wgpu. A headless renderer never makes a surface, and with
/// those extensions enabled Mesa's device-select layer connects to a Wayland (and X) server while
/// it lists adapters — on a machine without `XDG_RUNTIME_DIR` that prints
/// `error: XDG_RUNTIME_DIR is invalid or not set` once per listing. None where this does not
/// apply or fails (the caller then makes wgpu's usual instance).
#[cfg(all(unix, not(target_vendor = "apple"), not(target_os = "android")))]
fn windowless_vulkan_instance(desc: &wgpu::InstanceDescriptor) -> Option<wgpu::Instance> {
    use wgpu::hal;
    if !(desc.backends == wgpu::Backends::VULKAN || desc.backends == wgpu::Backends::PRIMARY) {
        return None;
    }
    const SURFACES: [&std::ffi::CStr; 3] = [
        c"VK_KHR_xlib_surface",
        c"VK_KHR_xcb_surface",
        c"VK_KHR_wayland_surface",
    ];
    let hal_desc = hal::InstanceDescriptor {
        name: "glint",
        flags: desc.flags,
        memory_budget_thresholds: desc.memory_budget_thresholds,
        backend_options: desc.backend_options.clone(),
        telemetry: None,
        display: None,
    };
    let without_surfaces = |args: hal::vulkan::CreateInstanceCallbackArgs<'_, '_, '_>| {
        args.extensions.retain(|e| !SURFACES.contains(e));
    };
    // SAFETY: wgpu-hal asks callers not to remove extensions, because it takes those it found
    // to be enabled. The only ones removed here are the window-system surface extensions, and
    // wgpu-hal checks for each of them before it makes a surface of that kind (an error, not
    // undefined behaviour); this instance never makes one. The instance is handed to wgpu,
    // which owns it from then on, as `from_hal` requires.
    let instance = unsafe {
        hal::vulkan::Instance::init_with_callback(&hal_desc, Some(Box::new(without_surfaces)))
    };
    match instance {
        Ok(instance) => Some(unsafe { wgpu::Instance::from_hal::<hal::api::Vulkan>(instance) }),
        Err(e) => {
            log::debug!("glint: no windowless Vulkan instance ({e}); using wgpu's own");
            None
        }
    }
}

#[cfg(not(all(unix, not(target_vendor = "apple"), not(target_os = "android"))))]
fn windowless_vulkan_instance(_: &wgpu::InstanceDescriptor) -> Option<wgpu::Instance> {
    None
}

impl GpuContext {
    /// Opens the best adapter without a surface, trying [`backend_choices`] in order. Blocks
    /// until the device is ready.
    pub fn headless() -> Result<Self, RenderError> {
        let choices = backend_choices()?;
        for &backends in &choices {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
            desc.backends = backends;
            let instance = match windowless_vulkan_instance(&desc) {
                Some(instance) => instance,
                None => wgpu::Instance::new(desc),
            };
            let adapter =
                pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::HighPerformance,
                    force_fallback_adapter: false,
                    compatible_surface: None,
                    apply_limit_buckets: false,
                }));
            if let Ok(adapter) = adapter {
                return Self::from_adapter(instance, adapter);
            }
        }
        let tried: Vec<String> = choices.iter().map(|b| format!("{b:?}")).collect();
        Err(RenderError::NoAdapter {
            backends: tried.join(", then "),
        })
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
