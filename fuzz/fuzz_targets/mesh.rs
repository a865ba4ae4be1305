//! The STL, 3MF and OBJ readers behind `alankar check`, and the checker itself: any bytes
//! give a mesh and its checks, or an error; never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&kind, bytes)) = data.split_first() else {
        return;
    };
    let mesh = match kind % 3 {
        0 => alankar::import::stl(bytes),
        1 => alankar::import::three_mf(bytes),
        _ => match std::str::from_utf8(bytes) {
            Ok(text) => alankar::import::obj(text),
            Err(_) => return,
        },
    };
    if let Ok(mesh) = mesh {
        let checks = alankar::solid::check(&mesh);
        if checks.is_valid() {
            assert!(checks.volume_mm3 > 0.0);
            assert!(mesh.volume().is_finite());
        }
        let _ = mesh.area();
        let _ = mesh.bounds();
    }
});
