//! What is wrong with an input file — a design, or a sketch it uses — told so its author
//! can act on it: the file, and the key, the value and what is allowed, or the parser's
//! account with its line and column.

/// An input file that cannot be taken as it is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// The file could not be read.
    #[error("{file}: cannot read the design: {message}")]
    Read {
        /// The file.
        file: String,
        /// Why.
        message: String,
    },
    /// Not TOML, or a key the schema does not have, or a value of the wrong type.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// The parser's account, with line and column.
        message: String,
    },
    /// A value out of range or not allowed.
    #[error("{file}: {key} = {value}: {allowed}")]
    Invalid {
        /// The file.
        file: String,
        /// The key, as a path (`pattern[0].unit.size_mm`).
        key: String,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
}
