//! The 3-D viewport: an orbit camera and the renderer drawn inside egui's render pass through
//! an `egui_wgpu` paint callback. Long-lived GPU state (pipeline, uploaded maps) lives in the
//! callback resources; each frame's callback carries only the maps handle and the uniforms.

use std::sync::Arc;

use egui_wgpu::wgpu;
use profile_painter::DirtyRect;
use renderer::gpu::{FrameResources, GpuContext, GroundPipeline, ViewportPipeline};
use renderer::gpu_preview::ScaledViewport;
use renderer::{Camera, FrameSettings, FrameUniforms, RenderMaps, ShapeBox};

/// An orbit camera around a target: drag to orbit, right-drag to pan, scroll to zoom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// Point orbited, object space.
    pub target: [f32; 3],
    /// Angle around +Y, radians.
    pub yaw: f32,
    /// Angle above the horizon, radians.
    pub pitch: f32,
    /// Distance from the target, object units.
    pub distance: f32,
    /// Vertical field of view, degrees.
    pub fovy_degrees: f32,
}

impl OrbitCamera {
    /// The orbit through a stored camera.
    pub fn from_camera(camera: &Camera) -> Self {
        let offset = [0, 1, 2].map(|i| camera.eye[i] - camera.target[i]);
        let distance = offset.iter().map(|c| c * c).sum::<f32>().sqrt().max(1e-3);
        Self {
            target: camera.target,
            yaw: offset[0].atan2(offset[2]),
            pitch: (offset[1] / distance).clamp(-1.0, 1.0).asin(),
            distance,
            fovy_degrees: camera.fovy_degrees,
        }
    }

    /// The camera it describes.
    pub fn camera(&self) -> Camera {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let eye = [
            self.target[0] + self.distance * cp * sy,
            self.target[1] + self.distance * sp,
            self.target[2] + self.distance * cp * cy,
        ];
        Camera { eye, target: self.target, fovy_degrees: self.fovy_degrees }
    }

    /// Applies the pointer input of the viewport's response.
    pub fn handle(&mut self, ui: &egui::Ui, response: &egui::Response) {
        if response.dragged_by(egui::PointerButton::Primary) {
            let delta = response.drag_delta();
            self.yaw -= delta.x * 0.01;
            self.pitch = (self.pitch + delta.y * 0.01).clamp(-1.55, 1.55);
        }
        if response.dragged_by(egui::PointerButton::Secondary) {
            let delta = response.drag_delta();
            let camera = renderer::CameraBasis::of(&self.camera());
            let scale = self.distance * 0.002;
            for i in 0..3 {
                self.target[i] += (-delta.x * camera.right[i] + delta.y * camera.up[i]) * scale;
            }
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.distance = (self.distance * (-scroll * 0.002).exp()).clamp(0.05, 500.0);
            }
        }
    }
}

/// GPU state kept across frames in egui's callback resources.
pub struct ViewportResources {
    context: GpuContext,
    pipeline: ViewportPipeline,
    /// The studio ground drawn under the solid.
    ground: GroundPipeline,
    /// The low-resolution image drawn while the view or the profile is changing.
    preview: ScaledViewport,
    /// Whether the last prepared frame went into `preview`.
    previewing: bool,
    /// The uploaded maps: the epoch (generation of the whole maps they were made from), the
    /// generation of the newest patch written into them, and the GPU resources.
    uploaded: Option<(u64, u64, FrameResources)>,
}

/// Which maps the GPU should hold: the whole maps of `epoch` with every patch since then
/// (generation, patched shape-map texels in domain coordinates). A frame that was never painted
/// loses nothing: the next one uploads every patch the GPU has not seen.
#[derive(Clone, Debug, Default)]
pub struct Upload {
    /// Generation of the whole maps the patches apply to.
    pub epoch: u64,
    /// The patches since then, oldest first.
    pub patches: Vec<(u64, DirtyRect)>,
}

impl ViewportResources {
    /// Creates the pipeline for egui's target format and registers it.
    /// Returns the device and the bind-group layout, for uploads made on the bake thread.
    pub fn install(render_state: &egui_wgpu::RenderState) -> (GpuContext, wgpu::BindGroupLayout) {
        let context = GpuContext {
            device: render_state.device.clone(),
            queue: render_state.queue.clone(),
            adapter_info: render_state.adapter.get_info(),
        };
        let pipeline = ViewportPipeline::new(&context.device, render_state.target_format);
        let ground = GroundPipeline::new(&context.device, render_state.target_format, &pipeline.layout);
        let preview = ScaledViewport::new(&context.device, render_state.target_format);
        let shared = (
            GpuContext {
                device: context.device.clone(),
                queue: context.queue.clone(),
                adapter_info: context.adapter_info.clone(),
            },
            pipeline.layout.clone(),
        );
        render_state.renderer.write().callback_resources.insert(Self {
            context,
            pipeline,
            ground,
            preview,
            previewing: false,
            uploaded: None,
        });
        shared
    }
}

/// GPU resources of whole maps made on the bake thread, waiting for the viewport to take them.
pub type ReadyResources = Arc<std::sync::Mutex<Option<(u64, FrameResources)>>>;

/// One frame's draw: which maps (by generation) and the uniforms.
pub struct ViewportCallback {
    /// Resources of the newest whole maps, when the bake thread made them.
    pub ready: ReadyResources,
    /// What to upload.
    pub upload: Upload,
    /// The maps to draw.
    pub maps: Arc<RenderMaps>,
    /// This frame's uniforms.
    pub frame: FrameUniforms,
    /// This frame's shape box.
    pub shape_box: ShapeBox,
    /// Render at this size (pixels) and scale up, while the view or the profile is changing;
    /// `None`: at the panel's full resolution.
    pub preview_size: Option<[u32; 2]>,
    /// Whether the studio ground is drawn under the solid (only with the eye above it).
    pub ground: bool,
}

impl ViewportCallback {
    /// The callback for `maps`; `shape_box` is the maps' box for `settings.params`;
    /// `srgb_target`: whether the window's target format is sRGB (the shader then leaves colours
    /// linear). The paint callback's viewport is the panel, so the shader needs no placement.
    /// With `preview_size` the frame is marched at that size and scaled up to the panel.
    pub fn new(
        (ready, upload): (ReadyResources, Upload),
        maps: Arc<RenderMaps>,
        shape_box: ShapeBox,
        settings: &FrameSettings,
        srgb_target: bool,
        preview_size: Option<[u32; 2]>,
        ground: bool,
    ) -> Self {
        let settings = FrameSettings { size: preview_size.unwrap_or(settings.size), ..*settings };
        let frame = FrameUniforms::new(&maps, &shape_box, &settings).with_linear_output(srgb_target);
        // Seen from below, the ground would hide the solid (the viewport has no depth buffer).
        let ground = ground && settings.camera.eye[1] > shape_box.min.y;
        Self { ready, upload, maps, frame, shape_box, preview_size, ground }
    }
}

impl egui_wgpu::CallbackTrait for ViewportCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen_descriptor: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(state) = resources.get_mut::<ViewportResources>() else { return Vec::new() };
        let newest = self.upload.patches.last().map_or(self.upload.epoch, |(generation, _)| *generation);
        let current = matches!(&state.uploaded, Some((epoch, _, _)) if *epoch == self.upload.epoch);
        if !current {
            let ready = self
                .ready
                .lock()
                .ok()
                .and_then(|mut slot| slot.take_if(|(epoch, _)| *epoch == self.upload.epoch));
            state.uploaded = match ready {
                // Made from the whole maps: every patch since still has to travel.
                Some((epoch, resources)) => Some((epoch, epoch, resources)),
                None => FrameResources::new(
                    &state.context,
                    &state.pipeline.layout,
                    &self.maps,
                    &self.frame,
                    &self.shape_box,
                )
                .ok()
                .map(|frame| (self.upload.epoch, newest, frame)),
            };
        }
        if let Some((_, seen, frame)) = &mut state.uploaded {
            let unseen = self.upload.patches.iter().filter(|(generation, _)| *generation > *seen);
            let dirty = unseen.fold(DirtyRect::EMPTY, |rect, (_, patch)| rect.union(*patch));
            frame.write_shape_region(queue, &self.maps, dirty);
            frame.update(queue, &self.frame, &self.shape_box);
            *seen = newest;
        }
        state.previewing = false;
        if let (Some(size), Some((_, _, frame))) = (self.preview_size, &state.uploaded) {
            state.preview.render(device, encoder, &state.pipeline, frame, size);
            state.previewing = true;
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(state) = resources.get::<ViewportResources>() else { return };
        if self.ground
            && let Some((_, _, frame)) = &state.uploaded
        {
            // First: the solid stands on it and is drawn over it.
            frame.draw_ground(render_pass, &state.ground);
        }
        if state.previewing {
            state.preview.draw(render_pass);
        } else if let Some((_, _, frame)) = &state.uploaded {
            frame.draw(render_pass, &state.pipeline.pipelines);
        }
    }
}
