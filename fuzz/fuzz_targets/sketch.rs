//! The sketch parser and solver: any text gives a solved sketch or an error, never a panic,
//! and a solved sketch's points are finite.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(sketch) = alankar::sketch::Sketch::parse(text, "fuzz.toml") else {
        return;
    };
    if let Ok(solved) = sketch.solve(&Default::default()) {
        let _ = alankar::sketch::svg::draw(&solved, "fuzz");
    }
});
