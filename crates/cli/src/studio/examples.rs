//! The bundled designs (`designs/`), shipped inside the binary so the page can open any of
//! them, with the sketches they name, without the server reading a file.

/// One bundled design: its name and text.
macro_rules! example {
    ($name:literal) => {
        (
            $name,
            include_str!(concat!("../../../../designs/", $name, ".toml")),
        )
    };
}

/// Every design in `designs/`, by name.
pub const EXAMPLES: &[(&str, &str)] = &[
    example!("bajuband-nurbs-panel"),
    example!("bangle-arch-windows"),
    example!("bangle-bund"),
    example!("bangle-d-keri"),
    example!("bangle-drafted-koyali"),
    example!("bangle-ful-koyali"),
    example!("bangle-hearts-engraved"),
    example!("bangle-hearts-pierced"),
    example!("bangle-hearts"),
    example!("bangle-jau-chand"),
    example!("bangle-jau-lattice"),
    example!("bangle-milgrain"),
    example!("bangle-plain"),
    example!("bangle-rope-granulation"),
    example!("earring-jhumka-bubbles"),
    example!("earring-jhumka-filigree"),
    example!("earring-jhumka-kundan"),
    example!("earring-jhumka"),
    example!("earring-stud-rosette"),
    example!("fig3-koyali-rosettes"),
    example!("fig4-bracelet"),
    example!("kada-dots"),
    example!("kada-round-jau"),
    example!("pendant-bubbles-ful"),
    example!("pendant-bubbles-sunburst"),
    example!("pendant-granulation-scroll"),
    example!("pendant-koyali"),
    example!("pendant-kundan-keri"),
    example!("pendant-lotus"),
    example!("pendant-milgrain-rope"),
    example!("pendant-milgrain"),
    example!("pendant-navratna"),
    example!("plate-kundan-choker"),
    example!("plate-necklace-segment"),
    example!("revolved-vase-bead"),
    example!("ring-channel-princess"),
    example!("ring-pave-band"),
    example!("ring-polki"),
    example!("ring-raised-top-kamal"),
    example!("ring-solitaire"),
    example!("ring-us7-jau"),
    example!("tikka-bund"),
    example!("tikka-half-round"),
];

/// The sketches the bundled designs name, by the name their `file` keys give.
pub const SKETCHES: &[(&str, &str)] = &[(
    "sketches/arch-window.toml",
    include_str!("../../../../designs/sketches/arch-window.toml"),
)];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bundled_design_is_shipped_with_the_sketches_it_names() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
        let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| {
                let name = e.unwrap().file_name().into_string().unwrap();
                name.strip_suffix(".toml").map(str::to_string)
            })
            .collect();
        on_disk.sort();
        let mut shipped: Vec<String> = EXAMPLES.iter().map(|(n, _)| n.to_string()).collect();
        shipped.sort();
        assert_eq!(shipped, on_disk);
        for (name, text) in EXAMPLES {
            let files = alankar::design::SketchFiles::none().with_given(
                SKETCHES
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.to_string()))
                    .collect(),
            );
            let d = alankar::design::parse_with(text, name, Default::default(), &files);
            assert!(d.is_ok(), "{name}: {:?}", d.err());
        }
    }
}
