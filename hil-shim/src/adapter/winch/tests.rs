//! The winch driver against embedded-hal-mock: exact expected output transactions.
//!
//! Test winch: full duty (1000 counts) is 2 m/s, rate limit 1 m/s, acceleration limit
//! 0.5 m/s², tick 0.1 s. So the ramp step is 0.05 m/s per tick = 25 duty counts, and the
//! rate limit is duty 500. Direction pin high deploys; brake pin low engages.

use super::*;
use embedded_hal_mock::eh1::MockError;
use embedded_hal_mock::eh1::digital::{Mock as PinMock, State, Transaction as Pin};
use embedded_hal_mock::eh1::pwm::{Mock as PwmMock, Transaction as Pwm};
use std::io::ErrorKind;

const MAX_DUTY: u16 = 1_000;

fn config() -> WinchConfig {
    WinchConfig {
        full_duty_rate_m_s: 2.0,
        max_rate_m_s: 1.0,
        max_accel_m_s2: 0.5,
        tick_s: 0.1,
        deploy_level: PinState::High,
        brake_engaged_level: PinState::Low,
    }
}

/// Expected transactions, accumulated per output while a scenario is written.
#[derive(Default)]
struct Expect {
    motor: Vec<Pwm>,
    direction: Vec<Pin>,
    brake: Vec<Pin>,
}

impl Expect {
    fn new() -> Self {
        let mut expect = Self::default();
        expect.motor.push(Pwm::max_duty_cycle(MAX_DUTY));
        expect.braked();
        expect
    }

    fn braked(&mut self) {
        self.motor.push(Pwm::set_duty_cycle(0));
        self.brake.push(Pin::set(State::Low));
    }

    fn running(&mut self, deploy: bool, duty: u16) {
        self.direction
            .push(Pin::set(if deploy { State::High } else { State::Low }));
        self.brake.push(Pin::set(State::High));
        self.motor.push(Pwm::set_duty_cycle(duty));
    }

    /// Runs `scenario` on a driver over mocks expecting exactly these transactions.
    fn check(self, scenario: impl FnOnce(&mut WinchDriver<PwmMock, PinMock, PinMock>)) {
        let motor = PwmMock::new(&self.motor);
        let direction = PinMock::new(&self.direction);
        let brake = PinMock::new(&self.brake);
        let (mut driver, started) =
            WinchDriver::new(motor, direction, brake, config().validate().unwrap());
        assert_eq!(started, Ok(()));
        scenario(&mut driver);
        let (mut motor, mut direction, mut brake) = driver.release();
        motor.done();
        direction.done();
        brake.done();
    }
}

/// The driver's rate within 1e-6 m/s (f32 sums of 0.05 steps; the limits themselves are
/// reached exactly by clamping, well inside this).
#[track_caller]
fn assert_rate(driver: &WinchDriver<PwmMock, PinMock, PinMock>, expected_m_s: f32) {
    let rate = driver.rate_m_s();
    assert!(
        (rate - expected_m_s).abs() < 1e-6,
        "rate {rate}, expected {expected_m_s}"
    );
}

fn deploy(rate_m_s: f32) -> WinchCommand {
    WinchCommand::Deploy { rate_m_s }
}

#[test]
fn new_driver_stops_and_brakes() {
    Expect::new().check(|driver| {
        assert_eq!(driver.state(), WinchState::Braked);
        assert_rate(driver, 0.0);
    });
}

/// From rest to 1 m/s: duty 25, 50, … 500 in 20 ticks (0.05 m/s per tick), then steady.
#[test]
fn deploy_ramps_at_acceleration_limit_to_rate() {
    let mut expect = Expect::new();
    for tick in 1..=20_u16 {
        expect.running(true, 25 * tick);
    }
    expect.running(true, 500);
    expect.check(|driver| {
        for _ in 0..21 {
            driver.apply(deploy(1.0)).unwrap();
        }
        assert_rate(driver, 1.0);
        assert_eq!(driver.state(), WinchState::Running);
    });
}

/// A command above the rate limit stops at the limit (duty 500), never beyond.
#[test]
fn rate_is_clamped_to_limit() {
    let mut expect = Expect::new();
    for tick in 1..=20_u16 {
        expect.running(false, 25 * tick);
    }
    for _ in 0..5 {
        expect.running(false, 500);
    }
    expect.check(|driver| {
        for _ in 0..25 {
            driver
                .apply(WinchCommand::Retrieve { rate_m_s: 40.0 })
                .unwrap();
        }
        assert_rate(driver, -1.0);
    });
}

/// Deploying at 0.075 m/s (duty 38, rounded from 37.5), then retrieve: 0.025 (duty 13),
/// then the ramp would cross zero (−0.025) but stops at 0 for one tick, where the direction
/// pin flips at zero duty (no reversal under load); then −0.05 (duty 25).
#[test]
fn reversal_stops_at_zero_before_direction_flips() {
    let mut expect = Expect::new();
    expect.running(true, 25);
    expect.running(true, 38);
    expect.running(true, 13);
    expect.running(false, 0);
    expect.running(false, 25);
    expect.check(|driver| {
        driver.apply(deploy(0.075)).unwrap();
        driver.apply(deploy(0.075)).unwrap();
        let retrieve = WinchCommand::Retrieve { rate_m_s: 1.0 };
        driver.apply(retrieve).unwrap();
        driver.apply(retrieve).unwrap();
        assert_rate(driver, 0.0);
        assert_eq!(driver.state(), WinchState::Running);
        driver.apply(retrieve).unwrap();
        assert_rate(driver, -0.05);
    });
}

/// Hold from 0.1 m/s ramps down (duty 25) and engages the brake once at rest.
#[test]
fn hold_ramps_down_then_brakes() {
    let mut expect = Expect::new();
    expect.running(true, 25);
    expect.running(true, 50);
    expect.running(true, 25);
    expect.braked();
    expect.braked();
    expect.check(|driver| {
        driver.apply(deploy(0.1)).unwrap();
        driver.apply(deploy(0.1)).unwrap();
        driver.apply(WinchCommand::Hold).unwrap();
        assert_eq!(driver.state(), WinchState::Running);
        driver.apply(WinchCommand::Hold).unwrap();
        assert_eq!(driver.state(), WinchState::Braked);
        driver.apply(WinchCommand::Hold).unwrap();
    });
}

/// A fault at speed stops at once (no ramp) and brakes; commands are then ignored (safe
/// outputs re-asserted) until the fault is cleared; the ramp restarts from zero.
#[test]
fn fault_stops_at_once_and_latches_until_cleared() {
    let mut expect = Expect::new();
    expect.running(true, 25);
    expect.running(true, 50);
    expect.braked();
    expect.braked();
    expect.running(true, 25);
    expect.check(|driver| {
        driver.apply(deploy(1.0)).unwrap();
        driver.apply(deploy(1.0)).unwrap();
        driver.fault().unwrap();
        assert_eq!(driver.state(), WinchState::Fault);
        assert_rate(driver, 0.0);
        driver.apply(deploy(1.0)).unwrap();
        assert_eq!(driver.state(), WinchState::Fault);
        driver.clear_fault();
        assert_eq!(driver.state(), WinchState::Braked);
        driver.apply(deploy(1.0)).unwrap();
    });
}

#[test]
fn non_finite_command_is_a_fault() {
    let mut expect = Expect::new();
    expect.braked();
    expect.check(|driver| {
        assert_eq!(
            driver.apply(deploy(f32::NAN)),
            Err(WinchError::NonFiniteCommand)
        );
        assert_eq!(driver.state(), WinchState::Fault);
    });
}

/// A PWM bus error is wrapped with its kind, the driver faults and still tries the safe
/// outputs (duty 0, then brake).
#[test]
fn motor_bus_error_is_wrapped_and_faults() {
    let motor = PwmMock::new(&[
        Pwm::max_duty_cycle(MAX_DUTY),
        Pwm::set_duty_cycle(0),
        Pwm::set_duty_cycle(25).with_error(MockError::Io(ErrorKind::NotConnected)),
        Pwm::set_duty_cycle(0),
    ]);
    let direction = PinMock::new(&[Pin::set(State::High)]);
    let brake = PinMock::new(&[
        Pin::set(State::Low),
        Pin::set(State::High),
        Pin::set(State::Low),
    ]);
    let (mut driver, started) =
        WinchDriver::new(motor, direction, brake, config().validate().unwrap());
    assert_eq!(started, Ok(()));
    assert_eq!(
        driver.apply(deploy(1.0)),
        Err(WinchError::Motor(pwm::ErrorKind::Other))
    );
    assert_eq!(driver.state(), WinchState::Fault);
    let (mut motor, mut direction, mut brake) = driver.release();
    motor.done();
    direction.done();
    brake.done();
}

/// A brake pin that fails at start-up leaves the driver in fault with the error named.
#[test]
fn brake_error_at_start_is_reported() {
    let motor = PwmMock::new(&[Pwm::max_duty_cycle(MAX_DUTY), Pwm::set_duty_cycle(0)]);
    let direction = PinMock::new(&[]);
    let brake = PinMock::new(&[Pin::set(State::Low).with_error(MockError::Io(ErrorKind::Other))]);
    let (driver, started) = WinchDriver::new(motor, direction, brake, config().validate().unwrap());
    assert_eq!(started, Err(WinchError::Brake(digital::ErrorKind::Other)));
    assert_eq!(driver.state(), WinchState::Fault);
    let (mut motor, mut direction, mut brake) = driver.release();
    motor.done();
    direction.done();
    brake.done();
}

#[test]
fn invalid_fields_are_named() {
    let good = config();
    let cases = [
        (
            WinchConfig {
                full_duty_rate_m_s: f32::INFINITY,
                ..good
            },
            WinchConfigError::FullDutyRate,
        ),
        (
            WinchConfig {
                max_rate_m_s: 2.5,
                ..good
            },
            WinchConfigError::MaxRate,
        ),
        (
            WinchConfig {
                max_rate_m_s: -1.0,
                ..good
            },
            WinchConfigError::MaxRate,
        ),
        (
            WinchConfig {
                max_accel_m_s2: f32::NAN,
                ..good
            },
            WinchConfigError::MaxAccel,
        ),
        (
            WinchConfig {
                tick_s: 0.0,
                ..good
            },
            WinchConfigError::TickPeriod,
        ),
    ];
    for (config, error) in cases {
        assert_eq!(config.validate(), Err(error));
    }
}
