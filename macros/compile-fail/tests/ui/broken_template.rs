// A template with a syntax error: the build fails and names its line.
fn main() {
    let _grid = ssgi_macros::variants! {
        method: [ssao],
        samples: [10],
        template_dir: "broken_templates",
    };
}
