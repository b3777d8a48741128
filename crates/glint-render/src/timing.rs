//! GPU pass timings from timestamp queries, where the adapter offers them.

/// How long one pass of a frame took on the GPU.
#[derive(Clone, Debug, PartialEq)]
pub struct PassTiming {
    pub pass: &'static str,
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
