//! Winch driver: turns the controller's [`WinchCommand`]
//! into motor duty, direction and brake outputs over embedded-hal 1.0.
//!
//! Summary: [`WinchDriver`] owns a PWM channel ([`SetDutyCycle`]) for motor speed and two
//! [`OutputPin`]s for direction and brake. Each tick, [`WinchDriver::apply`] moves the
//! commanded reel rate towards the command's signed rate by at most
//! `max_accel_m_s2 · tick_s`, clamps it to `max_rate_m_s`, and writes all three outputs
//! (re-asserted every tick, so a glitched output register heals at the next tick).
//!
//! Algorithm: duty = round(|rate| / `full_duty_rate_m_s` · max duty). A reversal stops at
//! zero for one tick before the direction pin changes, so the H-bridge never switches
//! direction under load. The brake engages when the command holds (target rate zero) and
//! the ramp has reached zero: duty goes to zero first, then the brake. On a fault (an
//! output error, a non-finite command, or [`WinchDriver::fault`]) the driver stops at once,
//! without ramping (the brake takes the load), and stays stopped until
//! [`WinchDriver::clear_fault`].
//!
//! Errors: each bus error is wrapped in [`WinchError`] with the portable kind from the
//! HAL error's `.kind()`, naming the output that failed.
//!
//! Assumptions and limitations: open-loop rate (duty proportional to rate); closing the
//! loop on the encoder belongs to the controller's winch model. The controller already
//! limits rate and acceleration; the driver's limits are the hardware's, a second guard.
//!
//! Parameters: [`WinchConfig`].
//!
//! [`WinchCommand`]: tether_controller::WinchCommand
//! [`WinchDriver`]: crate::adapter::WinchDriver
//! [`SetDutyCycle`]: embedded_hal::pwm::SetDutyCycle
//! [`OutputPin`]: embedded_hal::digital::OutputPin
//! [`WinchDriver::apply`]: crate::adapter::WinchDriver::apply
//! [`WinchDriver::fault`]: crate::adapter::WinchDriver::fault
//! [`WinchDriver::clear_fault`]: crate::adapter::WinchDriver::clear_fault
//! [`WinchError`]: crate::adapter::WinchError
//! [`WinchConfig`]: crate::adapter::WinchConfig

use embedded_hal::digital::{self, OutputPin, PinState};
use embedded_hal::pwm::{self, SetDutyCycle};
use tether_controller::WinchCommand;

/// Winch hardware parameters; checked once by [`WinchConfig::validate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WinchConfig {
    /// Reel rate at full duty, m/s; finite, > 0.
    pub full_duty_rate_m_s: f32,
    /// Largest rate magnitude the driver commands, m/s; finite, in (0, `full_duty_rate_m_s`].
    pub max_rate_m_s: f32,
    /// Largest change of rate per second, m/s²; finite, > 0.
    pub max_accel_m_s2: f32,
    /// Tick period (time between two `apply` calls), s; finite, > 0.
    pub tick_s: f32,
    /// Level of the direction pin that deploys (the other level retrieves).
    pub deploy_level: PinState,
    /// Level of the brake pin that engages the brake (typically `Low` for a
    /// fail-safe, spring-applied brake).
    pub brake_engaged_level: PinState,
}

/// A field of [`WinchConfig`] that is out of range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum WinchConfigError {
    /// `full_duty_rate_m_s` is not finite and positive.
    FullDutyRate,
    /// `max_rate_m_s` is not in (0, `full_duty_rate_m_s`].
    MaxRate,
    /// `max_accel_m_s2` is not finite and positive.
    MaxAccel,
    /// `tick_s` is not finite and positive.
    TickPeriod,
}

impl core::fmt::Display for WinchConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let field = match self {
            Self::FullDutyRate => "full_duty_rate_m_s must be finite and > 0",
            Self::MaxRate => "max_rate_m_s must be in (0, full_duty_rate_m_s]",
            Self::MaxAccel => "max_accel_m_s2 must be finite and > 0",
            Self::TickPeriod => "tick_s must be finite and > 0",
        };
        f.write_str(field)
    }
}

impl core::error::Error for WinchConfigError {}

/// A configuration that passed [`WinchConfig::validate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValidWinchConfig(WinchConfig);

impl WinchConfig {
    /// Checks every field; the first one out of range is named.
    pub fn validate(self) -> Result<ValidWinchConfig, WinchConfigError> {
        let positive = |x: f32| x.is_finite() && x > 0.0;
        if !positive(self.full_duty_rate_m_s) {
            return Err(WinchConfigError::FullDutyRate);
        }
        if !positive(self.max_rate_m_s) || self.max_rate_m_s > self.full_duty_rate_m_s {
            return Err(WinchConfigError::MaxRate);
        }
        if !positive(self.max_accel_m_s2) {
            return Err(WinchConfigError::MaxAccel);
        }
        if !positive(self.tick_s) {
            return Err(WinchConfigError::TickPeriod);
        }
        Ok(ValidWinchConfig(self))
    }
}

/// An output of the winch failed, or the command could not be flown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum WinchError {
    /// The motor PWM channel failed.
    Motor(pwm::ErrorKind),
    /// The direction pin failed.
    Direction(digital::ErrorKind),
    /// The brake pin failed.
    Brake(digital::ErrorKind),
    /// The command's rate is NaN or infinite.
    NonFiniteCommand,
}

impl core::fmt::Display for WinchError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Motor(kind) => write!(f, "motor PWM failed: {kind}"),
            Self::Direction(kind) => write!(f, "direction pin failed: {kind}"),
            Self::Brake(kind) => write!(f, "brake pin failed: {kind}"),
            Self::NonFiniteCommand => write!(f, "winch command rate is not finite"),
        }
    }
}

impl core::error::Error for WinchError {}

/// What the driver is doing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum WinchState {
    /// Stopped with the brake engaged.
    Braked,
    /// Brake released, reel driven (possibly at zero rate during a reversal).
    Running,
    /// Stopped and braked after a fault; commands are ignored until cleared.
    Fault,
}

/// The winch driver over a PWM channel and two output pins.
#[derive(Debug)]
pub struct WinchDriver<M, D, B> {
    motor: M,
    direction: D,
    brake: B,
    config: WinchConfig,
    max_duty: u16,
    rate_m_s: f32,
    state: WinchState,
}

impl<M: SetDutyCycle, D: OutputPin, B: OutputPin> WinchDriver<M, D, B> {
    /// Takes the outputs and puts the winch in a safe state: zero duty, brake engaged.
    /// On an output error the driver is returned in [`WinchState::Fault`] with the error.
    pub fn new(
        motor: M,
        direction: D,
        brake: B,
        config: ValidWinchConfig,
    ) -> (Self, Result<(), WinchError>) {
        let max_duty = motor.max_duty_cycle();
        let mut driver = Self {
            motor,
            direction,
            brake,
            config: config.0,
            max_duty,
            rate_m_s: 0.0,
            state: WinchState::Braked,
        };
        let result = driver.write_braked();
        if result.is_err() {
            driver.state = WinchState::Fault;
        }
        (driver, result)
    }

    /// Applies one tick of `command`: ramps the rate and writes duty, direction and brake.
    /// In [`WinchState::Fault`] the safe outputs are re-asserted and the command ignored.
    pub fn apply(&mut self, command: WinchCommand) -> Result<(), WinchError> {
        if self.state == WinchState::Fault {
            return self.write_braked();
        }
        let target = command.signed_rate_m_s();
        if !target.is_finite() {
            return self.stop_on_fault(WinchError::NonFiniteCommand);
        }
        let max = self.config.max_rate_m_s;
        let target = target.clamp(-max, max);
        let step = self.config.max_accel_m_s2 * self.config.tick_s;
        let mut next = self.rate_m_s + (target - self.rate_m_s).clamp(-step, step);
        if next * self.rate_m_s < 0.0 {
            next = 0.0;
        }
        self.rate_m_s = next;
        let written = if next == 0.0 && target == 0.0 {
            self.state = WinchState::Braked;
            self.write_braked()
        } else {
            self.state = WinchState::Running;
            let deploy = if next == 0.0 {
                target > 0.0
            } else {
                next > 0.0
            };
            self.write_running(deploy, next.abs())
        };
        match written {
            Ok(()) => Ok(()),
            Err(error) => self.stop_on_fault(error),
        }
    }

    /// Stops at once (zero duty, brake engaged) and latches [`WinchState::Fault`].
    pub fn fault(&mut self) -> Result<(), WinchError> {
        self.state = WinchState::Fault;
        self.rate_m_s = 0.0;
        self.write_braked()
    }

    /// Leaves [`WinchState::Fault`]: braked at rest; the next command ramps from zero.
    pub fn clear_fault(&mut self) {
        if self.state == WinchState::Fault {
            self.state = WinchState::Braked;
        }
    }

    /// The signed reel rate commanded this tick, m/s (positive deploying).
    pub const fn rate_m_s(&self) -> f32 {
        self.rate_m_s
    }

    /// What the driver is doing.
    pub const fn state(&self) -> WinchState {
        self.state
    }

    /// Gives the outputs back.
    pub fn release(self) -> (M, D, B) {
        (self.motor, self.direction, self.brake)
    }

    fn stop_on_fault(&mut self, error: WinchError) -> Result<(), WinchError> {
        // Best effort: the first error is the one reported; the safe outputs are still
        // attempted even if the failed output is one of them.
        let _ = self.fault();
        Err(error)
    }

    fn write_braked(&mut self) -> Result<(), WinchError> {
        self.motor
            .set_duty_cycle(0)
            .map_err(|e| WinchError::Motor(pwm::Error::kind(&e)))?;
        self.brake
            .set_state(self.config.brake_engaged_level)
            .map_err(|e| WinchError::Brake(digital::Error::kind(&e)))
    }

    fn write_running(&mut self, deploy: bool, speed_m_s: f32) -> Result<(), WinchError> {
        let deploy_level = self.config.deploy_level;
        let level = if deploy { deploy_level } else { !deploy_level };
        self.direction
            .set_state(level)
            .map_err(|e| WinchError::Direction(digital::Error::kind(&e)))?;
        self.brake
            .set_state(!self.config.brake_engaged_level)
            .map_err(|e| WinchError::Brake(digital::Error::kind(&e)))?;
        let duty = self.duty(speed_m_s);
        self.motor
            .set_duty_cycle(duty)
            .map_err(|e| WinchError::Motor(pwm::Error::kind(&e)))
    }

    /// Duty for a rate magnitude: rounded to nearest, never above the maximum duty.
    fn duty(&self, speed_m_s: f32) -> u16 {
        let max = self.max_duty;
        let fraction = speed_m_s / self.config.full_duty_rate_m_s;
        // `as` saturates (and maps NaN to 0); `min` keeps it inside the channel's range.
        ((fraction * f32::from(max) + 0.5) as u16).min(max)
    }
}

#[cfg(test)]
mod tests;
