//! What every kernel that evaluates the model shares: `shaders/model.wgsl` (prepended to each
//! entry file), the scene as the shader reads it ([`SceneData`], bindings 0–3) and the
//! pipeline-overridable constants that specialise a pipeline to a scene's mode, law, direction
//! and shapes ([`Variant`]).
//!
//! A map scene's components travel in the same four bindings, so a kernel needs no more storage
//! buffers for them (adapters may offer as few as four per stage): each boundary cell of the map
//! (MapBodies::boundary_cells) is one more record after the geometric obstacles, with shape
//! `mirror::SHAPE_CELL` and its component's body index, ordered by component so that every
//! bin lists one component's cells one after another; the components' centroids follow the
//! polygon vertices; and the cells' component labels follow the bin table, for the kernels to
//! find the body a position lies in.

use std::collections::HashMap;
use std::sync::Mutex;

use super::mirror;
use vortex_apf_model::scene::{AttractiveLaw, Direction, FieldMode, Scene, Shape};

mod bindings;
mod limits;
mod upload;

pub use bindings::{
    dynamic_uniforms, kernel_layout, kernel_layout_reading, scene_bind_entries,
    scene_layout_entries, storage_buffers, storage_entry, uniform_entry,
};
pub use upload::{GpuModel, GpuObstacle, SceneData};

pub use crate::shaders::{compose, MODEL_SHADER};

/// The values of model.wgsl's pipeline-overridable constants for one scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Variant {
    mode: u32,
    law: u32,
    direction: u32,
    polygons: bool,
    map: bool,
    moving: bool,
}

impl Variant {
    pub fn of(scene: &Scene) -> Variant {
        Variant {
            mode: mirror::mode_code(scene.field.mode),
            law: mirror::law_code(scene.gains.attractive),
            // A mode without vortex never asks for a sign: one pipeline serves every direction.
            direction: if scene.field.mode.has_vortex() {
                mirror::direction_code(scene.field.direction)
            } else {
                mirror::DIRECTION_CW
            },
            polygons: scene
                .obstacles
                .iter()
                .any(|o| matches!(o.shape, Shape::Polygon { .. })),
            map: scene.map.is_some(),
            moving: scene.in_time(),
        }
    }

    /// The variant a swarm steps with: its mode, attraction law and fixed turn, and none of a
    /// scene's bodies (no polygons, no map, nothing in time).
    pub fn for_swarm(mode: FieldMode, law: AttractiveLaw, direction: Direction) -> Variant {
        Variant {
            mode: mirror::mode_code(mode),
            law: mirror::law_code(law),
            direction: mirror::direction_code(direction),
            polygons: false,
            map: false,
            moving: false,
        }
    }

    pub fn constants(&self) -> [(&'static str, f64); 6] {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        [
            ("MODE", self.mode as f64),
            ("LAW", self.law as f64),
            ("DIRECTION", self.direction as f64),
            ("POLYGONS", flag(self.polygons)),
            ("MAP", flag(self.map)),
            ("MOVING", flag(self.moving)),
        ]
    }
}

/// Compute pipelines of one shader module, one per (entry point, variant), compiled the first
/// time they are asked for: a scene uses one variant, and compiling every one up front (42 per
/// entry point, a mode without vortex needing no direction) would cost seconds on a software
/// driver.
pub struct PipelineCache {
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    pipelines: Mutex<HashMap<(&'static str, Variant), wgpu::ComputePipeline>>,
}

impl PipelineCache {
    pub fn new(
        device: &wgpu::Device,
        label: &str,
        entry_source: &str,
        layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(compose(entry_source).into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: &[Some(layout)],
            immediate_size: 0,
        });
        PipelineCache {
            module,
            layout,
            pipelines: Mutex::new(HashMap::new()),
        }
    }

    pub fn get(
        &self,
        device: &wgpu::Device,
        entry_point: &'static str,
        variant: Variant,
    ) -> wgpu::ComputePipeline {
        // A poisoned lock only means another thread panicked while inserting; the map is intact.
        let mut pipelines = self.pipelines.lock().unwrap_or_else(|e| e.into_inner());
        pipelines
            .entry((entry_point, variant))
            .or_insert_with(|| {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(entry_point),
                    layout: Some(&self.layout),
                    module: &self.module,
                    entry_point: Some(entry_point),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &variant.constants(),
                        zero_initialize_workgroup_memory: false,
                    },
                    cache: None,
                })
            })
            .clone()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::shader_check::{shader_layout, validated_module};

    macro_rules! rust_layout {
        ($ty:ty, $($field:ident),*) => {
            (vec![$((stringify!($field).to_string(), std::mem::offset_of!($ty, $field) as u32)),*], size_of::<$ty>() as u32)
        };
    }
    pub(crate) use rust_layout;

    #[test]
    fn model_structs_match_the_shader_layout() {
        let module = validated_module("");
        assert_eq!(
            shader_layout(&module, "Model"),
            rust_layout!(
                GpuModel,
                goal,
                bin_min,
                bin_inv_size,
                bin_count,
                obstacle_count,
                k_a,
                k_r,
                d_star,
                rho_min,
                map_rho0,
                map_min,
                map_size,
                map_resolution,
                labels_first,
                first_component,
                centroids_first,
                ge_cui_n,
                nav_k,
                world,
                world_radius,
                _pad0
            )
        );
        assert_eq!(
            shader_layout(&module, "Obstacle"),
            rust_layout!(
                GpuObstacle,
                center,
                radius,
                rho0,
                shape,
                first_vertex,
                vertex_count,
                body
            )
        );
    }

    #[test]
    fn every_constant_the_shader_overrides_is_given() {
        let module = validated_module("");
        let given: Vec<&str> = Variant::of(&Scene::default_scene())
            .constants()
            .iter()
            .map(|c| c.0)
            .collect();
        let declared: Vec<String> = module
            .overrides
            .iter()
            .filter_map(|(_, o)| o.name.clone())
            .collect();
        assert_eq!(declared, given);
    }
}
