//! The CMSDK APB UART0 at `0x4000_4000` (Arm CMSDK technical reference,
//! "APB UART"; QEMU `hw/char/cmsdk-apb-uart.c`).
//!
//! Registers: DATA `+0x0` (write: send a byte; read: the received byte); STATE `+0x4` (bit 0 TX buffer full, bit 1 RX buffer full); CTRL
//! `+0x8` (bit 0 TX enable, bit 1 RX enable); BAUDDIV `+0x10`, which must be ≥ 16 or QEMU
//! ignores the UART. Under QEMU with `-nographic` UART0 is the console on standard output.
//!
//! Assumptions: the board has this UART at this address (true of mps2-an386 under QEMU
//! and on the FPGA); nothing else in the firmware touches it, which [`Uart::take`]
//! enforces.

use core::sync::atomic::{AtomicBool, Ordering};

const BASE: usize = 0x4000_4000;
const DATA: usize = BASE;
const STATE: usize = BASE + 0x4;
const CTRL: usize = BASE + 0x8;
const BAUDDIV: usize = BASE + 0x10;
const STATE_TX_FULL: u32 = 1 << 0;
const STATE_RX_FULL: u32 = 1 << 1;
const CTRL_TX_ENABLE: u32 = 1 << 0;
const CTRL_RX_ENABLE: u32 = 1 << 1;
/// Smallest divider QEMU accepts; the emulated line has no real baud rate.
const BAUD_DIVIDER: u32 = 16;

static TAKEN: AtomicBool = AtomicBool::new(false);

/// The one handle of UART0.
#[derive(Debug)]
pub struct Uart {
    _private: (),
}

impl Uart {
    /// Enables transmitter and receiver and returns the handle, once; `None` afterwards.
    pub fn take() -> Option<Self> {
        if TAKEN.swap(true, Ordering::AcqRel) {
            return None;
        }
        write_register(BAUDDIV, BAUD_DIVIDER);
        write_register(CTRL, CTRL_TX_ENABLE | CTRL_RX_ENABLE);
        Some(Self { _private: () })
    }

    /// The received byte, if one is waiting (never blocks).
    pub fn read_byte(&mut self) -> Option<u8> {
        if read_register(STATE) & STATE_RX_FULL == 0 {
            return None;
        }
        // The data register holds the byte in its low 8 bits.
        Some((read_register(DATA) & 0xFF) as u8)
    }

    /// Sends every byte of `bytes`.
    pub fn write_all(&mut self, bytes: &[u8]) {
        bytes.iter().for_each(|&byte| self.write_byte(byte));
    }

    /// Waits until the last byte written has left the transmit buffer (before a reset,
    /// which would drop it).
    pub fn flush(&mut self) {
        while read_register(STATE) & STATE_TX_FULL != 0 {}
    }

    /// Sends one byte, waiting while the transmit buffer is full.
    pub fn write_byte(&mut self, byte: u8) {
        while read_register(STATE) & STATE_TX_FULL != 0 {}
        write_register(DATA, u32::from(byte));
    }
}

impl core::fmt::Write for Uart {
    fn write_str(&mut self, text: &str) -> core::fmt::Result {
        text.bytes().for_each(|byte| self.write_byte(byte));
        Ok(())
    }
}

fn read_register(address: usize) -> u32 {
    // SAFETY: `address` is one of the UART0 register constants above: a valid, aligned,
    // always-mapped device register of this board; a volatile read has no side effect on
    // memory the compiler knows about.
    #[allow(unsafe_code)]
    unsafe {
        core::ptr::read_volatile(address as *const u32)
    }
}

fn write_register(address: usize, value: u32) {
    // SAFETY: as in `read_register`; the writes only configure UART0 or hand it a byte,
    // and only the single `Uart` handle (or `take` before it exists) performs them.
    #[allow(unsafe_code)]
    unsafe {
        core::ptr::write_volatile(address as *mut u32, value);
    }
}
