//! Bad-input cases of the receiver, each on fixed byte vectors, and the property that no
//! byte stream panics it or makes it yield a frame whose CRC does not match.

use super::*;
use crate::link::fixture;
use crate::link::frame::Frame;
use crate::link::transmitter::{ENCODED_LEN_MAX, encode_frame};
use proptest::prelude::*;

/// `fixture::sensor(7)` with sequence 0, as encoded by version 3 (golden: a change of these
/// bytes is a change of the wire format; `firmware/src/bin/link_check.rs` holds a copy).
static SENSOR_SEQ_0: [u8; 79] = [
    0x00, 0x03, 0x03, 0x01, 0x01, 0x01, 0x01, 0x07, 0x07, 0x01, 0x19, 0x04, 0x9E, 0x3F, 0x02, 0x01,
    0x04, 0x50, 0x9A, 0x44, 0x01, 0x05, 0x80, 0xBE, 0x01, 0x01, 0x01, 0x03, 0x48, 0x41, 0x02, 0x01,
    0x01, 0x01, 0x01, 0x01, 0x0D, 0xF0, 0xB3, 0x5A, 0x41, 0x7B, 0x14, 0xAE, 0x47, 0xE1, 0x7A, 0x84,
    0x3F, 0x01, 0x01, 0x01, 0x01, 0x01, 0x03, 0xE0, 0x3F, 0x01, 0x01, 0x01, 0x01, 0x01, 0x01, 0x06,
    0x40, 0xE8, 0x07, 0x01, 0x02, 0x09, 0x9A, 0x99, 0x99, 0x3E, 0x88, 0x62, 0xB5, 0x60, 0x00,
];
/// `fixture::sensor(8)` with sequence 1.
static SENSOR_SEQ_1: [u8; 79] = [
    0x00, 0x04, 0x03, 0x01, 0x01, 0x01, 0x01, 0x07, 0x08, 0x01, 0x19, 0x04, 0x9E, 0x3F, 0x02, 0x01,
    0x04, 0x50, 0x9A, 0x44, 0x01, 0x05, 0x80, 0xBE, 0x01, 0x01, 0x01, 0x03, 0x48, 0x41, 0x02, 0x01,
    0x01, 0x01, 0x01, 0x01, 0x0D, 0xF0, 0xB3, 0x5A, 0x41, 0x7B, 0x14, 0xAE, 0x47, 0xE1, 0x7A, 0x84,
    0x3F, 0x01, 0x01, 0x01, 0x01, 0x01, 0x03, 0xE0, 0x3F, 0x01, 0x01, 0x01, 0x01, 0x01, 0x01, 0x06,
    0x40, 0xE8, 0x07, 0x01, 0x02, 0x09, 0x9A, 0x99, 0x99, 0x3E, 0xCF, 0xEA, 0xAC, 0x63, 0x00,
];
/// `fixture::sensor(9)` with sequence 2.
static SENSOR_SEQ_2: [u8; 79] = [
    0x00, 0x04, 0x03, 0x01, 0x02, 0x01, 0x01, 0x07, 0x09, 0x01, 0x19, 0x04, 0x9E, 0x3F, 0x02, 0x01,
    0x04, 0x50, 0x9A, 0x44, 0x01, 0x05, 0x80, 0xBE, 0x01, 0x01, 0x01, 0x03, 0x48, 0x41, 0x02, 0x01,
    0x01, 0x01, 0x01, 0x01, 0x0D, 0xF0, 0xB3, 0x5A, 0x41, 0x7B, 0x14, 0xAE, 0x47, 0xE1, 0x7A, 0x84,
    0x3F, 0x01, 0x01, 0x01, 0x01, 0x01, 0x03, 0xE0, 0x3F, 0x01, 0x01, 0x01, 0x01, 0x01, 0x01, 0x06,
    0x40, 0xE8, 0x07, 0x01, 0x02, 0x09, 0x9A, 0x99, 0x99, 0x3E, 0x9F, 0xBE, 0x64, 0xEA, 0x00,
];
/// `fixture::command(7)` with sequence 0 (target to host).
static COMMAND_SEQ_0: [u8; 89] = [
    0x00, 0x03, 0x03, 0x81, 0x01, 0x01, 0x01, 0x03, 0x07, 0x01, 0x01, 0x0C, 0x40, 0x3F, 0x02, 0x02,
    0x01, 0x7B, 0x14, 0x6E, 0x3F, 0xE8, 0x07, 0x01, 0x01, 0x02, 0x02, 0x01, 0x01, 0x01, 0x01, 0x01,
    0x02, 0x01, 0x02, 0x30, 0x34, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0A, 0x0B,
    0x0C, 0x0D, 0x0E, 0x0F, 0x10, 0x11, 0x12, 0x13, 0x14, 0x15, 0x16, 0x17, 0x18, 0x19, 0x1A, 0x1B,
    0x1C, 0x1D, 0x1E, 0x1F, 0x20, 0x21, 0x22, 0x23, 0x24, 0x25, 0x26, 0x27, 0x28, 0x29, 0x2A, 0x2B,
    0x2C, 0x2D, 0x2E, 0x2F, 0x2E, 0x87, 0xAB, 0x5B, 0x00,
];
/// The body of `SENSOR_SEQ_0` under kind 0x42, sequence 5, good CRC.
static UNKNOWN_KIND: [u8; 79] = [
    0x00, 0x04, 0x03, 0x42, 0x05, 0x01, 0x01, 0x07, 0x07, 0x01, 0x19, 0x04, 0x9E, 0x3F, 0x02, 0x01,
    0x04, 0x50, 0x9A, 0x44, 0x01, 0x05, 0x80, 0xBE, 0x01, 0x01, 0x01, 0x03, 0x48, 0x41, 0x02, 0x01,
    0x01, 0x01, 0x01, 0x01, 0x0D, 0xF0, 0xB3, 0x5A, 0x41, 0x7B, 0x14, 0xAE, 0x47, 0xE1, 0x7A, 0x84,
    0x3F, 0x01, 0x01, 0x01, 0x01, 0x01, 0x03, 0xE0, 0x3F, 0x01, 0x01, 0x01, 0x01, 0x01, 0x01, 0x06,
    0x40, 0xE8, 0x07, 0x01, 0x02, 0x09, 0x9A, 0x99, 0x99, 0x3E, 0xA7, 0x61, 0x8B, 0xFB, 0x00,
];
/// The body of `SENSOR_SEQ_0` under version 1 (the protocol before the command carried the
/// expected efficiency), sequence 5, good CRC.
static VERSION_1: [u8; 79] = [
    0x00, 0x04, 0x01, 0x01, 0x05, 0x01, 0x01, 0x07, 0x07, 0x01, 0x19, 0x04, 0x9E, 0x3F, 0x02, 0x01,
    0x04, 0x50, 0x9A, 0x44, 0x01, 0x05, 0x80, 0xBE, 0x01, 0x01, 0x01, 0x03, 0x48, 0x41, 0x02, 0x01,
    0x01, 0x01, 0x01, 0x01, 0x0D, 0xF0, 0xB3, 0x5A, 0x41, 0x7B, 0x14, 0xAE, 0x47, 0xE1, 0x7A, 0x84,
    0x3F, 0x01, 0x01, 0x01, 0x01, 0x01, 0x03, 0xE0, 0x3F, 0x01, 0x01, 0x01, 0x01, 0x01, 0x01, 0x06,
    0x40, 0xE8, 0x07, 0x01, 0x02, 0x09, 0x9A, 0x99, 0x99, 0x3E, 0x36, 0x8A, 0xE1, 0x27, 0x00,
];
/// Kind sensor, sequence 5, body `FF FF FF` (an unterminated varint), good CRC.
static MALFORMED_BODY: [u8; 16] = [
    0x00, 0x04, 0x03, 0x01, 0x05, 0x01, 0x01, 0x08, 0xFF, 0xFF, 0xFF, 0xCE, 0xAC, 0x0E, 0xB9, 0x00,
];
/// 40 bytes of line noise, zeros included (a burst while the line settles).
static GARBAGE: [u8; 40] = [
    0x5A, 0x00, 0xC3, 0x17, 0x00, 0x00, 0xFF, 0x01, 0x02, 0x9C, 0x44, 0x00, 0x03, 0x01, 0x01, 0x81,
    0x01, 0x00, 0xE7, 0x2D, 0x6B, 0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88, 0x99, 0xAA,
    0xBB, 0xCC, 0xDD, 0x00, 0x7E, 0x7E, 0x7E, 0x7E,
];

/// A good COBS run that decodes to 5 bytes: shorter than header plus CRC.
static SHORT_FRAME: [u8; 8] = [0x00, 0x06, 0x01, 0x01, 0x01, 0x02, 0x03, 0x00];

fn target() -> Receiver {
    Receiver::new(Direction::ToTarget)
}

/// Feeds `bytes` and returns every verdict in order.
fn feed(receiver: &mut Receiver, bytes: &[u8]) -> Vec<Result<Received, ReceiveError>> {
    bytes
        .iter()
        .filter_map(|&byte| receiver.push(byte))
        .collect()
}

fn accepted(sequence: u32, tick: u64) -> Result<Received, ReceiveError> {
    Ok(Received {
        sequence,
        message: fixture::sensor(tick),
    })
}

/// The counters after exactly `accepted` good frames and the given rejections.
fn counters(accepted: u32, rejections: RxCounters) -> RxCounters {
    RxCounters {
        accepted,
        ..rejections
    }
}

#[test]
fn golden_vectors_are_what_the_transmitter_emits() {
    let mut out = [0_u8; ENCODED_LEN_MAX];
    let len = encode_frame(&fixture::sensor(7), 0, &mut out).unwrap();
    assert_eq!(&out[..len], &SENSOR_SEQ_0[..]);
    let len = encode_frame(&fixture::command(7), 0, &mut out).unwrap();
    assert_eq!(&out[..len], &COMMAND_SEQ_0[..]);
}

#[test]
fn good_frames_in_order_are_accepted() {
    let mut rx = target();
    let mut stream = Vec::new();
    stream.extend_from_slice(&SENSOR_SEQ_0);
    stream.extend_from_slice(&SENSOR_SEQ_1);
    stream.extend_from_slice(&SENSOR_SEQ_2);
    assert_eq!(
        feed(&mut rx, &stream),
        vec![accepted(0, 7), accepted(1, 8), accepted(2, 9)]
    );
    assert_eq!(*rx.counters(), counters(3, RxCounters::default()));
}

#[test]
fn host_receives_command_frames() {
    let mut rx = Receiver::new(Direction::ToHost);
    let verdicts = feed(&mut rx, &COMMAND_SEQ_0);
    assert_eq!(
        verdicts,
        vec![Ok(Received {
            sequence: 0,
            message: fixture::command(7)
        })]
    );
}

#[test]
fn idle_delimiters_are_ignored() {
    let mut rx = target();
    assert!(feed(&mut rx, &[0; 16]).is_empty());
    assert_eq!(*rx.counters(), RxCounters::default());
}

/// The first half of a frame, then a whole one: the cut frame ends at the next frame's
/// leading delimiter, where its last COBS code points past the end (a framing error); the
/// whole one is accepted.
#[test]
fn frame_cut_in_half_is_rejected_and_next_accepted() {
    let mut rx = target();
    let mut stream = SENSOR_SEQ_0[..SENSOR_SEQ_0.len() / 2].to_vec();
    stream.extend_from_slice(&SENSOR_SEQ_1);
    assert_eq!(
        feed(&mut rx, &stream),
        vec![Err(ReceiveError::Framing), accepted(1, 8)]
    );
    let expected = RxCounters {
        framing: 1,
        ..RxCounters::default()
    };
    assert_eq!(*rx.counters(), counters(1, expected));
}

/// Reception starting in the middle of a frame (receiver switched on late): the tail's
/// first byte, 0x5A, is read as a COBS code pointing 90 bytes on, past the delimiter 40
/// bytes later, so the run is rejected as `Framing` and counted there alone; the next
/// frame is accepted.
#[test]
fn tail_of_frame_is_rejected_and_next_accepted() {
    let mut rx = target();
    let mut stream = SENSOR_SEQ_0[SENSOR_SEQ_0.len() / 2..].to_vec();
    stream.extend_from_slice(&SENSOR_SEQ_1);
    let verdicts = feed(&mut rx, &stream);
    assert_eq!(verdicts, vec![Err(ReceiveError::Framing), accepted(1, 8)]);
    let expected = RxCounters {
        framing: 1,
        ..RxCounters::default()
    };
    assert_eq!(*rx.counters(), counters(1, expected));
}

/// Every single-bit flip of every non-delimiter byte of a frame is rejected (CRC-32C
/// detects all 1-bit errors; a flip that creates a 0x00 splits the frame into two runs,
/// both rejected), and the next good frame is accepted each time.
#[test]
fn every_flipped_bit_is_rejected_and_next_accepted() {
    for index in 1..SENSOR_SEQ_0.len() - 1 {
        for bit in 0..8 {
            let mut rx = target();
            let mut stream = SENSOR_SEQ_0.to_vec();
            stream[index] ^= 1 << bit;
            stream.extend_from_slice(&SENSOR_SEQ_1);
            let verdicts = feed(&mut rx, &stream);
            let (last, bad) = verdicts.split_last().unwrap();
            assert_eq!(*last, accepted(1, 8), "byte {index} bit {bit}");
            assert!(
                !bad.is_empty() && bad.iter().all(Result::is_err),
                "byte {index} bit {bit}"
            );
            assert_eq!(rx.counters().accepted, 1);
        }
    }
}

#[test]
fn burst_of_garbage_is_counted_and_next_frame_accepted() {
    let mut rx = target();
    let mut stream = GARBAGE.to_vec();
    stream.extend_from_slice(&SENSOR_SEQ_0);
    let verdicts = feed(&mut rx, &stream);
    let (last, bad) = verdicts.split_last().unwrap();
    assert_eq!(*last, accepted(0, 7));
    // Seven non-empty runs: six between the burst's zeros, and its tail `7E 7E 7E 7E`
    // ended by the frame's leading delimiter.
    assert_eq!(bad.len(), 7, "{bad:?}");
    assert!(bad.iter().all(Result::is_err));
    let c = rx.counters();
    let rejected = c.framing + c.truncated + c.crc + c.oversize;
    assert_eq!(rejected, 7, "{c:?}");
}

#[test]
fn replayed_frame_is_rejected_and_counted() {
    let mut rx = target();
    let mut stream = SENSOR_SEQ_0.to_vec();
    stream.extend_from_slice(&SENSOR_SEQ_1);
    stream.extend_from_slice(&SENSOR_SEQ_1);
    let verdicts = feed(&mut rx, &stream);
    assert_eq!(
        verdicts[2],
        Err(ReceiveError::Replayed {
            sequence: 1,
            last: 1
        })
    );
    assert_eq!(
        *rx.counters(),
        counters(
            2,
            RxCounters {
                replayed: 1,
                ..RxCounters::default()
            }
        )
    );
}

/// 2 arrives before 1: 2 is accepted with one frame counted lost, the late 1 is rejected.
#[test]
fn out_of_order_frame_is_rejected_and_gap_counted() {
    let mut rx = target();
    let mut stream = SENSOR_SEQ_0.to_vec();
    stream.extend_from_slice(&SENSOR_SEQ_2);
    stream.extend_from_slice(&SENSOR_SEQ_1);
    let verdicts = feed(&mut rx, &stream);
    assert_eq!(verdicts[..2], [accepted(0, 7), accepted(2, 9)]);
    assert_eq!(
        verdicts[2],
        Err(ReceiveError::Replayed {
            sequence: 1,
            last: 2
        })
    );
    let expected = RxCounters {
        replayed: 1,
        lost: 1,
        ..RxCounters::default()
    };
    assert_eq!(*rx.counters(), counters(2, expected));
}

/// Serial-number arithmetic: `u32::MAX` then 0 is in order, across the wrap.
#[test]
fn sequence_wraps_around() {
    let mut rx = target();
    let mut out = [0_u8; ENCODED_LEN_MAX];
    for sequence in [u32::MAX - 1, u32::MAX, 0, 1] {
        let len = encode_frame(&fixture::sensor(1), sequence, &mut out).unwrap();
        let verdicts = feed(&mut rx, &out[..len]);
        assert_eq!(verdicts, vec![accepted(sequence, 1)]);
    }
    assert_eq!(rx.counters().lost, 0);
}

/// The edge of serial-number order: a sequence 2³¹ − 1 ahead of the last accepted one is
/// newer (accepted, 2³¹ − 2 frames counted lost); one 2³¹ ahead is as far behind as
/// ahead, and is rejected as replayed.
#[test]
fn sequence_half_range_ahead_is_the_limit() {
    let mut out = [0_u8; ENCODED_LEN_MAX];
    let mut frame = |sequence: u32| {
        let len = encode_frame(&fixture::sensor(1), sequence, &mut out).unwrap();
        out[..len].to_vec()
    };
    let half = i32::MAX as u32;
    let mut rx = target();
    feed(&mut rx, &frame(5));
    assert_eq!(feed(&mut rx, &frame(5 + half)), vec![accepted(5 + half, 1)]);
    assert_eq!(rx.counters().lost, half - 1);
    let mut rx = target();
    feed(&mut rx, &frame(5));
    assert_eq!(
        feed(&mut rx, &frame(5 + half + 1)),
        vec![Err(ReceiveError::Replayed {
            sequence: 5 + half + 1,
            last: 5
        })]
    );
}

/// Every rejection reads as its cause, with its context.
#[test]
fn errors_display_their_cause() {
    assert_eq!(ReceiveError::Crc.to_string(), "CRC mismatch");
    assert_eq!(
        ReceiveError::Version(VERSION + 1).to_string(),
        format!("protocol version {}, expected {VERSION}", VERSION + 1)
    );
    assert_eq!(
        ReceiveError::Replayed {
            sequence: 1,
            last: 2
        }
        .to_string(),
        "sequence 1 not newer than 2"
    );
    assert_eq!(
        crate::link::frame::FrameError::Truncated.to_string(),
        format!("frame shorter than {} bytes", HEADER_LEN + CRC_LEN)
    );
}

#[test]
fn unknown_kind_is_rejected_and_counted() {
    let mut rx = target();
    let mut stream = UNKNOWN_KIND.to_vec();
    stream.extend_from_slice(&SENSOR_SEQ_0);
    assert_eq!(
        feed(&mut rx, &stream),
        vec![Err(ReceiveError::UnknownKind(0x42)), accepted(0, 7)]
    );
    let expected = RxCounters {
        unknown_kind: 1,
        ..RxCounters::default()
    };
    assert_eq!(*rx.counters(), counters(1, expected));
}

#[test]
fn other_version_is_rejected_and_counted() {
    let mut rx = target();
    assert_eq!(
        feed(&mut rx, &VERSION_1),
        vec![Err(ReceiveError::Version(1))]
    );
    assert_eq!(rx.counters().version, 1);
}

#[test]
fn message_for_other_endpoint_is_rejected_and_counted() {
    let mut rx = target();
    assert_eq!(
        feed(&mut rx, &COMMAND_SEQ_0),
        vec![Err(ReceiveError::WrongDirection)]
    );
    assert_eq!(rx.counters().wrong_direction, 1);
}

/// A malformed body with a good CRC does not advance the sequence: the frame after it
/// with a lower number is still accepted.
#[test]
fn malformed_body_is_rejected_without_touching_sequence() {
    let mut rx = target();
    let mut stream = MALFORMED_BODY.to_vec();
    stream.extend_from_slice(&SENSOR_SEQ_0);
    assert_eq!(
        feed(&mut rx, &stream),
        vec![Err(ReceiveError::Malformed), accepted(0, 7)]
    );
    assert_eq!(rx.counters().malformed, 1);
}

#[test]
fn short_frame_is_truncated() {
    let mut rx = target();
    assert_eq!(
        feed(&mut rx, &SHORT_FRAME),
        vec![Err(ReceiveError::Truncated)]
    );
    assert_eq!(rx.counters().truncated, 1);
}

/// 1000 bytes without a delimiter (a stuck line) overflow the buffer: one `oversize`, and
/// the next frame is accepted.
#[test]
fn endless_run_is_oversize_and_next_accepted() {
    let mut rx = target();
    let mut stream = vec![0x55_u8; 1000];
    stream.extend_from_slice(&SENSOR_SEQ_0);
    assert_eq!(
        feed(&mut rx, &stream),
        vec![Err(ReceiveError::Oversize), accepted(0, 7)]
    );
    assert_eq!(rx.counters().oversize, 1);
}

/// The CRC of the frame the receiver last decoded, recomputed independently of it.
fn frame_crc_matches(stuffed: &[u8]) -> bool {
    let mut raw = stuffed.to_vec();
    match cobs::decode_in_place(&mut raw) {
        Ok(len) => Frame::new_checked(&raw[..len]).is_ok_and(|frame| frame.verify_crc()),
        Err(_) => false,
    }
}

/// Splits a stream into the runs between delimiters, as the receiver sees them.
fn runs(stream: &[u8]) -> Vec<&[u8]> {
    stream
        .split(|&byte| byte == 0)
        .filter(|run| !run.is_empty())
        .collect()
}

proptest! {
    /// Arbitrary bytes never panic the receiver, and any frame it accepts has a matching
    /// CRC: checked by re-decoding each delimited run independently.
    #[test]
    fn arbitrary_bytes_never_panic_nor_yield_bad_crc(
        stream in proptest::collection::vec(any::<u8>(), 0..2048)
    ) {
        let mut rx = target();
        let verdicts = feed(&mut rx, &stream);
        let delimited: Vec<&[u8]> = {
            let mut all = runs(&stream);
            if stream.last() != Some(&0) {
                all.pop();
            }
            all
        };
        prop_assert_eq!(verdicts.len(), delimited.len());
        for (verdict, run) in verdicts.iter().zip(&delimited) {
            if verdict.is_ok() {
                prop_assert!(frame_crc_matches(run));
            }
        }
    }

    /// Frames whose header and payload are damaged and whose CRC is then recomputed, as
    /// a faulty transmitter would send them: the CRC check passes, so what follows it
    /// runs (version, kind, direction, body decoding, sequence), which random bytes never
    /// reach (a 32-bit CRC passes by chance once in 2³²). None panics; each is rejected
    /// for its content, never as `Crc`, `Framing` or `Truncated`, or accepted with the
    /// sequence its header carries; a good frame sent after it with a sequence
    /// well ahead is accepted. Catches a decoding path that trusts a checksummed frame.
    #[test]
    fn checksummed_damaged_frames_are_judged_on_content(
        flips in proptest::collection::vec((any::<usize>(), 1_u8..=255), 1..4),
        resize in prop_oneof![3 => Just(0_isize), 1 => -8_isize..8],
    ) {
        let mut out = [0_u8; ENCODED_LEN_MAX];
        let len = encode_frame(&fixture::sensor(3), 3, &mut out).unwrap();
        let mut raw = out[1..len - 1].to_vec();
        let raw_len = cobs::decode_in_place(&mut raw).unwrap();
        raw.truncate(raw_len - CRC_LEN);
        let body_len = raw.len().saturating_add_signed(resize).max(HEADER_LEN);
        raw.resize(body_len, 0x5a);
        for (at, mask) in &flips {
            let at = at % raw.len();
            raw[at] ^= mask;
        }
        raw.extend_from_slice(&[0; CRC_LEN]);
        Frame::new_unchecked(&mut raw[..]).fill_crc();
        let mut stuffed = vec![0_u8; cobs::max_encoding_length(raw.len()) + 2];
        let n = cobs::encode(&raw, &mut stuffed[1..]);
        stuffed.truncate(n + 2);
        let version = raw[0];
        let sequence = u32::from_le_bytes(raw[2..6].try_into().unwrap());
        let good = 1_u32 << 30;
        let good_len = encode_frame(&fixture::sensor(u64::from(good)), good, &mut out).unwrap();
        stuffed.extend_from_slice(&out[..good_len]);
        let mut rx = target();
        let verdicts = feed(&mut rx, &stuffed);
        prop_assert_eq!(verdicts.len(), 2);
        match &verdicts[0] {
            Ok(received) => {
                prop_assert_eq!(version, VERSION);
                prop_assert_eq!(received.sequence, sequence);
            }
            Err(e) => prop_assert!(
                !matches!(e, ReceiveError::Crc | ReceiveError::Framing | ReceiveError::Truncated),
                "{:?}", e
            ),
        }
        if verdicts[0].as_ref().is_ok_and(|r| r.sequence.wrapping_sub(good) < 1 << 31) {
            prop_assert!(verdicts[1].is_err());
        } else {
            prop_assert!(verdicts[1].is_ok(), "{:?}", verdicts[1]);
        }
    }

    /// Good frames with garbage, cuts and bit flips in between: every accepted message is
    /// one that was sent, in sending order, and every intact frame after a gap is accepted.
    #[test]
    fn damaged_stream_yields_only_sent_messages(
        damage in proptest::collection::vec(
            (any::<u8>(), proptest::collection::vec(any::<u8>(), 0..40)),
            1..30,
        )
    ) {
        let mut rx = target();
        let mut out = [0_u8; ENCODED_LEN_MAX];
        let mut stream = Vec::new();
        let mut intact = Vec::new();
        for (sequence, (mode, noise)) in (0_u32..).zip(&damage) {
            let message = fixture::sensor(u64::from(sequence));
            let len = encode_frame(&message, sequence, &mut out).unwrap();
            let mut bytes = out[..len].to_vec();
            match mode % 4 {
                0 => intact.push(sequence),
                // Keep the leading delimiter and at most all but the last stuffed byte.
                1 => bytes.truncate(1 + usize::from(*mode) % (len - 2)),
                2 => bytes[1 + usize::from(*mode) % (len - 2)] ^= 1 << (mode % 8),
                _ => {
                    intact.push(sequence);
                    stream.extend_from_slice(noise);
                }
            }
            stream.extend_from_slice(&bytes);
        }
        let accepted: Vec<u32> = feed(&mut rx, &stream)
            .into_iter()
            .filter_map(Result::ok)
            .map(|received| {
                assert_eq!(received.message, fixture::sensor(u64::from(received.sequence)));
                received.sequence
            })
            .collect();
        prop_assert_eq!(accepted, intact);
    }
}
