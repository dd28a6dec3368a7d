//! Firmware support for the emulated Cortex-M4F of the HIL rig (QEMU `mps2-an386`,
//! `thumbv7em-none-eabihf`): the console UART and the exit to the host.
//!
//! Each check is a binary in `src/bin/<check>.rs` with its expected console output in
//! `src/bin/<check>.out`; run one with `cargo run --release --bin <check>` from this
//! folder (the runner in `.cargo/config.toml` starts QEMU) and compare its output with the
//! `.out` file (`run-checks` does both for every check). Each binary picks its panic
//! handler: `panic-semihosting` (message on the host, QEMU exits with status 1) for
//! checks, `panic-never` (no handler: the link fails if any panic path survives) for the
//! no-panic proof.
//!
//! Unsafe code: this crate denies `unsafe_code` and allows it in seven audited one-line
//! blocks: the volatile register read and write of the UART ([`uart`]), because no
//! register-access crate (PAC) exists for this FPGA image's UART, the semihosting
//! `SYS_EXIT_EXTENDED` call ([`exit`]), because `cortex-m-semihosting` only offers a safe
//! exit with status 0 or 1, the volatile write and read of the painted stack
//! ([`stack`]), because no safe interface reads memory below the stack pointer, and the
//! volatile byte read and write of the kept RAM ([`kept`]), because that RAM lies outside
//! every section by design (so that a reset keeps it) and no safe reference to it exists.
//! The shim library it runs stays `forbid(unsafe_code)`.
#![no_std]
#![deny(unsafe_code)]

/// Process exit through semihosting with any status code.
pub mod exit;
/// RAM that survives a reset, as the NOR flash of the controller's snapshot.
pub mod kept;
/// Stack painting: the run-time high-water mark of the main stack.
pub mod stack;
/// The CMSDK APB UART0 of the mps2-an386 board (console, or the link to the host).
pub mod uart;
