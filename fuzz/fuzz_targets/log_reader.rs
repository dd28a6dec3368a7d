//! The controller's command-log reader and the ground log tool on arbitrary bytes.
//!
//! The first byte picks the mode: the rest as it is, or (bit 0 set, to get past the
//! CRCs) with the harness writing the right CRC into the header and into every whole
//! record slot after it. Checked, beyond "no panic" of `Header::decode`, `RecordReader`, `Log::parse`,
//! `inspect`, `export_csv` and `diff`:
//! - a decoded header encodes back to the first `HEADER_LEN` bytes;
//! - record i is read from offset `HEADER_LEN + i·RECORD_LEN` and encodes back to those
//!   bytes; the reader stops at the end of the bytes or at the damage offset it reports,
//!   which is where the next record starts, `Truncated` exactly when fewer than
//!   `RECORD_LEN` bytes remain;
//! - `Log::parse` keeps the same records and reports the same completeness;
//! - the CSV has one row per record below its header row; a log does not differ from
//!   itself (`diff`).
#![no_main]

use crc::{CRC_32_ISO_HDLC, Crc};
use libfuzzer_sys::fuzz_target;
use tether_controller::log::{DecodeError, HEADER_LEN, Header, RECORD_LEN, RecordReader};
use tether_sim::logbook::{Completeness, Log, diff, export_csv, inspect};

/// CRC of the log (the controller's `CRC32`): CRC-32/ISO-HDLC.
const CRC32: Crc<u32> = Crc::<u32>::new(&CRC_32_ISO_HDLC);

/// Writes the CRC of the header and of every whole record slot after it.
fn fill_crcs(bytes: &mut [u8]) {
    let fill = |chunk: &mut [u8]| {
        let at = chunk.len() - 4;
        let crc = CRC32.checksum(&chunk[..at]);
        chunk[at..].copy_from_slice(&crc.to_le_bytes());
    };
    if bytes.len() < HEADER_LEN {
        return;
    }
    let (header, records) = bytes.split_at_mut(HEADER_LEN);
    fill(header);
    for record in records.chunks_exact_mut(RECORD_LEN) {
        fill(record);
    }
}

fuzz_target!(|input: &[u8]| {
    let Some((&mode, rest)) = input.split_first() else {
        return;
    };
    let mut owned = rest.to_vec();
    if mode & 1 != 0 {
        fill_crcs(&mut owned);
    }
    let data = &owned[..];
    let header = match Header::decode(data) {
        Ok(header) => header,
        Err(error) => {
            assert_eq!(RecordReader::new(data).err(), Some(error));
            assert!(Log::parse(data).is_err());
            return;
        }
    };
    assert_eq!(
        header.encode()[..],
        data[..HEADER_LEN],
        "header does not re-encode"
    );

    let (_, mut reader) = RecordReader::new(data).expect("the header decoded");
    let mut count = 0;
    for record in reader.by_ref() {
        let at = HEADER_LEN + count * RECORD_LEN;
        assert_eq!(
            record.encode()[..],
            data[at..at + RECORD_LEN],
            "record {count} does not re-encode"
        );
        count += 1;
    }
    let next = HEADER_LEN + count * RECORD_LEN;
    let completeness = match reader.damage_offset() {
        None => {
            assert_eq!(next, data.len(), "the reader stopped early without damage");
            Completeness::Complete
        }
        Some((at_byte, error)) => {
            assert_eq!(at_byte, next, "damage reported away from the next record");
            assert_eq!(
                error == DecodeError::Truncated,
                data.len() - next < RECORD_LEN,
                "{error:?} with {} bytes left",
                data.len() - next
            );
            match error {
                DecodeError::Truncated => Completeness::Truncated { at_byte },
                error => Completeness::Malformed { at_byte, error },
            }
        }
    };

    let log = Log::parse(data).expect("the header decoded");
    assert_eq!(log.records.len(), count);
    assert_eq!(log.completeness, completeness);
    assert_eq!(log.header.encode(), header.encode());
    let _ = inspect(&log);
    let csv = export_csv(&log);
    assert_eq!(csv.lines().count(), count + 1, "one CSV row per record");
    assert_eq!(diff(&log, &log), None, "a log differs from itself");
});
