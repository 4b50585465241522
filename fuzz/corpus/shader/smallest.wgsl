override LIGHT_COUNT: u32 = 1u;
struct V { @builtin(position) p: vec4<f32>, @location(0) c: vec3<f32> }
@vertex fn vs_main(@location(0) position: vec3<f32>) -> V { var v: V; v.p = vec4<f32>(position, 1.0); v.c = position; return v; }
@fragment fn fs_main(v: V) -> @location(0) vec4<f32> { return vec4<f32>(v.c * f32(LIGHT_COUNT), 1.0); }
