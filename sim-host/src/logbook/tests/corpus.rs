//! Logs for the streaming tests: a synthetic flight of two bang-bang modes with every
//! kind of record, and that log damaged every way a file is (flipped bits, a run of
//! them, reserved bytes under a recomputed CRC, truncations, garbage, duplicated,
//! reordered, removed and concatenated records). Built from records, not a simulation,
//! so that the golden outputs do not move when the physics does.

use super::{
    CSV_HEADER, Comparison, Log, Stream, compare, csv_row, diff, diff_json, inspect, inspect_json,
    inspect_stream, verdict,
};
use std::f32::consts::PI;
use std::io::Cursor;
use tether_controller::log::{
    CommandKind, HEADER_LEN, Header, RECORD_LEN, Reason, Record, Verdict,
};
use tether_controller::{
    Config, Faults, Limit, ModeKind, Rejection, StopReason, Tick, WinchCommand,
};

/// A deterministic generator of small numbers (a 32-bit LCG).
struct Lcg(u32);

impl Lcg {
    fn next(&mut self) -> u32 {
        self.0 = self.0.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        self.0 >> 8
    }
    fn unit(&mut self) -> f32 {
        (self.next() % 10_000) as f32 / 10_000.0
    }
}

/// The header of every corpus log (a fixed build id: the golden outputs do not move
/// with the crate's version).
fn header() -> Header {
    let mut h = Header::new(&Config::default(), 0);
    h.build_id = *b"golden\0\0";
    h.tether_min_m = 20_000.0;
    h.tether_max_m = 180_000.0;
    h.winch_rate_max_m_s = 400.0;
    h
}

/// The records of the synthetic flight: an accepted engage of raise-apsides, then
/// retrieve and deploy moves about f = 0 and π with an orbit update inside some and a
/// trim after others, faults, a stale-α stop, a refused telecommand, an engage of
/// spin-up with moves about the quarter points of α, an over-limit record.
fn flight() -> Vec<Record> {
    let a = header().accel_step_m_s();
    let mut rng = Lcg(20_261_215);
    let mut out: Vec<Record> = Vec::new();
    let mut tick = 5u64;
    let push = |out: &mut Vec<Record>,
                tick: u64,
                mode: ModeKind,
                command,
                reason,
                faults: u16,
                alpha: f32,
                f: f32,
                l: f32,
                step: f32| {
        out.push(Record {
            tick: Tick::new(tick),
            sequence: out.len() as u32,
            mode_code: mode.code(),
            command,
            step_m_s: step,
            reason,
            faults: Faults(faults),
            alpha_rad: alpha,
            true_anomaly_rad: f,
            length_m: l,
        });
    };
    let engage =
        |m: ModeKind| Reason::Telecommand(CommandKind::Engage(m.code()), Verdict::Accepted);
    let raise = ModeKind::RaiseApsides;
    push(
        &mut out,
        tick,
        raise,
        WinchCommand::Hold,
        engage(raise),
        0,
        0.3,
        6.1,
        20_000.0,
        0.0,
    );
    let mut length = 20_000.0f32;
    for k in 0..40u64 {
        let centre = if k % 2 == 0 { 0.0 } else { PI };
        let f0 = (centre - 0.2 + 0.05 * rng.unit()).rem_euclid(2.0 * PI);
        let rate = 3.0 + 397.0 * rng.unit();
        let command = if k % 2 == 0 {
            WinchCommand::Retrieve { rate_m_s: rate }
        } else {
            WinchCommand::Deploy { rate_m_s: rate }
        };
        tick += 40 + u64::from(rng.next() % 200);
        push(
            &mut out,
            tick,
            raise,
            command,
            Reason::Law,
            0,
            rng.unit() * 6.0,
            f0,
            length,
            if k % 2 == 0 { -a } else { a },
        );
        if k % 3 == 0 {
            tick += 7;
            let update = Reason::OrbitUpdate(if k % 9 == 0 {
                Verdict::Rejected(Rejection::BadOrbit)
            } else {
                Verdict::Accepted
            });
            push(
                &mut out,
                tick,
                raise,
                command,
                update,
                0,
                1.0,
                f0 + 0.1,
                length,
                0.0,
            );
        }
        length += if k % 2 == 0 {
            -120_000.0 * rng.unit() - 10_000.0
        } else {
            120_000.0 * rng.unit() + 10_000.0
        };
        length = length.clamp(20_000.0, 180_000.0);
        tick += 20 + u64::from(rng.next() % 50);
        let f1 = (centre + 0.2 + 0.05 * rng.unit()).rem_euclid(2.0 * PI);
        let faults = if k == 17 {
            Faults::STALE_ALPHA | Faults::SPIN_TOO_SLOW
        } else if k % 5 == 0 {
            Faults::SPIN_TOO_SLOW
        } else {
            0
        };
        push(
            &mut out,
            tick,
            raise,
            WinchCommand::Hold,
            Reason::Law,
            faults,
            2.0,
            f1,
            length,
            0.0,
        );
        if k % 4 == 1 {
            tick += 3;
            push(
                &mut out,
                tick,
                raise,
                WinchCommand::Retrieve { rate_m_s: 0.01 },
                Reason::Law,
                0,
                2.0,
                f1 + 0.01,
                length,
                0.0,
            );
            tick += 2;
            push(
                &mut out,
                tick,
                raise,
                WinchCommand::Hold,
                Reason::Law,
                0,
                2.0,
                f1 + 0.02,
                length - 0.5,
                0.0,
            );
        }
        if k == 23 {
            tick += 1;
            push(
                &mut out,
                tick,
                raise,
                WinchCommand::Hold,
                Reason::Stop(StopReason::StaleAlpha),
                Faults::STALE_ALPHA,
                2.0,
                f1,
                length,
                0.0,
            );
            tick += 1;
            let refused = Reason::Telecommand(
                CommandKind::Engage(raise.code()),
                Verdict::Rejected(Rejection::LawRefused(StopReason::SpinTooSlow)),
            );
            push(
                &mut out,
                tick,
                raise,
                WinchCommand::Hold,
                refused,
                0,
                2.0,
                f1,
                length,
                0.0,
            );
        }
    }
    let spin = ModeKind::SpinUp;
    tick += 10;
    push(
        &mut out,
        tick,
        spin,
        WinchCommand::Hold,
        engage(spin),
        0,
        0.1,
        1.0,
        length,
        0.0,
    );
    for k in 0..12u64 {
        let quarter = (k % 4) as f32 * 0.5 * PI;
        tick += 30 + u64::from(rng.next() % 30);
        let command = if k % 2 == 0 {
            WinchCommand::Deploy { rate_m_s: 5.0 }
        } else {
            WinchCommand::Retrieve { rate_m_s: 5.0 }
        };
        push(
            &mut out,
            tick,
            spin,
            command,
            Reason::Law,
            Faults::SPIN_TOO_SLOW,
            (quarter - 0.1 + 0.02 * rng.unit()).rem_euclid(2.0 * PI),
            2.0,
            length,
            if k % 2 == 0 { a } else { -a },
        );
        length += if k % 2 == 0 { 3_000.0 } else { -3_000.0 };
        tick += 10;
        push(
            &mut out,
            tick,
            spin,
            WinchCommand::Hold,
            Reason::Law,
            Faults::SPIN_TOO_SLOW,
            (quarter + 0.1 + 0.02 * rng.unit()).rem_euclid(2.0 * PI),
            2.0,
            length,
            0.0,
        );
    }
    tick += 4;
    push(
        &mut out,
        tick,
        ModeKind::Safe,
        WinchCommand::Hold,
        Reason::OverLimit(Limit::Tension),
        Faults::TENSION,
        1.0,
        2.0,
        length,
        0.0,
    );
    tick += 9;
    push(
        &mut out,
        tick,
        ModeKind::Safe,
        WinchCommand::Hold,
        Reason::TargetReached,
        Faults::TENSION,
        1.0,
        2.0,
        length,
        0.0,
    );
    out
}

fn encode(records: &[Record]) -> Vec<u8> {
    let mut b = header().encode().to_vec();
    for r in records {
        b.extend_from_slice(&r.encode());
    }
    b
}

/// Byte offset of record `k` of an undamaged log.
fn at(k: usize) -> usize {
    HEADER_LEN + k * RECORD_LEN
}

/// Every corpus log by name: the flight, then its damaged copies.
pub fn logs() -> Vec<(&'static str, Vec<u8>)> {
    let records = flight();
    let good = encode(&records);
    let mut out = vec![("flight", good.clone())];
    let flip = |name, spots: &[(usize, u8)]| {
        let mut b = good.clone();
        for &(i, bit) in spots {
            b[i] ^= bit;
        }
        (name, b)
    };
    out.push(flip("flip-first", &[(at(0) + 40, 0x01)]));
    out.push(flip("flip-mid", &[(at(35) + 10, 0x80)]));
    out.push(flip("flip-sync", &[(at(60) + 2, 0x04)]));
    out.push(flip(
        "flip-run",
        &[(at(70) + 20, 2), (at(71) + 20, 2), (at(72) + 20, 2)],
    ));
    out.push(flip(
        "flip-many",
        &[
            (at(3) + 5, 1),
            (at(50) + 30, 8),
            (at(51) + 49, 1),
            (at(120) + 1, 0x40),
            (at(121) + 47, 2),
        ],
    ));
    let mut reserved = good.clone();
    let r = at(3);
    reserved[r + 26] = 0x01;
    let crc = tether_controller::log::checksum(&reserved[r..r + 48]);
    reserved[r + 48..r + 52].copy_from_slice(&crc.to_le_bytes());
    out.push(("reserved", reserved));
    out.push(("trunc-mid", good[..good.len() - 17].to_vec()));
    out.push(("trunc-first", good[..HEADER_LEN + 30].to_vec()));
    out.push(("header-only", good[..HEADER_LEN].to_vec()));
    let mut garbage = good.clone();
    garbage.splice(
        at(10)..at(10),
        b"TTRC garbage TTRC and more".iter().copied(),
    );
    let cut = at(20) + 33;
    garbage.drain(cut..cut + 20);
    out.push(("garbage", garbage));
    let mut dup = records.clone();
    let again: Vec<Record> = records[40..50].to_vec();
    dup.splice(50..50, again);
    out.push(("dup", encode(&dup)));
    let mut reorder = records.clone();
    reorder.swap(10, 11);
    reorder.swap(30, 90);
    out.push(("reorder", encode(&reorder)));
    let mut removed = records.clone();
    removed.remove(7);
    removed.drain(100..110);
    out.push(("removed", encode(&removed)));
    let mut edited = records.clone();
    edited[60].length_m += 1.5;
    edited[61].tick = Tick::new(edited[61].tick.count() + 1);
    edited.remove(5);
    out.push(("edited", encode(&edited)));
    let mut concat = good.clone();
    concat.extend_from_slice(&good[at(0)..at(30)]);
    out.push(("concat", concat));
    out
}

/// The pairs `log diff` is asked about: the flight against each damaged copy both ways,
/// and two damaged copies against each other.
pub fn pairs() -> Vec<(&'static str, &'static str)> {
    let names: Vec<&'static str> = logs().into_iter().map(|(n, _)| n).collect();
    let mut out = Vec::new();
    for &n in &names {
        out.push(("flight", n));
        if n != "flight" {
            out.push((n, "flight"));
        }
    }
    out.extend([
        ("dup", "reorder"),
        ("flip-many", "garbage"),
        ("removed", "flip-run"),
    ]);
    out
}

/// FNV-1a, 64 bits: the digest of an output in `golden.txt`.
fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

fn stream(bytes: &[u8], chunk: usize) -> Stream<Cursor<&[u8]>> {
    Stream::new(Cursor::new(bytes), "log".to_owned(), chunk).unwrap()
}

/// What `log inspect` (text, `--json`, `-q` without the file name, `-v`) and `log export
/// --csv` print for `bytes`, read `chunk` bytes at a time, as the CLI puts it together.
fn log_outputs(bytes: &[u8], chunk: usize) -> Vec<(&'static str, Vec<u8>)> {
    let tick_s = f64::from(stream(bytes, chunk).header().tick_period_us) * 1e-6;
    let mut events = crate::output::events::EventFinder::new(tick_s);
    let (mut decisions, mut csv) = (Vec::new(), CSV_HEADER.to_owned());
    let (i, details) = inspect_stream(stream(bytes, chunk), |r| {
        decisions.extend(events.push(r));
        csv_row(&mut csv, r, header().tick_period_us);
    })
    .unwrap();
    let verbose = inspect(&i)
        + &super::details(&details)
        + &crate::output::events::listing_of(i.records, &decisions);
    vec![
        ("inspect", inspect(&i).into_bytes()),
        ("inspect-json", inspect_json(&i).into_bytes()),
        ("inspect-q", format!("{}\n", verdict(&i)).into_bytes()),
        ("inspect-v", verbose.into_bytes()),
        ("csv", csv.into_bytes()),
    ]
}

/// What `log diff` (text, `-v`, `-q`, `--json`) prints for `a` and `b`, read `chunk`
/// bytes at a time.
fn diff_outputs(a: &[u8], b: &[u8], chunk: usize) -> Vec<(&'static str, Vec<u8>)> {
    let of = |all| {
        let side = |bytes| (Cursor::new(bytes), "log".to_owned());
        compare(side(a), side(b), all, chunk).unwrap()
    };
    let text = |c: &Comparison| diff(c).unwrap_or_else(|| "identical".to_owned());
    let (shown, every) = (of(false), of(true));
    vec![
        ("diff", format!("{}\n", text(&shown)).into_bytes()),
        ("diff-v", format!("{}\n", text(&every)).into_bytes()),
        (
            "diff-q",
            format!("{}\n", text(&shown).lines().next().unwrap_or("")).into_bytes(),
        ),
        ("diff-json", diff_json(&every).into_bytes()),
    ]
}

/// The outputs of every corpus log and pair, `kind name digest length` a line (the
/// format of `golden.txt`).
fn manifest(chunk: usize) -> Vec<String> {
    let logs = logs();
    let bytes = |name: &str| &logs.iter().find(|(n, _)| *n == name).unwrap().1;
    let mut out = Vec::new();
    let line =
        |kind: &str, name: &str, o: &[u8]| format!("{kind} {name} {:016x} {}", fnv(o), o.len());
    for (name, log) in &logs {
        for (kind, o) in log_outputs(log, chunk) {
            out.push(line(kind, name, &o));
        }
    }
    for (a, b) in pairs() {
        for (kind, o) in diff_outputs(bytes(a), bytes(b), chunk) {
            out.push(line(kind, &format!("{a}:{b}"), &o));
        }
    }
    out
}

/// The log tool reads a log a chunk at a time and prints what it printed when it read
/// the whole file: `golden.txt` holds the digest and length of every output (`log
/// inspect` text, `--json`, `-q`, `-v`; `log export --csv`; `log diff` text, `-v`, `-q`,
/// `--json`) of the corpus logs and pairs, taken with the whole-file tool before it
/// streamed; every chunk length from 1 byte (a record split across every boundary) to
/// longer than a log gives them all. `--ulog` reads the same as `ulog::encode` of the
/// whole log. Catches a record or damaged span lost, split or read twice at a chunk's
/// end, a diff that pairs or orders its differences otherwise, and a streamed count,
/// extreme or gap that differs from the whole-file one.
///
/// When an output changes on purpose, `TETHER_BLESS=1 cargo test -p tether-sim
/// streaming_outputs` writes `golden.txt` anew from this tool's outputs (and compares
/// nothing that run); review its diff before committing it.
#[test]
fn streaming_outputs_are_the_whole_file_outputs() {
    const GOLDEN: &str = include_str!("golden.txt");
    if std::env::var_os("TETHER_BLESS").is_some() {
        let comments = GOLDEN.lines().filter(|l| l.starts_with('#'));
        let mut outputs = manifest(crate::logbook::CHUNK);
        outputs.sort_unstable();
        let lines: Vec<String> = comments.map(str::to_owned).chain(outputs).collect();
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/src/logbook/tests/golden.txt");
        std::fs::write(path, lines.join("\n") + "\n").expect("golden.txt written");
        return;
    }
    let mut golden: Vec<&str> = GOLDEN.lines().filter(|l| !l.starts_with('#')).collect();
    golden.sort_unstable();
    for chunk in [1, 7, 51, 52, 53, 100, 333, 4096] {
        let mut got = manifest(chunk);
        got.sort_unstable();
        assert_eq!(got.len(), golden.len(), "chunk {chunk}");
        for (g, want) in got.iter().zip(&golden) {
            assert_eq!(g, want, "chunk {chunk}");
        }
    }
    let about = crate::output::ulog::About {
        scenario: "log",
        outcome: "command log only (no run outcome)",
    };
    for (name, bytes) in logs() {
        let whole = Log::parse(&bytes).unwrap();
        let tick_s = whole.tick_s();
        let expected =
            crate::output::ulog::encode(about, &whole.header, &whole.records, &[], tick_s);
        for chunk in [1, 51, 53, 4096] {
            let mut e = crate::output::ulog::Encoder::new(about, &whole.header, tick_s);
            let mut got = Vec::new();
            stream(&bytes, chunk)
                .for_each(|r| {
                    e.record(r);
                    got.extend(e.take());
                })
                .unwrap();
            got.extend(e.finish());
            assert!(got == expected, "{name}, chunk {chunk}: the ULog differs");
        }
    }
}
