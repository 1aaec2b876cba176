//! Instance buffers that never outgrow the adapter: a list of instances is uploaded in chunks,
//! each no larger than the adapter's largest buffer (and [`MAX_CHUNK_BYTES`], which keeps any
//! one allocation modest), and a draw over a range of instances is split at chunk boundaries.
//! Before this, a figure of 200,000 obstacles asked for one buffer beyond the device's limit,
//! and wgpu's failure to create it became a panic when the buffer was mapped.

use std::ops::Range;

use bytemuck::Pod;

/// The largest chunk, whatever the adapter allows.
pub const MAX_CHUNK_BYTES: u64 = 64 << 20;

/// Instances uploaded in chunks: each buffer with the range of instances it holds.
pub struct InstanceChunks {
    chunks: Vec<(wgpu::Buffer, Range<u32>)>,
}

/// How many instances of `item_bytes` one chunk holds under `max_bytes` (at least one).
pub fn per_chunk(item_bytes: u64, max_bytes: u64) -> u32 {
    (max_bytes / item_bytes.max(1)).clamp(1, u32::MAX as u64) as u32
}

/// The largest chunk the device takes: its buffer limit, capped at [`MAX_CHUNK_BYTES`].
pub fn device_chunk_bytes(device: &wgpu::Device) -> u64 {
    device.limits().max_buffer_size.min(MAX_CHUNK_BYTES)
}

impl InstanceChunks {
    /// Uploads `items` in chunks of at most `max_bytes`; `None` for an empty list (wgpu refuses
    /// empty buffers).
    pub fn upload<T: Pod>(
        device: &wgpu::Device,
        label: &str,
        items: &[T],
        max_bytes: u64,
    ) -> Option<InstanceChunks> {
        if items.is_empty() {
            return None;
        }
        let n = per_chunk(size_of::<T>() as u64, max_bytes) as usize;
        let chunks = items
            .chunks(n)
            .enumerate()
            .map(|(k, part)| {
                let buffer = wgpu::util::DeviceExt::create_buffer_init(
                    device,
                    &wgpu::util::BufferInitDescriptor {
                        label: Some(label),
                        contents: bytemuck::cast_slice(part),
                        usage: wgpu::BufferUsages::VERTEX,
                    },
                );
                let start = (k * n) as u32;
                (buffer, start..start + part.len() as u32)
            })
            .collect();
        Some(InstanceChunks { chunks })
    }

    /// Every instance.
    pub fn all(&self) -> Range<u32> {
        let first = self.chunks.first().map_or(0, |c| c.1.start);
        let last = self.chunks.last().map_or(0, |c| c.1.end);
        first..last
    }

    /// Draws instances `range` (a quad of six vertices each) from vertex slot 0, one draw per
    /// chunk the range touches.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, range: Range<u32>) {
        for (buffer, held) in &self.chunks {
            let (start, end) = (range.start.max(held.start), range.end.min(held.end));
            if start < end {
                pass.set_vertex_buffer(0, buffer.slice(..));
                pass.draw(0..6, start - held.start..end - held.start);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_hold_whole_instances_and_at_least_one() {
        assert_eq!(per_chunk(64, 64 << 20), 1 << 20);
        assert_eq!(per_chunk(64, 100), 1);
        assert_eq!(per_chunk(64, 10), 1);
    }
}
