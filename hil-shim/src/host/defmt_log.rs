//! Decoding of the firmware's defmt log (the bytes QEMU wrote on its semihosting stdout)
//! against the firmware ELF's defmt table, with the `defmt-decoder` crate (the library
//! `defmt-print` is built on).
//!
//! Summary: [`decode`] parses the table of an ELF, feeds it the logged bytes and returns
//! one line per decoded frame, as `defmt-print` shows it without location (level, then
//! message), and the count of frames that did not decode. A frame cut when QEMU stopped
//! (no closing separator) is not decoded and not counted.
//!
//! [`decode`]: crate::host::defmt_log::decode

use super::HostError;
use defmt_decoder::{DecodeError, Table};

/// The firmware's log, decoded.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct DecodedLog {
    /// One line per decoded frame, in order.
    pub lines: Vec<String>,
    /// Frames that did not decode against the table (skipped).
    pub malformed: usize,
}

/// Decodes `logged` (defmt frames as the firmware wrote them) against the defmt table of
/// the firmware ELF `elf`.
///
/// # Errors
/// [`HostError::DefmtTable`] when `elf` is no ELF, has no `.defmt` section (linked
/// without `-Tdefmt.x`) or was built with another defmt wire version.
pub fn decode(elf: &[u8], logged: &[u8]) -> Result<DecodedLog, HostError> {
    let table = Table::parse(elf)
        .map_err(|e| HostError::DefmtTable(e.to_string()))?
        .ok_or_else(|| HostError::DefmtTable("the ELF has no .defmt section".to_owned()))?;
    let mut decoder = table.new_stream_decoder();
    decoder.received(logged);
    let mut log = DecodedLog::default();
    loop {
        match decoder.decode() {
            Ok(frame) => log.lines.push(frame.display(false).to_string()),
            Err(DecodeError::Malformed) => log.malformed += 1,
            Err(DecodeError::UnexpectedEof) => return Ok(log),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An ELF without a defmt table (this test binary, a host executable) is refused with
    /// the reason, not decoded into nothing; so is a file that is no ELF at all. (The
    /// decoding of a real table is checked by `pil-acceptance` on the `pil` firmware: its
    /// log must hold the accepted configuration.)
    #[test]
    fn elf_without_defmt_table_is_refused() {
        let exe = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        match decode(&exe, &[0x01, 0x00]) {
            Err(HostError::DefmtTable(reason)) => assert!(reason.contains(".defmt"), "{reason}"),
            other => panic!("expected DefmtTable, got {other:?}"),
        }
        assert!(matches!(
            decode(b"not an elf", &[]),
            Err(HostError::DefmtTable(_))
        ));
    }
}
