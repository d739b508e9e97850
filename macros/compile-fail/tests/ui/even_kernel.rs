// A filter kernel must be odd.
fn main() {
    let _grid = ssgi_macros::variants! {
        method: [ssao],
        samples: [10],
        filter_kernel: [3, 4],
    };
}
