//! One entry point for a frame on either backend, with the GPU → CPU fallback.

use crate::cpu::render_cpu;
use crate::frame::{FrameSettings, FrameUniforms};
use crate::image::RenderImage;
use crate::maps::RenderMaps;

/// Where a frame is rendered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// wgpu (a real GPU or lavapipe); falls back to the CPU when no adapter works.
    Gpu,
    /// The CPU twin.
    Cpu,
}

/// A rendered frame and how it was made.
#[derive(Debug)]
pub struct RenderOutcome {
    /// Colour and AOVs.
    pub image: RenderImage,
    /// The backend that actually rendered it.
    pub backend: Backend,
    /// Why the GPU was not used although asked for, if so.
    pub fallback_reason: Option<String>,
    /// The adapter, for GPU renders.
    pub adapter: Option<String>,
}

/// Renders frames; keeps the GPU device and pipeline between frames.
#[derive(Default)]
pub struct Renderer {
    #[cfg(feature = "gpu")]
    gpu: Option<(crate::gpu::GpuContext, crate::gpu::OffscreenRenderer)>,
    #[cfg(feature = "gpu")]
    gpu_failure: Option<String>,
}

impl Renderer {
    /// A renderer; the GPU is opened on the first GPU frame.
    pub fn new() -> Self {
        Self::default()
    }

    /// Renders one frame of `maps` with `settings` on `backend` (the shape box comes from the
    /// maps' ink extent and the variant parameters).
    pub fn render(&mut self, maps: &RenderMaps, settings: &FrameSettings, backend: Backend) -> RenderOutcome {
        let shape_box = maps.shape_box(&settings.params);
        let frame = FrameUniforms::new(maps, &shape_box, settings);
        self.render_frame(maps, &frame, &shape_box, backend)
    }

    /// Renders one frame of `maps` with uniforms made by the caller (an engine's model, view
    /// and projection matrices, any depth range); `shape_box` must be the one `frame.solid`
    /// was made with. The image has the size of `frame.view.viewport`.
    pub fn render_frame(
        &mut self,
        maps: &RenderMaps,
        frame: &FrameUniforms,
        shape_box: &crate::solid::ShapeBox,
        backend: Backend,
    ) -> RenderOutcome {
        match backend {
            Backend::Cpu => RenderOutcome {
                image: render_cpu(maps, frame, shape_box),
                backend,
                fallback_reason: None,
                adapter: None,
            },
            Backend::Gpu => self.render_gpu(maps, frame, shape_box),
        }
    }

    #[cfg(feature = "gpu")]
    fn render_gpu(
        &mut self,
        maps: &RenderMaps,
        frame: &FrameUniforms,
        shape_box: &crate::solid::ShapeBox,
    ) -> RenderOutcome {
        if self.gpu.is_none() && self.gpu_failure.is_none() {
            let opened = crate::gpu::GpuContext::new().and_then(|context| {
                let pipeline = crate::gpu::OffscreenRenderer::new(&context)?;
                Ok((context, pipeline))
            });
            match opened {
                Ok(gpu) => self.gpu = Some(gpu),
                Err(error) => self.gpu_failure = Some(error.to_string()),
            }
        }
        let failure = match &self.gpu {
            Some((context, pipeline)) => match pipeline.render(context, maps, frame, shape_box) {
                Ok(image) => {
                    return RenderOutcome {
                        image,
                        backend: Backend::Gpu,
                        fallback_reason: None,
                        adapter: Some(context.describe()),
                    };
                }
                Err(error) => error.to_string(),
            },
            None => self.gpu_failure.clone().unwrap_or_default(),
        };
        RenderOutcome {
            image: render_cpu(maps, frame, shape_box),
            backend: Backend::Cpu,
            fallback_reason: Some(failure),
            adapter: None,
        }
    }

    #[cfg(not(feature = "gpu"))]
    fn render_gpu(
        &mut self,
        maps: &RenderMaps,
        frame: &FrameUniforms,
        shape_box: &crate::solid::ShapeBox,
    ) -> RenderOutcome {
        RenderOutcome {
            image: render_cpu(maps, frame, shape_box),
            backend: Backend::Cpu,
            fallback_reason: Some("this build has no GPU support (feature `gpu`)".to_owned()),
            adapter: None,
        }
    }
}
