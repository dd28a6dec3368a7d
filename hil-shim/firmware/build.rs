//! Puts `memory.x` on the linker search path and rebuilds when it changes; links the
//! defmt table (`-Tdefmt.x`) into the `pil` firmware, the only binary that logs (without
//! it the firmware links but its log cannot be decoded).

use std::{env, fs, path::PathBuf};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(env::var("OUT_DIR")?);
    fs::copy("memory.x", out.join("memory.x"))?;
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rustc-link-arg-bin=pil=-Tdefmt.x");
    println!("cargo:rerun-if-changed=memory.x");
    Ok(())
}
