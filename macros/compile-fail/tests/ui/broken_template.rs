// A template with a syntax error: the build fails and names its line.
static BROKEN: ssgi::Registry = ssgi::variants! {
    method: [ssao],
    samples: [10],
    template_dir: "broken_templates",
};

fn main() {
    let _ = &BROKEN;
}
