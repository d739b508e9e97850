// 60 samples is above the generated range.
static GRID: ssgi::Registry = ssgi::variants! {
    method: [ssdo],
    samples: [60],
};

fn main() {
    let _ = &GRID;
}
