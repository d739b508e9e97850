// An app's own, smaller grid compiles.
static MINE: ssgi::Registry = ssgi::variants! {
    method: [ssao],
    samples: [20],
    filter_kernel: [5],
};

fn main() {
    assert_eq!(MINE.variants.len(), 5);
}
