// 60 samples is above the generated range.
fn main() {
    let _grid = ssgi_macros::variants! {
        method: [ssdo],
        samples: [60],
    };
}
