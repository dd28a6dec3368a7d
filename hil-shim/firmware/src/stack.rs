//! Stack painting: the run-time high-water mark of the main stack.
//!
//! [`paint`] fills the [`PAINTED_BYTES`] below the top of RAM (where cortex-m-rt puts
//! the initial stack pointer, `_stack_start` = the end of `RAM` in `memory.x`) with a
//! pattern, up to a margin below the current stack pointer; [`used_bytes`] then finds
//! the lowest word that no longer holds the pattern. The figure is the most stack used
//! since the paint, by everything that ran (main's frame included), to the word; a frame
//! that reserves space without writing it is not seen (no such frame was found in the
//! disassembly of `Controller::step`).
//!
//! Unsafe code: raw volatile writes and reads of the painted RAM, which lies between the
//! end of `.bss` (at the bottom of the 4 MiB) and the live stack; nothing else owns it.

/// Top of the stack: the end of `RAM` in `memory.x` (cortex-m-rt's `_stack_start`).
const STACK_TOP: usize = 0x2040_0000;

/// Bytes painted below the top (the deepest stack measurable).
pub const PAINTED_BYTES: usize = 16 * 1024;

/// Bytes left unpainted below the stack pointer at the paint (the painter's own calls).
const MARGIN_BYTES: usize = 64;

/// The paint.
const PATTERN: u32 = 0x57AC_C0DE;

/// Lowest painted address.
const BOTTOM: usize = STACK_TOP - PAINTED_BYTES;

/// Paints the free stack below the current stack pointer (call first thing in `main`).
#[inline(never)]
pub fn paint() {
    let sp = cortex_m::register::msp::read() as usize;
    let end = sp.saturating_sub(MARGIN_BYTES).clamp(BOTTOM, STACK_TOP);
    let mut addr = BOTTOM;
    while addr + 4 <= end {
        // SAFETY: `addr` is word-aligned RAM below the live stack and above `.bss`
        // (module doc); nothing reads it but `used_bytes`.
        #[allow(unsafe_code)]
        unsafe {
            core::ptr::write_volatile(addr as *mut u32, PATTERN);
        }
        addr += 4;
    }
}

/// The most stack used since [`paint`], bytes (from the top of RAM to the lowest word
/// that lost the pattern).
pub fn used_bytes() -> usize {
    let mut addr = BOTTOM;
    while addr < STACK_TOP {
        // SAFETY: word-aligned RAM inside the painted region (module doc).
        #[allow(unsafe_code)]
        let word = unsafe { core::ptr::read_volatile(addr as *const u32) };
        if word != PATTERN {
            break;
        }
        addr += 4;
    }
    STACK_TOP - addr
}
