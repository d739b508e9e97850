// The generic variants' parameters: what a specialised variant bakes in as
// constants (SAMPLE_COUNT, KERNEL, SCALE and the Halton set) read from a
// uniform at run time instead, which is how most engines ship SSAO. ssgi
// generates these only to measure what specialisation buys (`generic: true`).
// Mirrors `ssgi::passes::GenericUniforms`. A template that includes this
// declares its parameters as `var<private>` of the same names and assigns
// them at the top of its entry point, so the rest of its code is the same
// text in both kinds of variant; its `//#unroll` becomes a loop over
// `generic.samples`.

struct GenericUniforms {
    // x: samples per pixel, y: filter kernel, z: upsampling kernel, w: scale.
    counts: vec4<u32>,
    // The Halton set of `counts.x` samples: tangent-space direction (xyz)
    // and distance as a fraction of the radius (w).
    samples: array<vec4<f32>, 50>,
}

@group(0) @binding(12) var<uniform> generic: GenericUniforms;
