//! The wgpu device: Vulkan first, then any backend that works, with the features the runtime needs.

pub mod pipeline;

/// Why no device could be made.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error(
        "no GPU adapter found (tried {tried}); on a machine without a GPU install Mesa's lavapipe (mesa-vulkan-drivers)"
    )]
    NoAdapter { tried: String },
    #[error("adapter {adapter} cannot sample BC-compressed textures, which packs store")]
    NoBcTextures { adapter: String },
    #[error("device request failed: {0}")]
    Device(#[from] wgpu::RequestDeviceError),
}

pub struct Gpu {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    /// GPU timestamps around passes are available.
    pub timestamps: bool,
    /// What techniques build once per device and share between its renderers (the sky's static
    /// LUTs): one value of each type ([`Gpu::cached`]).
    cache: std::sync::Mutex<Vec<std::sync::Arc<dyn std::any::Any + Send + Sync>>>,
}

impl Drop for Gpu {
    /// What the device's renderers shared goes with it.
    fn drop(&mut self) {
        crate::shared::forget(&self.device);
    }
}

impl Gpu {
    /// A device for rendering to textures, or to `surface` when given (the surface must come from the
    /// same `instance`).
    pub fn new(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Self, GpuError> {
        let request = |force_fallback_adapter| {
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter,
                compatible_surface: surface,
                apply_limit_buckets: false,
            }))
        };
        let adapter =
            request(false)
                .or_else(|_| request(true))
                .map_err(|_| GpuError::NoAdapter {
                    tried: format!("{:?}", instance_backends()),
                })?;
        let info = adapter.get_info();
        let available = adapter.features();
        if !available.contains(wgpu::Features::TEXTURE_COMPRESSION_BC) {
            return Err(GpuError::NoBcTextures {
                adapter: format!("{} ({:?})", info.name, info.backend),
            });
        }
        let (device, queue) =
            pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
                label: Some("runtime.device"),
                required_features: Self::features_for(&adapter),
                required_limits: Self::limits_for(&adapter),
                ..Default::default()
            }))?;
        Self::from_parts(instance, adapter, device, queue)
    }

    /// The runtime on a device the application made (its own instance, adapter and queue, for
    /// example a window's): the device must have `TEXTURE_COMPRESSION_BC` (packs store BC textures);
    /// passes are timed where it has `TIMESTAMP_QUERY`.
    pub fn from_parts(
        instance: wgpu::Instance,
        adapter: wgpu::Adapter,
        device: wgpu::Device,
        queue: wgpu::Queue,
    ) -> Result<Self, GpuError> {
        let features = device.features();
        if !features.contains(wgpu::Features::TEXTURE_COMPRESSION_BC) {
            let info = adapter.get_info();
            return Err(GpuError::NoBcTextures {
                adapter: format!("{} ({:?}), the device as given", info.name, info.backend),
            });
        }
        crate::shared::register(&device);
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
            timestamps: features.contains(wgpu::Features::TIMESTAMP_QUERY),
            cache: Default::default(),
        })
    }

    /// The features a device needs for the runtime ([`Gpu::from_parts`]), and those it uses when the
    /// adapter has them.
    pub fn features_for(adapter: &wgpu::Adapter) -> wgpu::Features {
        let wanted = wgpu::Features::TEXTURE_COMPRESSION_BC | wgpu::Features::TIMESTAMP_QUERY;
        adapter.features() & wanted
    }

    /// The limits a device should ask for ([`Gpu::from_parts`]): wgpu's defaults at the adapter's
    /// resolution, with up to 8 bind groups where the adapter has them (every Vulkan, Metal and
    /// D3D12 device does). The deferred lighting with shadows, the bounce light, the sky's radiance
    /// cube and the ambient occlusion binds 6; a device with fewer renders without the cube (under
    /// 5) and the occlusion (under 6).
    pub fn limits_for(adapter: &wgpu::Adapter) -> wgpu::Limits {
        wgpu::Limits {
            max_bind_groups: adapter.limits().max_bind_groups.clamp(4, 8),
            ..wgpu::Limits::default().using_resolution(adapter.limits())
        }
    }

    /// A device without a window (headless rendering, tests): Vulkan alone first (probing the other
    /// backends is slow and noisy on machines without a display), then every backend.
    pub fn headless() -> Result<Self, GpuError> {
        let vulkan_only = wgpu::Backends::from_env().is_none();
        match Self::new(
            instance_for(if vulkan_only {
                wgpu::Backends::VULKAN
            } else {
                instance_backends()
            }),
            None,
        ) {
            Err(GpuError::NoAdapter { .. }) if vulkan_only => Self::new(new_instance(), None),
            result => result,
        }
    }

    /// The headless GPU shared by the tests of one process, or `None` (with a note on stderr) when
    /// there is none: unless `CI` is set, where a missing adapter panics, so GPU tests fail rather than
    /// pass without running.
    pub fn for_tests() -> Option<&'static Gpu> {
        static GPU: std::sync::OnceLock<Result<Gpu, String>> = std::sync::OnceLock::new();
        match GPU.get_or_init(|| Gpu::headless().map_err(|e| e.to_string())) {
            Ok(gpu) => Some(gpu),
            Err(e) if std::env::var_os("CI").is_some() => {
                panic!("CI must have a GPU adapter (lavapipe): {e}")
            }
            Err(e) => {
                eprintln!("no GPU, test not run: {e}");
                None
            }
        }
    }

    /// This device's one `T`, made on first use: a technique keeps here what every renderer on the
    /// device can share, without the device knowing the technique.
    pub(crate) fn cached<T: Default + Send + Sync + 'static>(&self) -> std::sync::Arc<T> {
        let mut entries = self
            .cache
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(found) = entries.iter().find_map(|e| e.clone().downcast::<T>().ok()) {
            return found;
        }
        let made = std::sync::Arc::new(T::default());
        entries.push(made.clone());
        made
    }

    pub fn describe(&self) -> String {
        let info = self.adapter.get_info();
        format!(
            "{} ({:?}, {:?}), timestamps {}",
            info.name,
            info.backend,
            info.device_type,
            if self.timestamps { "on" } else { "off" }
        )
    }
}

/// Backends to try: `WGPU_BACKEND` if set, else Vulkan first, then Metal and DX12. OpenGL is left out:
/// its shading language cannot load depth textures, which the deferred lighting pass does.
pub fn instance_backends() -> wgpu::Backends {
    wgpu::Backends::from_env()
        .unwrap_or(wgpu::Backends::VULKAN | wgpu::Backends::METAL | wgpu::Backends::DX12)
}

pub fn new_instance() -> wgpu::Instance {
    instance_for(instance_backends())
}

fn instance_for(backends: wgpu::Backends) -> wgpu::Instance {
    wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    })
}

/// The frame's HDR target: pre-exposed radiance, which lighting, the sky, the ocean and the clouds
/// draw into and the tonemap reads.
pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// A 2D texture of one mip level and one sample: render targets, screenshots, read-backs.
pub fn texture_2d(
    device: &wgpu::Device,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    texture_2d_array(device, label, (width, height, 1), format, usage)
}

/// A 2D array texture of one mip level and one sample, `layers` deep.
pub fn texture_2d_array(
    device: &wgpu::Device,
    label: &str,
    (width, height, layers): (u32, u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: layers,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// A depth attachment of `view` (no stencil), loaded as `load` says and stored.
pub fn depth_attachment(
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<f32>,
) -> wgpu::RenderPassDepthStencilAttachment<'_> {
    wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations {
            load,
            store: wgpu::StoreOp::Store,
        }),
        stencil_ops: None,
    }
}

/// A colour attachment of `view`, loaded as `load` says and stored.
pub fn attachment(
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
) -> wgpu::RenderPassColorAttachment<'_> {
    wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load,
            store: wgpu::StoreOp::Store,
        },
    }
}

/// A full-screen pass (one triangle, `common/fullscreen.wgsl`) of `pipeline` with `group` as its one
/// group, over the whole of `output` (cleared first).
pub fn fullscreen_pass(
    encoder: &mut wgpu::CommandEncoder,
    label: &str,
    output: &wgpu::TextureView,
    (pipeline, group): (&wgpu::RenderPipeline, &wgpu::BindGroup),
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) {
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(attachment(
            output,
            wgpu::LoadOp::Clear(wgpu::Color::BLACK),
        ))],
        depth_stencil_attachment: None,
        timestamp_writes: timestamps,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, group, &[]);
    pass.draw(0..3, 0..1);
}

/// An Rgba16Float target of `size` that compute writes and later passes read (or copy back).
pub fn storage_target(device: &wgpu::Device, label: &str, size: (u32, u32)) -> wgpu::TextureView {
    texture_2d(
        device,
        label,
        size,
        wgpu::TextureFormat::Rgba16Float,
        wgpu::TextureUsages::STORAGE_BINDING
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
    )
    .create_view(&Default::default())
}

/// A buffer of `size` bytes (at least 16: wgpu refuses empty bindings) for `usage`.
pub(crate) fn buffer(
    device: &wgpu::Device,
    label: &str,
    size: u64,
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(16),
        usage,
        mapped_at_creation: false,
    })
}

/// A window surface's configuration at `size`: an 8-bit sRGB format (the renderer writes
/// display-referred values and lets the target encode them), vsync; `None` when the surface offers no
/// such format.
pub fn surface_config(
    surface: &wgpu::Surface<'_>,
    adapter: &wgpu::Adapter,
    (width, height): (u32, u32),
) -> Option<wgpu::SurfaceConfiguration> {
    let caps = surface.get_capabilities(adapter);
    let preferred = [
        wgpu::TextureFormat::Rgba8UnormSrgb,
        wgpu::TextureFormat::Bgra8UnormSrgb,
    ];
    let format = preferred
        .into_iter()
        .find(|format| caps.formats.contains(format))
        .or_else(|| {
            caps.formats
                .iter()
                .copied()
                .find(|format| format.is_srgb() && format.block_copy_size(None) == Some(4))
        })?;
    Some(wgpu::SurfaceConfiguration {
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        format,
        color_space: wgpu::SurfaceColorSpace::Auto,
        width: width.max(1),
        height: height.max(1),
        present_mode: wgpu::PresentMode::AutoVsync,
        desired_maximum_frame_latency: 2,
        alpha_mode: wgpu::CompositeAlphaMode::Auto,
        view_formats: Vec::new(),
    })
}

/// A buffer the CPU can read `size` bytes back from ([`submit_and_read`]).
pub fn readback_buffer(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    buffer(
        device,
        label,
        size,
        wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
    )
}

/// Submits `encoder` (which copies into `readback`), waits for the GPU and returns the buffer's
/// bytes: the one read-back every CPU-side check and capture goes through.
pub fn submit_and_read(
    gpu: &crate::Gpu,
    encoder: wgpu::CommandEncoder,
    readback: &wgpu::Buffer,
) -> Vec<u8> {
    gpu.queue.submit([encoder.finish()]);
    let slice = readback.slice(..);
    slice.map_async(wgpu::MapMode::Read, |_| {});
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("the device is alive while reading back");
    let bytes = slice
        .get_mapped_range()
        .expect("the buffer was mapped above")
        .to_vec();
    readback.unmap();
    bytes
}

/// The contents of `source` (a `COPY_SRC` buffer), after the work submitted so far (waits for the GPU).
pub(crate) fn read_buffer(gpu: &crate::Gpu, source: &wgpu::Buffer) -> Vec<u8> {
    let size = source.size();
    let readback = readback_buffer(&gpu.device, "readback", size);
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(source, 0, &readback, 0, size);
    submit_and_read(gpu, encoder, &readback)
}
