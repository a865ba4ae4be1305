//! The whole pipeline from design text, under small limits so each input builds in
//! milliseconds: a design gives a checked solid or a design error, never a panic and
//! never an internal failure (`BuildError::Solid`), which this target reports as a crash.
#![no_main]

use alankar::design::Limits;
use alankar::pipeline::BuildError;
use libfuzzer_sys::fuzz_target;

const SMALL: Limits = Limits {
    motifs: 60,
    triangles: 60_000,
    memory_mb: 200,
};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(design) = alankar::design::parse_within(text, "fuzz.toml", SMALL) else {
        return;
    };
    match alankar::pipeline::build(&design) {
        Ok(built) => {
            let checks = alankar::solid::check(&built.mesh);
            assert!(checks.is_valid(), "an invalid solid was handed out: {checks:?}");
            assert!(built.report.volume_mm3 > 0.0);
        }
        Err(BuildError::Design(_)) => {}
        Err(e) => panic!("internal failure: {e}"),
    }
});
