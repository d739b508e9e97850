// 7 samples is not a multiple of the Halton period.
static GRID: ssgi::Registry = ssgi::variants! {
    method: [ssao],
    samples: [10, 7],
};

fn main() {
    let _ = &GRID;
}
