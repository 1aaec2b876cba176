//! One wgpu device for every GPU stage: opened headless, on whatever adapter wgpu finds.
//!
//! `WGPU_BACKEND` (vulkan, gl, …) is honoured through the instance descriptor's `from_env`, and
//! `WGPU_ADAPTER_NAME` (a case-insensitive substring of the adapter's name) here, because wgpu's
//! own helper panics when the name matches nothing.

use std::fmt;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use super::GpuError;

/// Longest wait for the GPU to finish a submission: past it a lost or stuck device is reported
/// instead of hanging the program.
pub const GPU_TIMEOUT: Duration = Duration::from_secs(120);

/// What a device is opened for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Needs {
    /// The WGSL kernels: an adapter without compute shaders is refused.
    Compute,
    /// Drawing only (a browser's WebGL2, where the CPU computes the field).
    Drawing,
}

/// An open device and its queue, with what the adapter reported about itself.
#[derive(Clone)]
pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: AdapterSummary,
    /// The first error wgpu reported outside any error scope (validation, out of memory) or the
    /// device's loss. wgpu would panic on these; we record them and fail the operation instead.
    fault: Arc<Mutex<Option<String>>>,
}

/// What `vortex-apf info` prints: the adapter, and the limits that size our tiles and dispatches.
#[derive(Debug, Clone, serde::Serialize)]
pub struct AdapterSummary {
    pub name: String,
    pub backend: String,
    pub device_type: String,
    /// A software rasteriser (lavapipe, llvmpipe, SwiftShader, WARP): the adapter runs shaders
    /// on the CPU's own cores, where the f64 reference does compute work faster.
    pub software: bool,
    pub driver: String,
    pub driver_info: String,
    pub max_storage_buffer_binding_size: u64,
    pub max_buffer_size: u64,
    pub max_storage_buffers_per_shader_stage: u32,
    pub max_compute_workgroups_per_dimension: u32,
    pub max_compute_invocations_per_workgroup: u32,
}

impl GpuContext {
    /// Opens a device with no window, honouring `WGPU_BACKEND` and `WGPU_ADAPTER_NAME`.
    pub fn headless() -> Result<GpuContext, GpuError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(pick_adapter(&instance))?;
        pollster::block_on(GpuContext::open(&adapter, Needs::Compute))
    }

    /// Opens a device that can present to `surface` (a window's), from the instance that made it.
    /// The adapter comes back too: configuring the surface asks it what the surface supports.
    pub fn for_surface(
        instance: &wgpu::Instance,
        surface: &wgpu::Surface<'_>,
    ) -> Result<(GpuContext, wgpu::Adapter), GpuError> {
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
            compatible_surface: Some(surface),
            ..Default::default()
        }))
        .map_err(|e| GpuError::NoAdapter {
            message: e.to_string(),
        })?;
        let ctx = pollster::block_on(GpuContext::open(&adapter, Needs::Compute))?;
        Ok((ctx, adapter))
    }

    /// Opens a device on `adapter`. Asynchronous because a browser cannot block on it; native
    /// callers wrap it in `pollster::block_on`.
    pub async fn open(adapter: &wgpu::Adapter, needs: Needs) -> Result<GpuContext, GpuError> {
        let info = adapter.get_info();
        if needs == Needs::Compute
            && !adapter
                .get_downlevel_capabilities()
                .flags
                .contains(wgpu::DownlevelFlags::COMPUTE_SHADERS)
        {
            return Err(GpuError::NoComputeShaders { adapter: info.name });
        }
        // The adapter's own limits, not the WebGPU defaults: they allow larger storage bindings,
        // so the field needs fewer tiles.
        let limits = adapter.limits();
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("vortex-apf"),
                required_features: wgpu::Features::empty(),
                required_limits: limits,
                experimental_features: wgpu::ExperimentalFeatures::disabled(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            })
            .await
            .map_err(|e| GpuError::Device {
                adapter: info.name.clone(),
                message: e.to_string(),
            })?;
        let info = AdapterSummary::new(&info, &device.limits());
        let fault = Arc::new(Mutex::new(None));
        let record = |fault: &Arc<Mutex<Option<String>>>| {
            let fault = fault.clone();
            move |message: String| {
                if let Ok(mut slot) = fault.lock() {
                    slot.get_or_insert(message);
                }
            }
        };
        let on_error = record(&fault);
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| on_error(e.to_string())));
        let on_lost = record(&fault);
        device.set_device_lost_callback(move |reason, message| {
            on_lost(format!("the device was lost ({reason:?}): {message}"))
        });
        Ok(GpuContext {
            device,
            queue,
            info,
            fault,
        })
    }

    /// Waits (at most [`GPU_TIMEOUT`]) until the GPU has finished everything submitted, and
    /// turns any error wgpu reported meanwhile into a [`GpuError`].
    pub fn wait(&self) -> Result<(), GpuError> {
        let polled = self.device.poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: Some(GPU_TIMEOUT),
        });
        self.check()?;
        polled.map(|_| ()).map_err(|e| GpuError::Device {
            adapter: self.info.name.clone(),
            message: format!("waiting for the GPU: {e}"),
        })
    }

    /// The recorded fault, if any, as an error.
    pub fn check(&self) -> Result<(), GpuError> {
        let fault = self.fault.lock().ok().and_then(|slot| slot.clone());
        match fault {
            Some(message) => Err(GpuError::Device {
                adapter: self.info.name.clone(),
                message: message
                    .lines()
                    .next()
                    .unwrap_or_default()
                    .trim()
                    .to_string(),
            }),
            None => Ok(()),
        }
    }

    /// [`GpuContext::read_mapped`] for code that also runs in a browser, which cannot block:
    /// there the mapping is awaited; natively it is the blocking read.
    pub async fn read_mapped_async<R>(
        &self,
        buffer: &wgpu::Buffer,
        read: impl FnOnce(&[u8]) -> R,
    ) -> Result<R, GpuError> {
        #[cfg(not(target_arch = "wasm32"))]
        return self.read_mapped(buffer, read);
        #[cfg(target_arch = "wasm32")]
        {
            let mapped = super::mapping::Mapping::default();
            let signal = mapped.clone();
            buffer
                .slice(..)
                .map_async(wgpu::MapMode::Read, move |result| signal.finish(result));
            let result = mapped.await;
            self.check()?;
            result.map_err(|e| GpuError::Readback(e.to_string()))?;
            let value = {
                let view = buffer
                    .get_mapped_range(..)
                    .map_err(|e| GpuError::Readback(e.to_string()))?;
                read(&view)
            };
            buffer.unmap();
            Ok(value)
        }
    }

    /// Maps `buffer` for reading, waits for it, and hands its bytes to `read`; unmaps after.
    pub fn read_mapped<R>(
        &self,
        buffer: &wgpu::Buffer,
        read: impl FnOnce(&[u8]) -> R,
    ) -> Result<R, GpuError> {
        let (sender, receiver) = std::sync::mpsc::channel();
        buffer
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |result| {
                // The receiver outlives the wait below; a failed send cannot happen.
                let _ = sender.send(result);
            });
        self.wait()?;
        let readback = |e: &dyn fmt::Display| GpuError::Readback(e.to_string());
        // Another thread polling the same device may be the one running the callback, so it
        // can arrive just after our wait; it is still bounded.
        receiver
            .recv_timeout(GPU_TIMEOUT)
            .map_err(|e| readback(&e))?
            .map_err(|e| readback(&e))?;
        let result = {
            let view = buffer.get_mapped_range(..).map_err(|e| readback(&e))?;
            read(&view)
        };
        buffer.unmap();
        Ok(result)
    }
}

async fn pick_adapter(instance: &wgpu::Instance) -> Result<wgpu::Adapter, GpuError> {
    if let Ok(wanted) = std::env::var("WGPU_ADAPTER_NAME") {
        let wanted_lower = wanted.to_lowercase();
        let adapters = instance.enumerate_adapters(wgpu::Backends::all()).await;
        let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
        return adapters
            .into_iter()
            .find(|a| a.get_info().name.to_lowercase().contains(&wanted_lower))
            .ok_or(GpuError::NoMatchingAdapter {
                wanted,
                found: names,
            });
    }
    instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
            ..Default::default()
        })
        .await
        .map_err(|e| GpuError::NoAdapter {
            message: e.to_string(),
        })
}

impl AdapterSummary {
    fn new(info: &wgpu::AdapterInfo, limits: &wgpu::Limits) -> AdapterSummary {
        AdapterSummary {
            name: info.name.clone(),
            backend: info.backend.to_str().to_string(),
            device_type: format!("{:?}", info.device_type),
            software: info.device_type == wgpu::DeviceType::Cpu,
            driver: info.driver.clone(),
            driver_info: info.driver_info.clone(),
            max_storage_buffer_binding_size: limits.max_storage_buffer_binding_size,
            max_buffer_size: limits.max_buffer_size,
            max_storage_buffers_per_shader_stage: limits.max_storage_buffers_per_shader_stage,
            max_compute_workgroups_per_dimension: limits.max_compute_workgroups_per_dimension,
            max_compute_invocations_per_workgroup: limits.max_compute_invocations_per_workgroup,
        }
    }
}

impl fmt::Display for AdapterSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "adapter:  {} ({})", self.name, self.device_type)?;
        writeln!(f, "backend:  {}", self.backend)?;
        writeln!(f, "driver:   {} {}", self.driver, self.driver_info)?;
        writeln!(f, "limits:")?;
        writeln!(
            f,
            "  max_storage_buffer_binding_size      {}",
            self.max_storage_buffer_binding_size
        )?;
        writeln!(
            f,
            "  max_buffer_size                      {}",
            self.max_buffer_size
        )?;
        writeln!(
            f,
            "  max_storage_buffers_per_shader_stage {}",
            self.max_storage_buffers_per_shader_stage
        )?;
        writeln!(
            f,
            "  max_compute_workgroups_per_dimension {}",
            self.max_compute_workgroups_per_dimension
        )?;
        write!(
            f,
            "  max_compute_invocations_per_workgroup {}",
            self.max_compute_invocations_per_workgroup
        )
    }
}
