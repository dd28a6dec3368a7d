//! Processor in the loop: the flight controller on the Cortex-M4F, driven over UART0 by
//! the host (`tether_hil::link::TargetLink`). The host first sends the configuration and
//! initial tether length: the target validates it with `Config::validate` and builds the
//! controller, or answers with the refused field. Each good sensor frame then steps the
//! controller once and is answered with one command frame; sensor frames before a valid
//! configuration are answered with `Hold` and counted; bad frames are counted in the
//! health the answers carry. The target clock is SysTick at 10 Hz (the default tick);
//! a link silent for more than 20 ticks makes the winch command `Hold`.
//!
//! Reset: after every step the controller's snapshot is saved into the kept RAM
//! (`kept.rs`: RAM no ELF section covers, so a system reset keeps it, used as a NOR flash
//! by the controller's `SnapshotStore`), and the step's log records are answered only
//! once it is saved; a configuration erases it (a new flight). A reset message from the
//! host (a rig's power switch) cuts the power during the next step's save after the bytes
//! it names: that step is answered, the UART drained, and the core reset
//! (`SCB::sys_reset`, SYSRESETREQ). The firmware boots again from the top with the kept
//! RAM as the cut left it; the host's restore message then rebuilds the controller from it
//! (`Controller::restore`: resumed, or holding with the reason logged).
//!
//! Log (defmt, `info`, from this loop only, never from inside `Controller::step`): each
//! configure verdict (accepted, or the refused field and problem), each change of the
//! answered mode (its `Mode::code`) or winch direction, at the controller tick of the
//! answer, each restore's outcome, each reset (at the tick of the step whose save it cut)
//! and each change of the link state, at the target clock's tick (with the stale
//! episodes and the rejected-frame total so far). Under QEMU the frames go
//! out on semihosting stdout (`defmt-semihosting`), which `tether-sim pil` decodes into
//! `pil-defmt.log`; with the feature `rtt` the same lines go to `defmt-rtt` for a real
//! board.
//!
//! Stack: painted at start (`stack.rs`); the high-water mark is logged once the snapshot
//! store is built ("at boot") and after each configuration or restore (which build the
//! controller), the stack repainted each time, then read every 100th answer and logged
//! when it grew ("stack high water N bytes stepping"). The link, the controller and every
//! message live in a static initialized at build time, not on `main`'s stack; the store in
//! a static filled at boot.
//!
//! Run by the host: `tether-sim pil` (the scenario's plant in the loop) and
//! `cargo run --release -p tether-hil --features std --example pil_twin -- <this ELF>`
//! (scripted inputs, checked against a controller stepped on the host) start QEMU with
//! UART0 on a local TCP socket and stop it at the end.
#![no_std]
#![no_main]

use cortex_m::peripheral::{Peripherals, SCB, syst::SystClkSource};
use cortex_m_rt::entry;
#[cfg(feature = "rtt")]
use defmt_rtt as _;
#[cfg(not(feature = "rtt"))]
use defmt_semihosting as _;
use panic_semihosting as _;
use tether_controller::{Config, Mode};
use tether_controller::{Problem, Restored, Staleness};
use tether_hil::link::{LinkState, TargetLink};
use tether_hil_firmware::kept::{Kept, KeptFlash};
use tether_hil_firmware::{exit::exit, stack, uart::Uart};

/// Target ticks without a good frame before the link is stale.
const STALE_TIMEOUT_TICKS: u64 = 20;
/// Core clock of the mps2-an386 image, Hz (SysTick counts it).
const CORE_CLOCK_HZ: u64 = 25_000_000;

/// Answered frames between two reads of the stack's high-water mark.
const STACK_CHECK_EVERY: u32 = 100;

#[entry]
fn main() -> ! {
    // The link (the controller and every message in it) lives in a static, initialized
    // at build time: built at run time, it would pass through this stack.
    static mut LINK: TargetLink = TargetLink::new(STALE_TIMEOUT_TICKS);
    // The snapshot store over the kept RAM (its buffers, 7 KB, in this static).
    static mut KEPT: Option<Kept> = None;
    stack::paint();
    let (Some(mut uart), Some(peripherals)) = (Uart::take(), Peripherals::take()) else {
        exit(100)
    };
    let Some(kept) = KeptFlash::take().and_then(|flash| Kept::boot(flash, KEPT)) else {
        exit(101)
    };
    defmt::info!(
        "stack high water {=usize} bytes at boot",
        stack::used_bytes()
    );
    // The staleness clock runs before any configuration arrives, at the default tick.
    let reload = CORE_CLOCK_HZ * u64::from(Config::default().tick_period_us) / 1_000_000;
    let mut systick = peripherals.SYST;
    systick.set_clock_source(SystClkSource::Core);
    systick.set_reload(
        u32::try_from(reload.saturating_sub(1))
            .unwrap_or(0x00FF_FFFF)
            .min(0x00FF_FFFF),
    );
    systick.clear_current();
    systick.enable_counter();

    let link: &'static mut TargetLink = LINK;
    let (mut answered, mut stack_high) = (0_u32, 0_usize);
    let (mut configures, mut restores) = (0_u32, 0_u32);
    stack::paint();
    let mut now_tick: u64 = 0;
    let mut logged = Logged::of(link);
    defmt::info!("pil firmware up: waiting for the configuration");
    loop {
        if systick.has_wrapped() {
            now_tick += 1;
            // No winch on this rig: the guarded command only shows in the link state.
            let _ = link.guard(now_tick);
            logged.log_changes(link, now_tick);
        }
        let Some(byte) = uart.read_byte() else {
            continue;
        };
        if let Some(Ok(answer)) = link.serve_kept(byte, now_tick, kept) {
            uart.write_all(answer);
            logged.log_changes(link, now_tick);
            if link.reset_due() {
                // The power cut of the host's reset: the answer out, then the core reset.
                uart.flush();
                defmt::info!("tick {=u64}: power cut, reset", link.decision().0.count());
                SCB::sys_reset();
            }
            answered = answered.wrapping_add(1);
            let (count, _) = link.configure_outcome();
            let (restored, _) = link.restore_outcome();
            if count != configures || restored != restores {
                // Configuring and restoring build the controller, passing through the
                // stack: the peak is logged apart, and the stepping is measured from a
                // fresh paint.
                configures = count;
                restores = restored;
                defmt::info!(
                    "stack high water {=usize} bytes at configure #{=u32}, restore #{=u32}",
                    stack::used_bytes(),
                    count,
                    restored
                );
                stack::paint();
                stack_high = 0;
            } else if answered % STACK_CHECK_EVERY == 0 {
                let used = stack::used_bytes();
                if used > stack_high {
                    stack_high = used;
                    defmt::info!(
                        "stack high water {=usize} bytes stepping, after {=u32} answers",
                        used,
                        answered
                    );
                }
            }
        }
    }
}

/// What the log last said about the link: a line goes out when the link moves off it.
struct Logged {
    configures: u32,
    restores: u32,
    mode: Mode,
    direction: &'static str,
    state: LinkState,
}

impl Logged {
    /// The state of `link` as it stands, logged as nothing new.
    fn of(link: &TargetLink) -> Self {
        let (_, command, mode) = link.decision();
        Self {
            configures: link.configure_outcome().0,
            restores: link.restore_outcome().0,
            mode,
            direction: command.name(),
            state: link.health().link,
        }
    }

    /// Logs each way `link` differs from the last lines; `now_tick` is the target clock.
    fn log_changes(&mut self, link: &TargetLink, now_tick: u64) {
        if let (count, Some(outcome)) = link.configure_outcome()
            && count != self.configures
        {
            self.configures = count;
            match outcome {
                Ok(()) => defmt::info!("configure #{=u32}: accepted", count),
                Err(error) => defmt::info!(
                    "configure #{=u32}: refused field {=str} ({=str})",
                    count,
                    error.field,
                    match error.problem {
                        Problem::NotFinite => "not finite",
                        Problem::OutOfRange => "out of range",
                    }
                ),
            }
        }
        if let (count, Some(restored)) = link.restore_outcome()
            && count != self.restores
        {
            self.restores = count;
            let (outcome, age_ticks) = match restored {
                Restored::Resumed { age_ticks } => ("resumed", age_ticks),
                Restored::Stale(Staleness::TooOld { age_ticks }) => ("stale (too old)", age_ticks),
                Restored::Stale(Staleness::ClockBack) => ("stale (clock back)", 0),
                Restored::Stale(Staleness::OtherConfig) => ("stale (another configuration)", 0),
                Restored::Damaged(_) => ("damaged", 0),
            };
            defmt::info!(
                "restore #{=u32}: {=str}, snapshot {=u64} ticks old",
                count,
                outcome,
                age_ticks
            );
        }
        let (tick, command, mode) = link.decision();
        if mode != self.mode {
            self.mode = mode;
            defmt::info!("tick {=u64}: mode code {=u8}", tick.count(), mode.code());
        }
        let direction = command.name();
        if direction != self.direction {
            self.direction = direction;
            defmt::info!("tick {=u64}: winch {=str}", tick.count(), direction);
        }
        let health = link.health();
        if health.link != self.state {
            self.state = health.link;
            defmt::info!(
                "target clock {=u64}: link {=str}, {=u32} stale episodes, {=u64} frames rejected",
                now_tick,
                match health.link {
                    LinkState::Waiting => "waiting",
                    LinkState::Fresh => "fresh",
                    LinkState::Stale => "stale",
                },
                health.stale_episodes,
                health.rx.rejected()
            );
        }
    }
}
