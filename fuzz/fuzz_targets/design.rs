//! The design-file parser and validator: any text gives a design or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(design) = alankar::design::parse(text, "fuzz.toml") {
            // What validation accepted must be usable: its sheet and placements.
            let _ = design.sheet();
        }
    }
});
