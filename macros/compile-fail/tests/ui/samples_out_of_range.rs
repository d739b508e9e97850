// 7 samples is not a multiple of the Halton period.
fn main() {
    let _grid = ssgi_macros::variants! {
        method: [ssao],
        samples: [10, 7],
    };
}
