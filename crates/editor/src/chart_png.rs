//! Charts as PNG files, drawn with the same egui_plot as the editor and rendered offscreen by
//! egui's wgpu renderer on the bench's device: one plotting library for the window and the
//! docs, and no second font or raster stack.

use anyhow::Context as _;
use egui_wgpu::wgpu;
use renderer::gpu::GpuContext;

/// Renders `draw` into a `size` (pixels) egui frame with light visuals, and encodes it as PNG.
pub fn ui_to_png(
    context: &GpuContext,
    size: [u32; 2],
    mut draw: impl FnMut(&mut egui::Ui),
) -> anyhow::Result<Vec<u8>> {
    let ctx = egui::Context::default();
    ctx.set_visuals(egui::Visuals::light());
    let input = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(size[0] as f32, size[1] as f32),
        )),
        ..Default::default()
    };
    // The first pass sizes the layout; the second draws it settled.
    let mut first = ctx.run_ui(input.clone(), |ui| {
        egui::CentralPanel::default().show(ui, |ui| draw(ui));
    });
    let mut output = ctx.run_ui(input, |ui| {
        egui::CentralPanel::default().show(ui, |ui| draw(ui));
    });
    let (device, queue) = (&context.device, &context.queue);
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    let mut renderer = egui_wgpu::Renderer::new(device, format, egui_wgpu::RendererOptions::default());
    // Both passes' texture changes (the font atlas comes with the first), in order.
    for textures in [&mut first.textures_delta, &mut output.textures_delta] {
        for (id, deltas) in &textures.set {
            for delta in deltas {
                renderer.update_texture(device, queue, *id, delta);
            }
        }
        textures.clear();
    }
    let screen = egui_wgpu::ScreenDescriptor { size_in_pixels: size, pixels_per_point: 1.0 };
    let primitives = ctx.tessellate(output.shapes, 1.0);
    let mut encoder = device.create_command_encoder(&Default::default());
    let extra = renderer.update_buffers(device, queue, &mut encoder, &primitives, &screen);
    let texture = device.create_texture(&renderer::gpu::texture_2d(
        "chart",
        size,
        format,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    ));
    let view = texture.create_view(&Default::default());
    {
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("chart"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                        store: wgpu::StoreOp::Store,
                    },
                    depth_slice: None,
                })],
                ..Default::default()
            })
            .forget_lifetime();
        renderer.render(&mut pass, &primitives, &screen);
    }
    queue.submit(extra.into_iter().chain(std::iter::once(encoder.finish())));
    let pixels = renderer::gpu::read_texture(context, &texture, size, 4)?;
    let image = image::RgbaImage::from_raw(size[0], size[1], pixels).context("chart size")?;
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .context("encoding the chart")?;
    Ok(png)
}
