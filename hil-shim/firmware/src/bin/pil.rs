//! Processor in the loop: the flight controller on the Cortex-M4F, driven over UART0 by
//! the host (`tether_hil::link::TargetLink`). The host first sends the configuration and
//! initial tether length: the target validates it with `Config::validate` and builds the
//! controller, or answers with the refused field. Each good sensor frame then steps the
//! controller once and is answered with one command frame; sensor frames before a valid
//! configuration are answered with `Hold` and counted; bad frames are counted in the
//! health the answers carry. The target clock is SysTick at 10 Hz (the default tick);
//! a link silent for more than 20 ticks makes the winch command `Hold`.
//!
//! Log (defmt, `info`, from this loop only, never from inside `Controller::step`): each
//! configure verdict (accepted, or the refused field and problem), each change of the
//! answered mode (its `Mode::code`) or winch direction, at the controller tick of the
//! answer, and each change of the link state, at the target clock's tick (with the stale
//! episodes and the rejected-frame total so far). Under QEMU the frames go
//! out on semihosting stdout (`defmt-semihosting`), which `tether-sim pil` decodes into
//! `pil-defmt.log`; with the feature `rtt` the same lines go to `defmt-rtt` for a real
//! board.
//!
//! Stack: painted at start (`stack.rs`); the high-water mark is logged after each
//! configuration (which builds the controller) and the stack repainted, then read every
//! 100th answer and logged when it grew ("stack high water N bytes stepping"). The link,
//! the controller and every message live in a static initialized at build time, not on
//! `main`'s stack.
//!
//! Run by the host: `tether-sim pil` (the scenario's plant in the loop) and
//! `cargo run --release -p tether-hil --features std --example pil_twin -- <this ELF>`
//! (scripted inputs, checked against a controller stepped on the host) start QEMU with
//! UART0 on a local TCP socket and stop it at the end.
#![no_std]
#![no_main]

use cortex_m::peripheral::{Peripherals, syst::SystClkSource};
use cortex_m_rt::entry;
#[cfg(feature = "rtt")]
use defmt_rtt as _;
#[cfg(not(feature = "rtt"))]
use defmt_semihosting as _;
use panic_semihosting as _;
use tether_controller::Problem;
use tether_controller::{Config, Mode};
use tether_hil::link::{LinkState, TargetLink};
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
    let (Some(mut uart), Some(peripherals)) = (Uart::take(), Peripherals::take()) else {
        exit(100)
    };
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
    let mut configures = 0_u32;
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
        if let Some(Ok(answer)) = link.serve(byte, now_tick) {
            uart.write_all(answer);
            logged.log_changes(link, now_tick);
            answered = answered.wrapping_add(1);
            let (count, _) = link.configure_outcome();
            if count != configures {
                // Configuring builds the controller, passing through the stack: its peak
                // is logged apart, and the stepping is measured from a fresh paint.
                configures = count;
                defmt::info!(
                    "stack high water {=usize} bytes at configure #{=u32}",
                    stack::used_bytes(),
                    count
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
