// A template whose uniform struct differs from the runtime's (two fields
// swapped): the build fails and names both layouts.
fn main() {
    let _grid = ssgi_macros::variants! {
        method: [ssao],
        samples: [10],
        template_dir: "mismatched_uniforms",
    };
}
