//! Material textures on the GPU: uploaded once per [`Texture`] with a full mip chain made on the
//! CPU (averaged in linear light for sRGB textures, renormalised for normal maps), trilinear
//! samplers with anisotropy where the adapter offers it, and one bind group per set of a
//! material's maps. Everything is freed when no draw uses it.

use std::collections::{HashMap, HashSet};

use glint_scene::{Material, Texture, TextureData, WrapMode};

/// Which of a material's maps are bound; also the key of its bind group.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MaterialMaps {
    /// The base colour map's texture id (`Texture::id`).
    pub base_color: Option<u64>,
    /// The normal map's texture id.
    pub normal: Option<u64>,
    /// The specular map's texture id.
    pub specular: Option<u64>,
    /// The emissive map's texture id.
    pub emissive: Option<u64>,
    /// The occlusion map's texture id.
    pub occlusion: Option<u64>,
}

impl MaterialMaps {
    /// The maps `m` uses.
    pub fn of(m: &Material) -> Self {
        Self {
            base_color: m.base_color_texture.as_ref().map(Texture::id),
            normal: m.normal_texture.as_ref().map(Texture::id),
            specular: m.specular_texture.as_ref().map(Texture::id),
            emissive: m.emissive_texture.as_ref().map(Texture::id),
            occlusion: m.occlusion_texture.as_ref().map(Texture::id),
        }
    }

    /// Whether it binds no map.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}

/// The map slots of a material's bind group: base colour, normal, specular, emissive, occlusion
/// (texture at binding 2i, sampler at 2i + 1).
const MAP_SLOTS: usize = 5;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Color,
    Normal,
    Linear,
}

struct GpuTexture {
    view: wgpu::TextureView,
    wrap: [WrapMode; 2],
}

/// Material maps on the GPU: textures by id, samplers by wrap modes, bind groups by
/// [`MaterialMaps`].
pub struct TextureCache {
    textures: HashMap<u64, GpuTexture>,
    samplers: HashMap<[WrapMode; 2], wgpu::Sampler>,
    bind_groups: HashMap<MaterialMaps, wgpu::BindGroup>,
    pub(crate) layout: wgpu::BindGroupLayout,
    /// 1×1 defaults for slots a material does not use (never read by its shader variant).
    fallback: wgpu::TextureView,
    /// The group of a material without maps (fallbacks in every slot), for the draws whose
    /// shaders read none.
    empty: Option<wgpu::BindGroup>,
    anisotropy: u16,
    /// Whether mirrored samplers may be anisotropic (not on llvmpipe, whose anisotropic path
    /// clamps them).
    mirror_anisotropy: bool,
}

fn mip_chain(data: &TextureData, kind: Kind) -> Vec<(u32, u32, Vec<u8>)> {
    let decode = |v: u8| -> f32 {
        let c = v as f32 / 255.0;
        match kind {
            Kind::Color => {
                if c <= 0.04045 {
                    c / 12.92
                } else {
                    ((c + 0.055) / 1.055).powf(2.4)
                }
            }
            Kind::Normal => c * 2.0 - 1.0,
            Kind::Linear => c,
        }
    };
    let encode = |c: f32| -> u8 {
        let v = match kind {
            Kind::Color => {
                let c = c.clamp(0.0, 1.0);
                if c <= 0.0031308 {
                    c * 12.92
                } else {
                    1.055 * c.powf(1.0 / 2.4) - 0.055
                }
            }
            Kind::Normal => c * 0.5 + 0.5,
            Kind::Linear => c,
        };
        (v.clamp(0.0, 1.0) * 255.0).round() as u8
    };
    let (mut w, mut h) = (data.width, data.height);
    let mut levels = vec![(w, h, data.rgba8.clone())];
    let mut current: Vec<[f32; 4]> = data
        .rgba8
        .chunks_exact(4)
        .map(|p| {
            [
                decode(p[0]),
                decode(p[1]),
                decode(p[2]),
                p[3] as f32 / 255.0,
            ]
        })
        .collect();
    while w > 1 || h > 1 {
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        let mut next = vec![[0.0f32; 4]; (nw * nh) as usize];
        for y in 0..nh {
            for x in 0..nw {
                let mut acc = [0.0f32; 4];
                let mut n = 0.0;
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let (sx, sy) = ((2 * x + dx).min(w - 1), (2 * y + dy).min(h - 1));
                    let p = current[(sy * w + sx) as usize];
                    for c in 0..4 {
                        acc[c] += p[c];
                    }
                    n += 1.0;
                }
                let mut p = acc.map(|v| v / n);
                if kind == Kind::Normal {
                    // Averaged normals shorten; keep them unit so shading stays consistent.
                    let len = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                    if len > 1e-6 {
                        for v in &mut p[..3] {
                            *v /= len;
                        }
                    } else {
                        p = [0.0, 0.0, 1.0, p[3]];
                    }
                }
                next[(y * nw + x) as usize] = p;
            }
        }
        let bytes = next
            .iter()
            .flat_map(|p| {
                [
                    encode(p[0]),
                    encode(p[1]),
                    encode(p[2]),
                    (p[3].clamp(0.0, 1.0) * 255.0).round() as u8,
                ]
            })
            .collect();
        levels.push((nw, nh, bytes));
        current = next;
        (w, h) = (nw, nh);
    }
    levels
}

fn address(mode: WrapMode) -> wgpu::AddressMode {
    match mode {
        WrapMode::Repeat => wgpu::AddressMode::Repeat,
        WrapMode::ClampToEdge => wgpu::AddressMode::ClampToEdge,
        WrapMode::MirroredRepeat => wgpu::AddressMode::MirrorRepeat,
    }
}

impl TextureCache {
    /// An empty cache. `anisotropic`: samplers filter up to 16× anisotropically;
    /// `mirror_anisotropy`: mirrored samplers may too.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        anisotropic: bool,
        mirror_anisotropy: bool,
    ) -> Self {
        let mut entries = Vec::new();
        for i in 0..MAP_SLOTS as u32 {
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: 2 * i,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            });
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: 2 * i + 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            });
        }
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("glint material maps"),
            entries: &entries,
        });
        let fallback = upload(
            device,
            queue,
            &TextureData::new(1, 1, vec![255, 255, 255, 255], false).expect("1×1"),
            Kind::Linear,
            "glint fallback map",
        );
        let mut cache = Self {
            textures: HashMap::new(),
            samplers: HashMap::new(),
            bind_groups: HashMap::new(),
            layout,
            fallback,
            empty: None,
            anisotropy: if anisotropic { 16 } else { 1 },
            mirror_anisotropy,
        };
        cache.empty = Some(cache.bind_group(device, MaterialMaps::default()));
        cache
    }

    /// Uploads the maps `materials` use for the first time; frees textures and bind groups no
    /// material uses any more.
    pub fn sync<'a>(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        materials: impl Iterator<Item = &'a Material>,
    ) {
        let mut used_maps = HashSet::new();
        let mut used_textures = HashSet::new();
        for m in materials {
            let maps = MaterialMaps::of(m);
            if maps.is_empty() {
                continue;
            }
            used_maps.insert(maps);
            for (texture, kind) in [
                (&m.base_color_texture, Kind::Color),
                (&m.normal_texture, Kind::Normal),
                (&m.specular_texture, Kind::Linear),
                (&m.emissive_texture, Kind::Color),
                (&m.occlusion_texture, Kind::Linear),
            ] {
                let Some(t) = texture else { continue };
                used_textures.insert(t.id());
                self.textures.entry(t.id()).or_insert_with(|| {
                    let kind = if kind == Kind::Color && !t.data().srgb {
                        Kind::Linear
                    } else {
                        kind
                    };
                    GpuTexture {
                        view: upload(device, queue, t.data(), kind, "glint material map"),
                        wrap: t.data().wrap,
                    }
                });
            }
            if !self.bind_groups.contains_key(&maps) {
                let group = self.bind_group(device, maps);
                self.bind_groups.insert(maps, group);
            }
        }
        self.textures.retain(|id, _| used_textures.contains(id));
        self.bind_groups.retain(|maps, _| used_maps.contains(maps));
    }

    fn sampler(&mut self, device: &wgpu::Device, wrap: [WrapMode; 2]) -> wgpu::Sampler {
        let mirrored = wrap.contains(&WrapMode::MirroredRepeat);
        let anisotropy = if mirrored && !self.mirror_anisotropy {
            1
        } else {
            self.anisotropy
        };
        self.samplers
            .entry(wrap)
            .or_insert_with(|| {
                device.create_sampler(&wgpu::SamplerDescriptor {
                    label: Some("glint trilinear"),
                    address_mode_u: address(wrap[0]),
                    address_mode_v: address(wrap[1]),
                    mag_filter: wgpu::FilterMode::Linear,
                    min_filter: wgpu::FilterMode::Linear,
                    mipmap_filter: wgpu::MipmapFilterMode::Linear,
                    anisotropy_clamp: anisotropy,
                    ..Default::default()
                })
            })
            .clone()
    }

    fn bind_group(&mut self, device: &wgpu::Device, maps: MaterialMaps) -> wgpu::BindGroup {
        let slots = [
            maps.base_color,
            maps.normal,
            maps.specular,
            maps.emissive,
            maps.occlusion,
        ];
        let views: Vec<wgpu::TextureView> = slots
            .iter()
            .map(|id| {
                id.and_then(|id| self.textures.get(&id))
                    .map_or(self.fallback.clone(), |t| t.view.clone())
            })
            .collect();
        let samplers: Vec<wgpu::Sampler> = slots
            .iter()
            .map(|id| {
                let wrap = id
                    .and_then(|id| self.textures.get(&id))
                    .map_or([WrapMode::Repeat; 2], |t| t.wrap);
                self.sampler(device, wrap)
            })
            .collect();
        let mut entries = Vec::new();
        for i in 0..MAP_SLOTS {
            entries.push(wgpu::BindGroupEntry {
                binding: 2 * i as u32,
                resource: wgpu::BindingResource::TextureView(&views[i]),
            });
            entries.push(wgpu::BindGroupEntry {
                binding: 2 * i as u32 + 1,
                resource: wgpu::BindingResource::Sampler(&samplers[i]),
            });
        }
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("glint material maps"),
            layout: &self.layout,
            entries: &entries,
        })
    }

    /// The bind group of `maps` (for no maps, the one of fallbacks), where it is resident.
    pub fn get(&self, maps: &MaterialMaps) -> Option<&wgpu::BindGroup> {
        if maps.is_empty() {
            return self.empty.as_ref();
        }
        self.bind_groups.get(maps)
    }

    /// Textures resident on the GPU.
    pub fn len(&self) -> usize {
        self.textures.len()
    }

    /// Whether no texture is resident.
    pub fn is_empty(&self) -> bool {
        self.textures.is_empty()
    }
}

fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    data: &TextureData,
    kind: Kind,
    label: &str,
) -> wgpu::TextureView {
    let levels = mip_chain(data, kind);
    let format = if kind == Kind::Color {
        wgpu::TextureFormat::Rgba8UnormSrgb
    } else {
        wgpu::TextureFormat::Rgba8Unorm
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: data.width,
            height: data.height,
            depth_or_array_layers: 1,
        },
        mip_level_count: levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (level, (w, h, bytes)) in levels.iter().enumerate() {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: level as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(w * 4),
                rows_per_image: Some(*h),
            },
            wgpu::Extent3d {
                width: *w,
                height: *h,
                depth_or_array_layers: 1,
            },
        );
    }
    texture.create_view(&Default::default())
}
