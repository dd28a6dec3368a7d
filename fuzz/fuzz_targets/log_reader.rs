//! The controller's command-log reader and the ground log tool on arbitrary bytes.
//!
//! The first byte picks the mode: the rest as it is, or (bit 0 set, to get past the
//! CRCs) with the harness writing the right CRC into the header and into every whole
//! record slot after it, and (bit 1 set) the sync word at the start of each slot first.
//! Checked, beyond "no panic" of `Header::decode`, `RecordReader`, `Log::parse`, the
//! chunked `Stream`, `inspect`, `inspect_json`, `csv_row` and `diff`:
//! - a decoded header encodes back to the first `HEADER_LEN` bytes;
//! - the reader's items cover the bytes after the header exactly once, in order: a
//!   record encodes back to the `RECORD_LEN` bytes where it was read; a damaged span
//!   starts where the previous item ended, is not empty, and ends at the end of the
//!   bytes or where the next record is read; `Truncated` only for a span that reaches
//!   the end with fewer than `RECORD_LEN` bytes at its start;
//! - `Log::parse` and `Stream` (in chunks of 53 bytes) keep the same records and damage;
//! - the CSV has one row per record below its header row; a log does not differ from
//!   itself (`diff`, `compare`).
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::io::Cursor;
use tether_controller::log::{
    DecodeError, HEADER_LEN, Header, RECORD_LEN, RecordReader, SYNC, checksum,
};
use tether_sim::logbook::{
    CSV_HEADER, Log, Stream, compare, csv_row, diff, inspect, inspect_json, inspect_stream,
};

/// Writes the sync word (if `sync`) and the CRC of the header and of every whole record
/// slot after it.
fn fill(bytes: &mut [u8], sync: bool) {
    let crc = |chunk: &mut [u8]| {
        let at = chunk.len() - 4;
        let c = checksum(&chunk[..at]);
        chunk[at..].copy_from_slice(&c.to_le_bytes());
    };
    if bytes.len() < HEADER_LEN {
        return;
    }
    let (header, records) = bytes.split_at_mut(HEADER_LEN);
    crc(header);
    for record in records.chunks_exact_mut(RECORD_LEN) {
        if sync {
            record[..SYNC.len()].copy_from_slice(&SYNC);
        }
        crc(record);
    }
}

fuzz_target!(|input: &[u8]| {
    let Some((&mode, rest)) = input.split_first() else {
        return;
    };
    let mut owned = rest.to_vec();
    if mode & 1 != 0 {
        fill(&mut owned, mode & 2 != 0);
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

    let (_, reader) = RecordReader::new(data).expect("the header decoded");
    let items: Vec<_> = reader.collect();
    let mut at = HEADER_LEN;
    let (mut records, mut damage) = (Vec::new(), Vec::new());
    for (i, item) in items.iter().enumerate() {
        match item {
            Ok(record) => {
                assert_eq!(
                    record.encode()[..],
                    data[at..at + RECORD_LEN],
                    "record at byte {at} does not re-encode"
                );
                at += RECORD_LEN;
                records.push(*record);
            }
            Err(d) => {
                assert_eq!(d.start, at, "damage away from where the last item ended");
                assert!(d.end > d.start, "an empty damaged span");
                let next_is_record = matches!(items.get(i + 1), Some(Ok(_)));
                assert!(
                    d.end == data.len() || next_is_record,
                    "damage ends at {} inside the bytes, not at a record",
                    d.end
                );
                if d.error == DecodeError::Truncated {
                    assert!(data.len() - d.start < RECORD_LEN && d.end == data.len());
                }
                at = d.end;
                damage.push(*d);
            }
        }
    }
    assert_eq!(at, data.len(), "the items do not cover the bytes");

    let log = Log::parse(data).expect("the header decoded");
    assert_eq!(log.records.len(), records.len());
    assert_eq!(log.damage, damage);
    assert_eq!(log.header.encode(), header.encode());
    let stream = Stream::new(Cursor::new(data), "log".to_owned(), 53).expect("the header decoded");
    let mut csv = CSV_HEADER.to_owned();
    let mut streamed = Vec::new();
    let (i, details) = inspect_stream(stream, |r| {
        streamed.push(*r);
        csv_row(&mut csv, r, header.tick_period_us);
    })
    .expect("bytes in memory read");
    // By their bytes: a NaN anomaly is a valid record that equals no record.
    assert!(
        streamed
            .iter()
            .map(|r| r.encode())
            .eq(log.records.iter().map(|r| r.encode())),
        "the stream keeps the records of the parse"
    );
    assert_eq!(
        details.damage, log.damage,
        "the stream keeps the damage of the parse"
    );
    let _ = inspect(&i);
    let _ = inspect_json(&i);
    assert_eq!(
        csv.lines().count(),
        records.len() + 1,
        "one CSV row per record"
    );
    let side = || (Cursor::new(data), "log".to_owned());
    let c = compare(side(), side(), false, 53).expect("bytes in memory read");
    assert_eq!(diff(&c), None, "a log differs from itself");
    assert!(c.identical);
});
