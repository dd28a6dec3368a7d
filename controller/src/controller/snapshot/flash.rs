//! The snapshot in NOR flash (feature `flash`): [`SnapshotStore`] over any
//! `embedded-storage-async` [`NorFlash`], and [`RamFlash`], a NOR flash in RAM whose
//! power can be cut at any byte (tests, SIL, PIL).
//!
//! Summary: the store keeps one item (key 0, the snapshot's bytes) in a
//! `sequential-storage` map over a flash range of at least two erase pages, each large
//! enough for a full snapshot ([`SNAPSHOT_MAX_LEN`] plus the crate's item header). The map
//! appends a new item before the old one is given up, and an item whose write was cut
//! fails its CRC and is skipped, so a save cut at any byte leaves the previous snapshot
//! readable (tested below at every byte of a save, erases included). Pages are used in
//! turn, which spreads the erases.
//!
//! Driving it: `sequential-storage` is async only. A flash driver whose operations
//! complete when called (internal flash, or [`RamFlash`]) gives futures that are ready
//! on their first poll, so a firmware without an executor runs them with [`block_on`]
//! (a polling loop with a no-op waker, as `embassy_futures::block_on`); a firmware with
//! one (embassy, RTIC 2) awaits them in a task. Saving costs a flash write of a few
//! kilobytes: do it outside the tick (after the step, at a lower rate), never inside
//! [`Controller::step`].
//!
//! Assumptions: `sequential-storage` is not proved panic-free (the `no-panic` check
//! covers save and restore of the bytes, not this glue); the map needs no multiwrite.

use core::future::Future;
use core::ops::Range;
use core::pin::pin;
use core::task::{Context, Poll, Waker};

use embedded_storage_async::nor_flash::{
    ErrorType, NorFlash, NorFlashError, NorFlashErrorKind, ReadNorFlash,
};
use sequential_storage::cache::{Cache, Uncached};
use sequential_storage::map::{MapConfig, MapConfigError, MapStorage};

use super::{SNAPSHOT_MAX_LEN, SaveError};
use crate::controller::Controller;
use crate::time::Tick;

/// The map key of the snapshot.
const KEY: u8 = 0;
/// The map's work buffer: key and value, rounded up to the largest flash word the crate
/// supports (32 bytes).
const BUFFER_LEN: usize = (SNAPSHOT_MAX_LEN + 1).div_ceil(32) * 32;

/// Runs a future to completion by polling it with a no-op waker: for futures that make
/// progress on every poll, such as those of a flash driver that completes when called.
pub fn block_on<F: Future>(future: F) -> F::Output {
    let mut future = pin!(future);
    let mut cx = Context::from_waker(Waker::noop());
    loop {
        if let Poll::Ready(output) = future.as_mut().poll(&mut cx) {
            return output;
        }
        core::hint::spin_loop();
    }
}

/// Why a snapshot was not stored.
#[derive(Debug)]
pub enum StoreError<E> {
    /// The controller's snapshot did not fit (cannot happen with the store's buffer).
    Save(SaveError),
    /// The flash or the map failed (a cut write reports the driver's error).
    Flash(sequential_storage::Error<E>),
}

impl<E: core::fmt::Debug> core::fmt::Display for StoreError<E> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Save(e) => write!(f, "snapshot not written: {e}"),
            Self::Flash(e) => write!(f, "snapshot not stored in flash: {e:?}"),
        }
    }
}

impl<E: core::fmt::Debug> core::error::Error for StoreError<E> {}

/// The controller's snapshot in NOR flash (module doc).
pub struct SnapshotStore<S: NorFlash> {
    map: MapStorage<u8, S, Cache<Uncached, Uncached, Uncached, u8>>,
    buffer: [u8; BUFFER_LEN],
    snapshot: [u8; SNAPSHOT_MAX_LEN],
}

impl<S: NorFlash> SnapshotStore<S> {
    /// A store over `range` of `flash` (erase-page aligned, at least two pages).
    ///
    /// # Errors
    /// [`MapConfigError`] when the range is not aligned or too small.
    ///
    /// Always inlined, so that a caller putting the store into its place builds it
    /// there: returned, its 7 KB of buffers pass through the caller's frame.
    #[inline(always)]
    pub fn new(flash: S, range: Range<u32>) -> Result<Self, MapConfigError> {
        let config = MapConfig::try_new(range)?;
        Ok(Self {
            map: MapStorage::new(flash, config, Cache::new_uncached()),
            buffer: [0; BUFFER_LEN],
            snapshot: [0; SNAPSHOT_MAX_LEN],
        })
    }

    /// Stores the snapshot of `controller` after the step of tick `now`.
    ///
    /// # Errors
    /// [`StoreError`]: the previous snapshot is then still the one a restore reads.
    pub async fn save(
        &mut self,
        controller: &Controller,
        now: Tick,
    ) -> Result<(), StoreError<S::Error>> {
        let n = controller
            .save(now, &mut self.snapshot)
            .map_err(StoreError::Save)?;
        let bytes = self.snapshot.get(..n).unwrap_or(&[]);
        self.map
            .store_item(&mut self.buffer, &KEY, &bytes)
            .await
            .map_err(StoreError::Flash)
    }

    /// The stored snapshot's bytes, for [`Controller::restore`] after a reset; empty
    /// when none is stored or the flash cannot be read (a damaged snapshot,
    /// [`Restored::Damaged`](super::Restored::Damaged) with `Truncated`).
    ///
    /// The bytes and not the restored controller: restoring after this future has
    /// completed keeps the future's frame and the restore's off the stack at the same
    /// time (on a target, 936 and 736 bytes: BENCHMARKS.md, firmware stack).
    pub async fn load(&mut self) -> &[u8] {
        match self.map.fetch_item::<&[u8]>(&mut self.buffer, &KEY).await {
            Ok(Some(bytes)) => bytes,
            Ok(None) | Err(_) => &[],
        }
    }

    /// The flash (to cut its power, or read it).
    pub fn flash_mut(&mut self) -> &mut S {
        self.map.flash()
    }

    /// The flash back (a reset keeps the flash, not the store).
    pub fn into_flash(self) -> S {
        self.map.destroy().0
    }
}

/// Why a [`RamFlash`] operation failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RamFlashError {
    /// Offset or length not a multiple of the write or erase size.
    NotAligned,
    /// Beyond the flash.
    OutOfBounds,
    /// The power was cut: nothing more is written until [`RamFlash::power_on`].
    PowerLost,
}

impl NorFlashError for RamFlashError {
    fn kind(&self) -> NorFlashErrorKind {
        match self {
            Self::NotAligned => NorFlashErrorKind::NotAligned,
            Self::OutOfBounds => NorFlashErrorKind::OutOfBounds,
            Self::PowerLost => NorFlashErrorKind::Other,
        }
    }
}

/// A NOR flash of `N` bytes in RAM: erase sets a 4 KiB page to 0xff, a write of whole
/// 4-byte words can only clear bits, and the power can be cut after any number of
/// changed bytes ([`RamFlash::cut_after`]): the bytes before the cut are changed, the
/// rest not, and every later operation fails until [`RamFlash::power_on`].
#[derive(Clone, Debug)]
pub struct RamFlash<const N: usize> {
    bytes: [u8; N],
    /// Bytes that may still change before the power fails (`None`: no cut planned).
    budget: Option<usize>,
    powered: bool,
    changed: usize,
}

impl<const N: usize> Default for RamFlash<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> RamFlash<N> {
    /// An erased flash, powered, with no cut planned.
    pub const fn new() -> Self {
        Self {
            bytes: [0xff; N],
            budget: None,
            powered: true,
            changed: 0,
        }
    }

    /// Cuts the power after `bytes` more bytes are written or erased.
    pub fn cut_after(&mut self, bytes: usize) {
        self.budget = Some(bytes);
    }

    /// Power back after a reset: operations work again, no cut planned.
    pub fn power_on(&mut self) {
        self.powered = true;
        self.budget = None;
    }

    /// Whether the power was cut.
    pub fn is_cut(&self) -> bool {
        !self.powered
    }

    /// Bytes written or erased since the flash was made (for choosing cut points).
    pub fn changed(&self) -> usize {
        self.changed
    }

    /// Applies `op` to the bytes of `range` one by one, within the power budget.
    fn change(
        &mut self,
        range: Range<usize>,
        op: impl Fn(usize, &mut u8),
    ) -> Result<(), RamFlashError> {
        let target = self
            .bytes
            .get_mut(range.clone())
            .ok_or(RamFlashError::OutOfBounds)?;
        for (i, b) in target.iter_mut().enumerate() {
            match self.budget {
                _ if !self.powered => return Err(RamFlashError::PowerLost),
                Some(0) => {
                    self.powered = false;
                    return Err(RamFlashError::PowerLost);
                }
                Some(left) => self.budget = Some(left - 1),
                None => {}
            }
            op(i, b);
            self.changed += 1;
        }
        if self.powered {
            Ok(())
        } else {
            Err(RamFlashError::PowerLost)
        }
    }
}

impl<const N: usize> ErrorType for RamFlash<N> {
    type Error = RamFlashError;
}

impl<const N: usize> ReadNorFlash for RamFlash<N> {
    const READ_SIZE: usize = 1;

    async fn read(&mut self, offset: u32, bytes: &mut [u8]) -> Result<(), Self::Error> {
        let at = offset as usize;
        let src = self
            .bytes
            .get(at..at + bytes.len())
            .ok_or(RamFlashError::OutOfBounds)?;
        bytes.copy_from_slice(src);
        Ok(())
    }

    fn capacity(&self) -> usize {
        N
    }
}

impl<const N: usize> NorFlash for RamFlash<N> {
    const WRITE_SIZE: usize = 4;
    const ERASE_SIZE: usize = 4_096;

    async fn erase(&mut self, from: u32, to: u32) -> Result<(), Self::Error> {
        let (from, to) = (from as usize, to as usize);
        if !from.is_multiple_of(Self::ERASE_SIZE)
            || !to.is_multiple_of(Self::ERASE_SIZE)
            || from > to
        {
            return Err(RamFlashError::NotAligned);
        }
        self.change(from..to, |_, b| *b = 0xff)
    }

    async fn write(&mut self, offset: u32, bytes: &[u8]) -> Result<(), Self::Error> {
        let at = offset as usize;
        if !at.is_multiple_of(Self::WRITE_SIZE) || !bytes.len().is_multiple_of(Self::WRITE_SIZE) {
            return Err(RamFlashError::NotAligned);
        }
        self.change(at..at + bytes.len(), |i, b| {
            *b &= bytes.get(i).copied().unwrap_or(0xff);
        })
    }
}

#[cfg(test)]
mod tests;
