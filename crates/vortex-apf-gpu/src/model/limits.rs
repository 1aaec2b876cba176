//! What a scene must meet before it goes to the GPU: each table within one storage binding of
//! the adapter, and the field's largest values within f32.

use super::SceneData;
use crate::GpuError;
use vortex_apf_model::scene::{FieldMode, Scene};

impl SceneData {
    /// Refuses, before any upload, a scene whose obstacle, vertex or bin table is larger than
    /// one storage binding of the adapter may be.
    pub fn check_fits(&self, limits: &wgpu::Limits) -> Result<(), GpuError> {
        let largest = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size);
        let (records, points, lookups) = match self.map {
            None => ("obstacles", "polygon vertices", "obstacle bin entries"),
            Some(_) => (
                "obstacles and map boundary cells",
                "polygon vertices and map component centroids",
                "obstacle bin entries and map cell labels",
            ),
        };
        let tables = [
            (
                records,
                self.obstacles.len(),
                size_of_val(self.obstacles.as_slice()),
            ),
            (
                points,
                self.vertices.len(),
                size_of_val(self.vertices.as_slice()),
            ),
            (
                lookups,
                self.bins.len() + self.labels().len(),
                size_of_val(self.bins.as_slice()) + size_of_val(self.labels()),
            ),
        ];
        for (what, count, bytes) in tables {
            if bytes as u64 > largest {
                return Err(GpuError::Unsupported(format!(
                    "the scene's {count} {what} need {:.1} MiB of GPU storage, more than the adapter's largest binding ({:.1} MiB)",
                    mib(bytes as u64),
                    mib(largest)
                )));
            }
        }
        Ok(())
    }
}

fn mib(bytes: u64) -> f64 {
    bytes as f64 / (1u64 << 20) as f64
}

/// The largest force and potential the gains allow must be finite in f32 (the f64 model has
/// room for far more): 1 / ρ_min³, the repulsion of every body at once (|F_r| ≤ k_r / ρ_min³
/// each, a map component being one body) and the attraction's k_a·D·max(D, d_star), D the
/// bounds' diagonal; in `ge-cui` mode the repulsion times Dⁿ.
pub(super) fn check_f32_range(scene: &Scene) -> Result<(), GpuError> {
    const LIMIT: f64 = 1e36;
    let g = &scene.gains;
    let n = scene.body_count().max(1) as f64;
    let inv = 1.0 / g.rho_min;
    let diagonal = scene.bounds.size().length();
    // Ge & Cui's repulsion is the conventional one times dⁿ, d at most the diagonal.
    let ge_cui = if scene.field.mode == FieldMode::GeCui {
        diagonal.max(1.0).powf(g.ge_cui_n)
    } else {
        1.0
    };
    let force = g.k_r * n * inv.powi(3) * ge_cui;
    let pull = g.k_a * diagonal * diagonal.max(g.d_star);
    if inv.powi(3) > LIMIT || force > LIMIT || pull > LIMIT {
        return Err(GpuError::OutOfF32Range(format!(
            "with k_r = {}, rho_min = {} and k_a = {} the field reaches {:.1e}, beyond f32",
            g.k_r,
            g.rho_min,
            g.k_a,
            force.max(pull)
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenes_beyond_a_storage_binding_are_refused_before_upload() {
        let scene = Scene::default_scene();
        let data = SceneData::new(&scene, &scene.bounds).unwrap();
        assert!(data.check_fits(&wgpu::Limits::default()).is_ok());
        let tiny = wgpu::Limits {
            max_storage_buffer_binding_size: 1024,
            ..wgpu::Limits::default()
        };
        let message = data.check_fits(&tiny).unwrap_err().to_string();
        assert!(
            message.contains("obstacle bin entries") && message.contains("--backend cpu"),
            "{message}"
        );
    }
}
