//! The last guard before any output ([`rowdyn::finite`]: a serializer that
//! refuses the first non-finite number, naming its key; the Python package
//! uses the same guard).

pub use rowdyn::finite::{check_finite, FiniteError};
