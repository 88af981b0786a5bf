// Instances anywhere, compiled after revolution.wgsl (`INSTANCES_WGSL`): the editor viewport's
// shading with each hit's own depth written, so that instances hide each other where their
// solids do, not where their proxies do (a depth test on the proxy faces gets that wrong
// wherever one instance's proxy reaches in front of another's surface).

struct InstanceShaded {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_instances(in: Varyings) -> InstanceShaded {
    let s = find_surface(in);
    if !s.march.hit {
        discard;
    }
    return InstanceShaded(surface_colour(s), fragment_depth(s.p, view_from_object_of(in)));
}
