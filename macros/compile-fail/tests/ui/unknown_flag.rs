// A template that tests an unknown flag: the build fails and names it.
fn main() {
    let _grid = ssgi_macros::variants! {
        method: [ssao],
        samples: [10],
        template_dir: "unknown_flag_templates",
    };
}
