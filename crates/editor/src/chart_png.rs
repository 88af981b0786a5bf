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
    // Read back, rows padded to 256 bytes.
    let padded = (size[0] * 4).div_ceil(256) * 256;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("chart readback"),
        size: padded as u64 * size[1] as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: None,
            },
        },
        wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
    );
    queue.submit(extra.into_iter().chain(std::iter::once(encoder.finish())));
    let (send, receive) = std::sync::mpsc::channel();
    buffer.slice(..).map_async(wgpu::MapMode::Read, move |result| {
        let _ = send.send(result);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| anyhow::anyhow!("waiting for the GPU: {e}"))?;
    receive.recv().context("the readback never finished")?.context("the readback failed")?;
    let mapped =
        buffer.slice(..).get_mapped_range().map_err(|e| anyhow::anyhow!("reading the chart back: {e}"))?;
    let mut pixels = Vec::with_capacity((size[0] * size[1] * 4) as usize);
    for row in mapped.chunks_exact(padded as usize) {
        pixels.extend_from_slice(&row[..size[0] as usize * 4]);
    }
    drop(mapped);
    let image = image::RgbaImage::from_raw(size[0], size[1], pixels).context("chart size")?;
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .context("encoding the chart")?;
    Ok(png)
}
