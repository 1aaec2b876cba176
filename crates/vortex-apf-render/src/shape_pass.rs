//! The shape pipelines: every segment, disc, ring, triangle and box of a frame from one instance
//! buffer, in list order (later shapes over earlier ones). Each run of consecutive instances of
//! one kind is one draw with that kind's pipeline, so a fragment runs only its kind's code.

use std::ops::Range;

use super::draw_list::{ShapeInstance, CIRCLE, RECT, SEGMENT, TRIANGLE};
use super::instances::InstanceChunks;
use super::pipelines::quad_pipelines;

const SHADER: &str = include_str!("../../../shaders/shapes.wgsl");

/// Fragment entry points, indexed by shape kind.
const ENTRY_POINTS: [(u32, &str); 4] = [
    (SEGMENT, "fs_segment"),
    (CIRCLE, "fs_circle"),
    (TRIANGLE, "fs_triangle"),
    (RECT, "fs_rect"),
];

pub struct ShapePass {
    /// One pipeline per shape kind, indexed by kind.
    pipelines: Vec<wgpu::RenderPipeline>,
}

pub struct ShapeFrame {
    instances: InstanceChunks,
    /// Consecutive instances of one kind: (kind, instance range).
    runs: Vec<(u32, Range<u32>)>,
}

const ATTRIBUTES: [wgpu::VertexAttribute; 8] = wgpu::vertex_attr_array![
    0 => Float32x2, 1 => Float32x2, 2 => Float32x2, 3 => Float32x2,
    4 => Uint32, 5 => Uint32, 6 => Float32x4, 7 => Float32x4,
];

impl ShapePass {
    pub fn new(
        device: &wgpu::Device,
        viewport: &wgpu::BindGroupLayout,
        format: wgpu::TextureFormat,
    ) -> ShapePass {
        let instance = wgpu::VertexBufferLayout {
            array_stride: size_of::<ShapeInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &ATTRIBUTES,
        };
        let entries = ENTRY_POINTS.map(|(_, entry)| entry);
        ShapePass {
            pipelines: quad_pipelines(
                device,
                "shapes",
                SHADER,
                &[Some(viewport)],
                instance,
                format,
                &entries,
            ),
        }
    }

    pub fn prepare(
        &self,
        device: &wgpu::Device,
        shapes: &[ShapeInstance],
        chunk_bytes: u64,
    ) -> Option<ShapeFrame> {
        InstanceChunks::upload(device, "shapes", shapes, chunk_bytes).map(|instances| ShapeFrame {
            instances,
            runs: runs_of_kind(shapes),
        })
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, frame: &ShapeFrame) {
        for (kind, range) in &frame.runs {
            pass.set_pipeline(&self.pipelines[*kind as usize]);
            frame.instances.draw(pass, range.clone());
        }
    }
}

/// Splits the list into runs of consecutive shapes of one kind, in order.
fn runs_of_kind(shapes: &[ShapeInstance]) -> Vec<(u32, Range<u32>)> {
    let mut runs: Vec<(u32, Range<u32>)> = Vec::new();
    for (i, shape) in shapes.iter().enumerate() {
        let i = i as u32;
        match runs.last_mut() {
            Some((kind, range)) if *kind == shape.kind => range.end = i + 1,
            _ => runs.push((shape.kind, i..i + 1)),
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_points_are_indexed_by_kind() {
        for (i, (kind, _)) in ENTRY_POINTS.iter().enumerate() {
            assert_eq!(i as u32, *kind);
        }
    }

    #[test]
    fn consecutive_shapes_of_a_kind_share_a_draw() {
        let mut list = super::super::draw_list::DrawList::new(10, 10);
        let ink = [0.0, 0.0, 0.0, 1.0];
        list.segment([0.0, 0.0], [1.0, 1.0], 1.0, ink, true);
        list.segment([1.0, 1.0], [2.0, 1.0], 1.0, ink, true);
        list.circle([5.0, 5.0], 2.0, ink, 0.0, ink);
        list.segment([0.0, 0.0], [1.0, 1.0], 1.0, ink, true);
        assert_eq!(
            runs_of_kind(&list.shapes),
            vec![(SEGMENT, 0..2), (CIRCLE, 2..3), (SEGMENT, 3..4)]
        );
    }

    #[test]
    fn the_shader_uses_the_draw_lists_kind_codes() {
        use super::super::draw_list::ROUND_CAPS;
        use vortex_apf_gpu::shader_check::wgsl_constant;
        let source = format!("{}\n{SHADER}", super::super::pipelines::COMMON_SHADER);
        let module = wgpu::naga::front::wgsl::parse_str(&source).expect("shapes.wgsl parses");
        for (name, code) in [
            ("SEGMENT", SEGMENT),
            ("CIRCLE", CIRCLE),
            ("TRIANGLE", TRIANGLE),
            ("RECT", RECT),
            ("ROUND_CAPS", ROUND_CAPS),
        ] {
            assert_eq!(wgsl_constant(&module, name), code as f64, "{name}");
        }
    }

    #[test]
    fn shader_validates_and_attributes_cover_the_instance() {
        super::super::pipelines::tests::check_shader(SHADER, &[]);
        let last = ATTRIBUTES[7];
        assert_eq!(last.offset + 16, size_of::<ShapeInstance>() as u64);
    }
}
