// A filter kernel must be odd.
static GRID: ssgi::Registry = ssgi::variants! {
    method: [ssao],
    samples: [10],
    filter_kernel: [3, 4],
};

fn main() {
    let _ = &GRID;
}
