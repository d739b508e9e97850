// The generic variants' parameters: what a specialised variant bakes in as
// constants (SAMPLE_COUNT, KERNEL, SCALE and the Halton set) read from a
// uniform at run time instead, which is how most engines ship SSAO. ssgi
// generates these only to measure what specialisation buys (`generic: true`).
// Mirrors `ssgi_templates::uniforms::GenericUniforms`. A template that includes this
// declares its parameters as `var<private>` of the same names and assigns
// them at the top of its entry point, so the rest of its code is the same
// text in both kinds of variant; its `//#unroll` becomes a loop over
// `generic.samples`.

const MAX_SAMPLES: u32 = 50u; //#param

struct GenericUniforms {
    sample_count: u32,
    filter_kernel: u32,
    upsample_kernel: u32,
    scale: u32,
    // The Halton set of `sample_count` samples: tangent-space direction (xyz)
    // and distance as a fraction of the radius (w).
    samples: array<vec4<f32>, MAX_SAMPLES>,
}

@group(0) @binding(12) var<uniform> generic: GenericUniforms;
