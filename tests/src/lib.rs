//! Cross-crate tests of tidal-tether.
