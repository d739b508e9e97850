fn main() {
    for v in ssgi::DEFAULT_VARIANTS.variants {
        for f in ssgi::emit::Format::ALL {
            match ssgi::emit::translate(v, f) {
                Ok(b) => print!("{} {}={} ", v.key, f.ext(), b.len()),
                Err(e) => println!("\nERR {e}"),
            }
        }
        println!();
    }
}
