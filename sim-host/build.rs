//! Puts the commit the binary is built from into `TETHER_SIM_COMMIT` (for `--version`
//! and `summary.json`): `git describe --always --dirty`, or `unknown` outside a git
//! checkout (a source tarball).

use std::process::Command;

fn main() {
    let commit = Command::new("git")
        .args(["describe", "--always", "--dirty", "--abbrev=12"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".to_owned());
    println!("cargo:rustc-env=TETHER_SIM_COMMIT={commit}");
    // Rerun when HEAD moves or the index changes (a commit, a checkout).
    for path in ["../.git/HEAD", "../.git/index"] {
        if std::path::Path::new(path).exists() {
            println!("cargo:rerun-if-changed={path}");
        }
    }
}
