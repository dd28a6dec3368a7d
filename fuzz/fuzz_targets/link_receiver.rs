//! The link receiver fed arbitrary bytes.
//!
//! The first byte picks the endpoint (bit 0 clear: the target, set: the host) and the
//! mode (bit 1): the rest is the serial stream as it arrives, or (to get past the CRC)
//! frames the harness completes: length-prefixed chunks of header and payload, each given
//! its CRC and stuffed between delimiters, the last one sent twice. Checked, beyond
//! "no panic":
//! - one verdict per delimited non-empty run, and the counters add up to the verdicts;
//! - an accepted message travels the direction the receiver accepts, and its sequence
//!   number is newer (serial-number arithmetic on `u32`) than the previous accepted one;
//! - the delimited run of an accepted frame unstuffs to a frame whose CRC matches;
//! - an accepted message re-encodes (at its sequence number), a fresh receiver accepts
//!   the re-encoding as the same sequence number, and encoding that again gives the same
//!   bytes: the encoding is a fixed point after one round (bytes compared, not values, so
//!   NaN payloads count as equal only when their bits are);
//! - a frame accepted once is rejected as a replay when it comes again.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tether_hil::link::frame::{CRC_LEN, Frame};
use tether_hil::link::{
    Direction, ENCODED_LEN_MAX, ReceiveError, Received, Receiver, encode_frame,
};

/// Frames from length-prefixed chunks of header and payload: each chunk gets a CRC and
/// COBS stuffing between delimiters; the last frame is sent twice.
fn completed_frames(mut rest: &[u8]) -> Vec<u8> {
    let mut stream = Vec::new();
    let mut last = Vec::new();
    while let Some((&len, tail)) = rest.split_first() {
        let len = usize::from(len).min(tail.len());
        let (chunk, tail) = tail.split_at(len);
        rest = tail;
        let mut raw = chunk.to_vec();
        raw.extend_from_slice(&[0; CRC_LEN]);
        let mut frame = Frame::new_unchecked(&mut raw[..]);
        frame.fill_crc();
        let mut stuffed = vec![0_u8; cobs::max_encoding_length(raw.len()) + 2];
        let n = cobs::encode(&raw, &mut stuffed[1..]);
        stuffed.truncate(n + 2);
        stuffed[n + 1] = 0;
        stream.extend_from_slice(&stuffed);
        last = stuffed;
    }
    stream.extend_from_slice(&last);
    stream
}

/// Re-encodes an accepted message at its sequence number.
fn encode(received: &Received) -> Vec<u8> {
    let mut out = [0_u8; ENCODED_LEN_MAX];
    let len = encode_frame(&received.message, received.sequence, &mut out)
        .expect("an accepted message re-encodes");
    out[..len].to_vec()
}

/// Whether a delimited run unstuffs to a frame whose CRC matches, decoded independently
/// of the receiver.
fn crc_matches(run: &[u8]) -> bool {
    let mut raw = run.to_vec();
    match cobs::decode_in_place(&mut raw) {
        Ok(len) => Frame::new_checked(&raw[..len]).is_ok_and(|frame| frame.verify_crc()),
        Err(_) => false,
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&pick, stream)) = data.split_first() else {
        return;
    };
    let accepts = if pick % 2 == 0 {
        Direction::ToTarget
    } else {
        Direction::ToHost
    };
    let completed = pick & 2 != 0;
    let owned;
    let stream = if completed {
        owned = completed_frames(stream);
        &owned[..]
    } else {
        stream
    };
    let mut rx = Receiver::new(accepts);
    let mut run = Vec::new();
    let mut runs = Vec::new();
    let mut verdicts = 0_u32;
    let mut last: Option<u32> = None;
    for &byte in stream {
        let verdict = rx.push(byte);
        if byte != 0 {
            run.push(byte);
            assert!(verdict.is_none(), "a verdict before a delimiter");
            continue;
        }
        let this_run = std::mem::take(&mut run);
        let Some(verdict) = verdict else {
            assert!(this_run.is_empty(), "a non-empty run without a verdict");
            continue;
        };
        assert!(!this_run.is_empty(), "a verdict on an empty run");
        verdicts += 1;
        let previous = runs.last().cloned();
        runs.push((this_run.clone(), verdict.is_ok()));
        if let Some((previous_run, true)) = previous
            && previous_run == this_run
        {
            assert!(
                matches!(verdict, Err(ReceiveError::Replayed { .. })),
                "a frame accepted twice in a row: {verdict:?}"
            );
        }
        let Ok(received) = verdict else {
            continue;
        };
        assert_eq!(received.message.kind().direction(), Some(accepts));
        if let Some(last) = last {
            let ahead = received.sequence.wrapping_sub(last);
            assert!(
                (1..=i32::MAX as u32).contains(&ahead),
                "{last} then {}",
                received.sequence
            );
        }
        last = Some(received.sequence);
        assert!(
            crc_matches(&this_run),
            "accepted a frame whose CRC does not match"
        );

        let first = encode(&received);
        let mut fresh = Receiver::new(accepts);
        let again: Vec<_> = first.iter().filter_map(|&b| fresh.push(b)).collect();
        let [Ok(again)] = again.as_slice() else {
            panic!("the re-encoding is not accepted: {again:?}");
        };
        assert_eq!(again.sequence, received.sequence);
        assert_eq!(encode(again), first, "encoding is not a fixed point");
    }
    let c = rx.counters();
    let counted = [
        c.accepted,
        c.framing,
        c.oversize,
        c.truncated,
        c.crc,
        c.version,
        c.unknown_kind,
        c.wrong_direction,
        c.malformed,
        c.replayed,
    ]
    .iter()
    .sum::<u32>();
    assert_eq!(counted, verdicts, "counters {c:?} for {verdicts} verdicts");
});
