//! RAM that survives a system reset, used as the NOR flash the `pil` firmware keeps the
//! controller's snapshot in ([`Kept`]: the controller's `SnapshotStore`, sequential-storage,
//! over [`KeptFlash`]).
//!
//! Where: `KEPT` in `memory.x`, the first [`KEPT_FLASH_LEN`] bytes of SRAM
//! ([`KEPT_START`]); every section (`.data`, `.bss`, `.uninit`, the stack) is in `RAM`
//! after it. No ELF section covers it, so neither cortex-m-rt's start-up (which zeroes
//! `.bss` and copies `.data`) nor QEMU's loader (which, on a system reset, writes every
//! loadable segment again, zero-filling the rest of each) touches it: its bytes survive
//! `SCB::sys_reset` (QEMU 7.2 `mps2-an386`; shown by every resumed restore of the PIL
//! reset runs). At power-on QEMU gives zeros, not an erased flash: a configuration
//! erases it (a new flight, [`Keeper::forget`]).
//!
//! Why a NOR flash and the controller's store rather than a slot of our own: the store is
//! the code a flight computer would run on its real flash, tested in the controller to
//! leave the previous snapshot readable after a write cut at any byte; this driver has the
//! geometry and the power-cut counting of the SIL computer's `RamFlash` (erase to `0xff` by
//! 4 KiB pages, 4-byte writes that only clear bits, the power failing after a number of
//! changed bytes), so a save cut after n bytes leaves the same bytes here as in SIL, and
//! PIL restores what SIL restores.
//!
//! Unsafe code: one volatile read and one volatile write of a byte, at an address checked
//! to lie inside the kept RAM, which nothing else in the firmware addresses ([`KeptFlash`]
//! is taken once).

use core::sync::atomic::{AtomicBool, Ordering};
use embedded_storage_async::nor_flash::{
    ErrorType, NorFlash, NorFlashError, NorFlashErrorKind, ReadNorFlash,
};
use tether_controller::{Controller, Restored, SnapshotStore, Tick, ValidConfig, block_on};
use tether_hil::link::keeper::{KEPT_FLASH_LEN, KEPT_PAGE_LEN, Keeper};

/// First byte of the kept RAM (`KEPT` in `memory.x`).
pub const KEPT_START: usize = 0x2000_0000;

static TAKEN: AtomicBool = AtomicBool::new(false);

/// Why a [`KeptFlash`] operation failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeptError {
    /// Offset or length not a multiple of the write or erase size.
    NotAligned,
    /// Beyond the kept RAM.
    OutOfBounds,
    /// The power was cut (the firmware resets next).
    PowerLost,
}

impl NorFlashError for KeptError {
    fn kind(&self) -> NorFlashErrorKind {
        match self {
            Self::NotAligned => NorFlashErrorKind::NotAligned,
            Self::OutOfBounds => NorFlashErrorKind::OutOfBounds,
            Self::PowerLost => NorFlashErrorKind::Other,
        }
    }
}

/// The kept RAM as a NOR flash whose power can be cut after any number of changed bytes
/// (module doc).
#[derive(Debug)]
pub struct KeptFlash {
    /// Bytes that may still change before the power fails (`None`: no cut planned).
    budget: Option<usize>,
    powered: bool,
}

impl KeptFlash {
    /// The one handle of the kept RAM, as it is (kept from before a reset); `None`
    /// afterwards.
    pub fn take() -> Option<Self> {
        if TAKEN.swap(true, Ordering::AcqRel) {
            return None;
        }
        Some(Self {
            budget: None,
            powered: true,
        })
    }

    /// Applies `op` to the bytes of `offset..offset + len` one by one, within the power
    /// budget (as `RamFlash`).
    fn change(
        &mut self,
        offset: usize,
        len: usize,
        op: impl Fn(usize, u8) -> u8,
    ) -> Result<(), KeptError> {
        if offset
            .checked_add(len)
            .is_none_or(|end| end > KEPT_FLASH_LEN)
        {
            return Err(KeptError::OutOfBounds);
        }
        for i in 0..len {
            match self.budget {
                _ if !self.powered => return Err(KeptError::PowerLost),
                Some(0) => {
                    self.powered = false;
                    return Err(KeptError::PowerLost);
                }
                Some(left) => self.budget = Some(left - 1),
                None => {}
            }
            let at = offset + i;
            write(at, op(i, read(at)));
        }
        if self.powered {
            Ok(())
        } else {
            Err(KeptError::PowerLost)
        }
    }
}

/// The kept byte at `offset` (< [`KEPT_FLASH_LEN`]).
fn read(offset: usize) -> u8 {
    let address = KEPT_START + offset.min(KEPT_FLASH_LEN - 1);
    // SAFETY: `address` lies in the kept RAM (clamped above), mapped SRAM that no section,
    // stack or other code uses (module doc); a byte read has no alignment requirement.
    #[allow(unsafe_code)]
    unsafe {
        core::ptr::read_volatile(address as *const u8)
    }
}

/// Writes the kept byte at `offset` (< [`KEPT_FLASH_LEN`]).
fn write(offset: usize, value: u8) {
    let address = KEPT_START + offset.min(KEPT_FLASH_LEN - 1);
    // SAFETY: as in `read`; only the one `KeptFlash` handle writes there.
    #[allow(unsafe_code)]
    unsafe {
        core::ptr::write_volatile(address as *mut u8, value);
    }
}

impl ErrorType for KeptFlash {
    type Error = KeptError;
}

impl ReadNorFlash for KeptFlash {
    const READ_SIZE: usize = 1;

    async fn read(&mut self, offset: u32, bytes: &mut [u8]) -> Result<(), Self::Error> {
        let at = offset as usize;
        if at
            .checked_add(bytes.len())
            .is_none_or(|end| end > KEPT_FLASH_LEN)
        {
            return Err(KeptError::OutOfBounds);
        }
        for (i, byte) in bytes.iter_mut().enumerate() {
            *byte = read(at + i);
        }
        Ok(())
    }

    fn capacity(&self) -> usize {
        KEPT_FLASH_LEN
    }
}

impl NorFlash for KeptFlash {
    const WRITE_SIZE: usize = 4;
    const ERASE_SIZE: usize = KEPT_PAGE_LEN;

    async fn erase(&mut self, from: u32, to: u32) -> Result<(), Self::Error> {
        let (from, to) = (from as usize, to as usize);
        if !from.is_multiple_of(Self::ERASE_SIZE)
            || !to.is_multiple_of(Self::ERASE_SIZE)
            || from > to
        {
            return Err(KeptError::NotAligned);
        }
        self.change(from, to - from, |_, _| 0xff)
    }

    async fn write(&mut self, offset: u32, bytes: &[u8]) -> Result<(), Self::Error> {
        let at = offset as usize;
        if !at.is_multiple_of(Self::WRITE_SIZE) || !bytes.len().is_multiple_of(Self::WRITE_SIZE) {
            return Err(KeptError::NotAligned);
        }
        self.change(at, bytes.len(), |i, old| {
            old & bytes.get(i).copied().unwrap_or(0xff)
        })
    }
}

/// The controller's snapshot store over the kept RAM: the `pil` firmware's [`Keeper`].
pub struct Kept {
    store: SnapshotStore<KeptFlash>,
}

impl Kept {
    /// The store over all of the kept RAM, as the reset left it; `None` when the range is
    /// not whole pages (it is). Always inlined, as `SnapshotStore::new`.
    #[inline(always)]
    pub fn new(flash: KeptFlash) -> Option<Self> {
        let store = SnapshotStore::new(flash, 0..KEPT_FLASH_LEN as u32).ok()?;
        Some(Self { store })
    }

    /// Builds the store over `flash` into `slot` and returns it there. Never inlined: the
    /// store (7 KB of buffers) passes through this frame, which is gone once booted,
    /// instead of staying in the caller's for good.
    #[inline(never)]
    pub fn boot(flash: KeptFlash, slot: &'static mut Option<Self>) -> Option<&'static mut Self> {
        Some(slot.insert(Self::new(flash)?))
    }
}

impl Keeper for Kept {
    fn forget(&mut self) {
        let flash = self.store.flash_mut();
        flash.budget = None;
        flash.powered = true;
        // Erased without a budget: cannot fail.
        let _ = block_on(flash.erase(0, KEPT_FLASH_LEN as u32));
    }

    fn save(&mut self, controller: &Controller, now: Tick) -> bool {
        block_on(self.store.save(controller, now)).is_ok()
    }

    #[inline(never)]
    fn restore(
        &mut self,
        config: &ValidConfig,
        now: Tick,
        length_m: f32,
        slot: &mut Option<Controller>,
    ) -> Restored {
        Controller::restore(slot, config, block_on(self.store.load()), now, length_m)
    }

    fn cut_power_after(&mut self, bytes: u32) {
        self.store.flash_mut().budget = Some(bytes as usize);
    }
}
