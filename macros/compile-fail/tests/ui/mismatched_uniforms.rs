// A template whose uniform struct differs from the runtime's (two fields
// swapped): the build fails and names both layouts.
static MISMATCHED: ssgi::Registry = ssgi::variants! {
    method: [ssao],
    samples: [10],
    template_dir: "mismatched_uniforms",
};

fn main() {
    let _ = &MISMATCHED;
}
