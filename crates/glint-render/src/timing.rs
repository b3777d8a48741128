//! GPU pass timings from timestamp queries, where the adapter offers them.

/// How long one pass of a frame took on the GPU.
#[derive(Clone, Debug, PartialEq)]
pub struct PassTiming {
    /// The pass's name.
    pub pass: &'static str,
    /// Its GPU time in milliseconds.
    pub gpu_ms: f64,
}

/// A query set with a begin/end pair per pass, resolved and read back after the frame.
pub struct GpuTimer {
    query_set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    capacity: u32,
    period_ns: f64,
    names: Vec<&'static str>,
}

impl GpuTimer {
    const MAX_PASSES: u32 = 64;

    /// A timer for up to 64 passes a frame; `queue` gives the timestamp period.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        let capacity = Self::MAX_PASSES;
        let bytes = capacity as u64 * 2 * 8;
        Self {
            query_set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("glint pass timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: capacity * 2,
            }),
            resolve: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("glint timestamp resolve"),
                size: bytes,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            readback: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("glint timestamp readback"),
                size: bytes,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            capacity,
            period_ns: queue.get_timestamp_period() as f64,
            names: Vec::new(),
        }
    }

    /// Forgets last frame's passes: the next pass is the first.
    pub fn begin_frame(&mut self) {
        self.names.clear();
    }

    /// Timestamp writes for the next pass, or `None` once the query set is full.
    pub fn pass(&mut self, name: &'static str) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        let i = self.names.len() as u32;
        if i >= self.capacity {
            return None;
        }
        self.names.push(name);
        Some(wgpu::RenderPassTimestampWrites {
            query_set: &self.query_set,
            beginning_of_pass_write_index: Some(2 * i),
            end_of_pass_write_index: Some(2 * i + 1),
        })
    }

    /// Resolves this frame's queries into the readback buffer.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        let n = self.names.len() as u32 * 2;
        if n == 0 {
            return;
        }
        encoder.resolve_query_set(&self.query_set, 0..n, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, n as u64 * 8);
    }

    /// Waits for the frame and returns each pass's GPU time.
    pub fn read(&self, device: &wgpu::Device) -> Vec<PassTiming> {
        let n = self.names.len() as u64 * 2;
        if n == 0 {
            return Vec::new();
        }
        let bytes = match crate::readback::map_read(device, &self.readback, n * 8) {
            Ok(bytes) => bytes,
            Err(e) => {
                log::warn!("glint: GPU timings unavailable this frame: {e}");
                return Vec::new();
            }
        };
        let ticks: &[u64] = bytemuck::cast_slice(&bytes);
        self.names
            .iter()
            .enumerate()
            .map(|(i, &pass)| PassTiming {
                pass,
                gpu_ms: ticks[2 * i + 1].saturating_sub(ticks[2 * i]) as f64 * self.period_ns / 1e6,
            })
            .collect()
    }
}

/// Fragment shader invocations of each camera's lit pass (pipeline statistics queries, where the
/// adapter offers them): against the pixels a frame covers, how much overdraw its draw order and
/// early depth testing leave.
pub struct LitStatistics {
    query_set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    used: u32,
}

impl LitStatistics {
    const MAX_CAMERAS: u32 = 16;

    /// Queries for up to 16 lit passes (cameras) a frame.
    pub fn new(device: &wgpu::Device) -> Self {
        let bytes = u64::from(Self::MAX_CAMERAS) * 8;
        Self {
            query_set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("glint lit statistics"),
                ty: wgpu::QueryType::PipelineStatistics(
                    wgpu::PipelineStatisticsTypes::FRAGMENT_SHADER_INVOCATIONS,
                ),
                count: Self::MAX_CAMERAS,
            }),
            resolve: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("glint lit statistics resolve"),
                size: bytes,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            readback: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("glint lit statistics readback"),
                size: bytes,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            used: 0,
        }
    }

    /// Starts a frame: the next query is the first.
    pub fn begin_frame(&mut self) {
        self.used = 0;
    }

    /// The query for the next lit pass, or `None` once the set is full.
    pub fn next_query(&mut self) -> Option<(&wgpu::QuerySet, u32)> {
        (self.used < Self::MAX_CAMERAS).then(|| {
            self.used += 1;
            (&self.query_set, self.used - 1)
        })
    }

    /// Resolves this frame's queries into the readback buffer.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        if self.used > 0 {
            encoder.resolve_query_set(&self.query_set, 0..self.used, &self.resolve, 0);
            encoder.copy_buffer_to_buffer(
                &self.resolve,
                0,
                &self.readback,
                0,
                u64::from(self.used) * 8,
            );
        }
    }

    /// Waits for the frame and returns each lit pass's fragment invocations, in pass order.
    pub fn read(&self, device: &wgpu::Device) -> Vec<u64> {
        if self.used == 0 {
            return Vec::new();
        }
        match crate::readback::map_read(device, &self.readback, u64::from(self.used) * 8) {
            Ok(bytes) => bytemuck::cast_slice(&bytes).to_vec(),
            Err(e) => {
                log::warn!("glint: lit statistics unavailable this frame: {e}");
                Vec::new()
            }
        }
    }
}
