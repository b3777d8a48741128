//! The wgpu instance, adapter, device and queue, created without a window.

use crate::error::RenderError;

/// The GPU Glint renders with.
pub struct GpuContext {
    /// The wgpu instance the adapter was taken from.
    pub instance: wgpu::Instance,
    /// The adapter the device was opened on.
    pub adapter: wgpu::Adapter,
    /// The logical device that creates every GPU resource.
    pub device: wgpu::Device,
    /// The device's queue, which takes buffer writes and command buffers.
    pub queue: wgpu::Queue,
    /// The adapter's name, backend, device type and driver.
    pub info: wgpu::AdapterInfo,
    /// The device was opened with timestamp queries, so passes can be timed on the GPU.
    pub timestamps: bool,
    /// The adapter counts shader invocations (pipeline statistics queries).
    pub pipeline_statistics: bool,
    /// The MSAA sample counts the lit pass can use (every scene target's format supports
    /// them), ascending, 1 included.
    pub msaa_counts: Vec<u32>,
}

/// The backends to try, in order: `GLINT_BACKEND=vulkan|gl|metal|dx12` alone where it is set,
/// else wgpu's own `WGPU_BACKEND` alone where that is set, else the primary backends (Vulkan,
/// Metal, DX12) and only then GL. GL comes last and apart because merely creating a GL instance
/// probes for displays (EGL, Wayland), which a headless renderer does not need and which prints
/// errors on a machine without them. So a Vulkan adapter, even a software one (lavapipe), wins
/// over GL: on a machine whose GPU has only a GL driver, set `GLINT_BACKEND=gl`.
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

/// The window system an instance makes surfaces for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WindowSystem {
    /// No surfaces: a headless renderer.
    None,
    /// X11 windows only (Xlib and XCB surfaces).
    X11,
    /// Wayland windows only.
    Wayland,
    /// Any that wgpu knows (wgpu's own instance).
    Any,
}

/// The instance to make for `desc`: wgpu's own, except where the choice is Vulkan on a Unix
/// desktop. There the instance leaves out the surface extensions of the window systems it will
/// not present to. With every one enabled (wgpu's default), Mesa's device-select layer connects
/// to a Wayland server while it lists adapters, even for a headless renderer or an X11 window,
/// and on a machine without `XDG_RUNTIME_DIR` prints `error: XDG_RUNTIME_DIR is invalid or not
/// set` for each listing.
pub fn instance_for(desc: wgpu::InstanceDescriptor, windows: WindowSystem) -> wgpu::Instance {
    match vulkan_instance_for(&desc, windows) {
        Some(instance) => instance,
        None => wgpu::Instance::new(desc),
    }
}

#[cfg(all(unix, not(target_vendor = "apple"), not(target_os = "android")))]
fn vulkan_instance_for(
    desc: &wgpu::InstanceDescriptor,
    windows: WindowSystem,
) -> Option<wgpu::Instance> {
    use std::ffi::CStr;
    use wgpu::hal;
    // Vulkan is the only primary backend on these systems.
    if windows == WindowSystem::Any
        || !(desc.backends == wgpu::Backends::VULKAN || desc.backends == wgpu::Backends::PRIMARY)
    {
        return None;
    }
    const X11: [&CStr; 2] = [c"VK_KHR_xlib_surface", c"VK_KHR_xcb_surface"];
    const WAYLAND: [&CStr; 1] = [c"VK_KHR_wayland_surface"];
    let unused: Vec<&CStr> = match windows {
        WindowSystem::None => [&X11[..], &WAYLAND[..]].concat(),
        WindowSystem::X11 => WAYLAND.to_vec(),
        WindowSystem::Wayland => X11.to_vec(),
        WindowSystem::Any => Vec::new(),
    };
    let hal_desc = hal::InstanceDescriptor {
        name: "glint",
        flags: desc.flags,
        memory_budget_thresholds: desc.memory_budget_thresholds,
        backend_options: desc.backend_options.clone(),
        telemetry: None,
        display: None,
    };
    let leave_out = move |args: hal::vulkan::CreateInstanceCallbackArgs<'_, '_, '_>| {
        args.extensions.retain(|e| !unused.contains(e));
    };
    // SAFETY: `init_with_callback` is unsafe because the callback may change the instance's
    // creation; wgpu-hal asks callers not to remove extensions, since it takes those it found
    // to be enabled. The only ones removed here are surface extensions of window systems this
    // instance makes no surface for, and wgpu-hal (30.0.2, vulkan/instance.rs) looks each of
    // them up in the instance's final extension list before it makes a surface of that kind,
    // returning an error without it. Re-check that on a wgpu upgrade.
    let instance =
        unsafe { hal::vulkan::Instance::init_with_callback(&hal_desc, Some(Box::new(leave_out))) };
    match instance {
        // SAFETY: the instance was just made by wgpu-hal for the Vulkan API and is handed over
        // whole; wgpu owns and destroys it from here on, as `from_hal` requires.
        Ok(instance) => Some(unsafe { wgpu::Instance::from_hal::<hal::api::Vulkan>(instance) }),
        Err(e) => {
            log::debug!("glint: no Vulkan instance of our own ({e}); using wgpu's");
            None
        }
    }
}

#[cfg(not(all(unix, not(target_vendor = "apple"), not(target_os = "android"))))]
fn vulkan_instance_for(_: &wgpu::InstanceDescriptor, _: WindowSystem) -> Option<wgpu::Instance> {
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
            let instance = instance_for(desc, WindowSystem::None);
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
        let pipeline_statistics = adapter
            .features()
            .contains(wgpu::Features::PIPELINE_STATISTICS_QUERY);
        let mut required_features = wgpu::Features::empty();
        if timestamps {
            required_features |= wgpu::Features::TIMESTAMP_QUERY;
        }
        if pipeline_statistics {
            required_features |= wgpu::Features::PIPELINE_STATISTICS_QUERY;
        }
        // Sample counts other than 1 and 4 (which WebGPU guarantees) need the adapter's own
        // format features.
        let format_features = adapter
            .features()
            .contains(wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES);
        if format_features {
            required_features |= wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES;
        }
        let msaa_counts = [1, 2, 4]
            .into_iter()
            .filter(|&n| {
                n == 1
                    || (format_features || n == 4)
                        && crate::targets::MSAA_FORMATS.iter().all(|&f| {
                            adapter
                                .get_texture_format_features(f)
                                .flags
                                .sample_count_supported(n)
                        })
            })
            .collect();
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
            pipeline_statistics,
            msaa_counts,
        })
    }

    /// The most samples per pixel up to `asked` that the lit pass can use here.
    pub fn msaa_samples(&self, asked: u32) -> u32 {
        self.msaa_counts
            .iter()
            .copied()
            .filter(|&n| n <= asked.max(1))
            .max()
            .unwrap_or(1)
    }

    /// "name (backend)", for logs and reports.
    pub fn adapter_name(&self) -> String {
        format!("{} ({:?})", self.info.name, self.info.backend)
    }
}
