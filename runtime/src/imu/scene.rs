//! An IMU scene: the single-axis scene's sampling, ambient and turn rate, plus where the
//! IMU points — gravity and the Earth rate in the body frame, segment by segment.
//!
//! In each segment the IMU sits on a single-axis table whose axis is vertical: body vector
//! `up` points up, `north` north (level frame north–west–up). The table turns at the scene's
//! rate ω_t(t) about `up`, so the body sees `ω = ω_t·up + Ω_E·(sin L·up + cos L·n(θ))` and
//! `f = g·up`, where the north vector turns the other way in the body frame by the table
//! angle θ since the segment began (`n(θ) = north·cos θ − (up × north)·sin θ`). Rate steps
//! start segments of their own (the operator re-mounts the unit between steps), so θ is the
//! step's rate times the time since its start; a sinusoid or table rate is held to one
//! segment without Earth rate (the compiler refuses a latitude there). A flight gives its
//! specific force per body axis instead of gravity along `up`.

use std::vec::Vec;

use crate::kernel::triad::Vec3;
use crate::model::{RateProfile, Scene, SimError};

/// Standard gravity, m/s² (the specific force at rest unless a scene says otherwise).
pub const STANDARD_GRAVITY: f64 = 9.806_65;
/// The Earth's sidereal rotation rate, rad/s (IERS).
pub const EARTH_RATE: f64 = 7.292_115e-5;

/// Where the table stands from `start_s` until the next segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Start time, s (the first segment starts at 0).
    pub start_s: f64,
    /// Unit vector in the body frame pointing up (along the table axis).
    pub up: Vec3,
    /// Unit vector in the body frame pointing north at the segment's start, ⟂ `up`.
    pub north: Vec3,
}

/// A scene for an IMU.
#[derive(Debug, Clone, PartialEq)]
pub struct ImuScene {
    /// Sampling, duration, ambient, seed; `rate` is the table's rate about `up`.
    pub scene: Scene,
    /// At least one; start times increasing from 0.
    pub segments: Vec<Segment>,
    /// Local gravity, m/s².
    pub gravity_m_s2: f64,
    /// Latitude, rad; `None`: no Earth rate.
    pub latitude_rad: Option<f64>,
    /// A flight's specific force per body axis, in place of gravity along `up`.
    pub specific_force: Option<[ForceAxis; 3]>,
}

/// One body axis of a flight's specific force: `mean + amplitude·sin(2π·frequency·t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceAxis {
    /// m/s².
    pub mean_m_s2: f64,
    /// m/s² (0: constant).
    pub amplitude_m_s2: f64,
    /// Hz.
    pub frequency_hz: f64,
}

impl ForceAxis {
    fn at(&self, t: f64) -> f64 {
        let phase = 2.0 * core::f64::consts::PI * self.frequency_hz * t;
        self.mean_m_s2 + self.amplitude_m_s2 * libm::sin(phase)
    }
}

/// The true inputs at one instant, body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// Angular rate, rad/s.
    pub rate_rad_s: Vec3,
    /// Specific force, m/s².
    pub specific_force_m_s2: Vec3,
}

fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

impl ImuScene {
    /// Checks what the simulator relies on: segments present, ordered, unit and orthogonal.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |m: &str| Err(SimError::Invalid(m.into()));
        let Some(first) = self.segments.first() else {
            return bad("an IMU scene needs at least one segment");
        };
        if first.start_s != 0.0
            || self
                .segments
                .windows(2)
                .any(|w| w[1].start_s <= w[0].start_s)
        {
            return bad("IMU scene segments must start at 0 s and increase");
        }
        let dot = |a: &Vec3, b: &Vec3| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        for s in &self.segments {
            let ok = (dot(&s.up, &s.up) - 1.0).abs() < 1e-9
                && (dot(&s.north, &s.north) - 1.0).abs() < 1e-9
                && dot(&s.up, &s.north).abs() < 1e-9;
            if !ok {
                return bad("IMU scene segments need orthogonal unit `up` and `north` vectors");
            }
        }
        if !(self.gravity_m_s2.is_finite() && self.gravity_m_s2 >= 0.0) {
            return bad("gravity must be finite and non-negative");
        }
        if self.latitude_rad.is_some()
            && matches!(
                self.scene.rate,
                RateProfile::Sinusoid { .. } | RateProfile::Table { .. }
            )
        {
            return bad("Earth rate needs a static, constant or stepped table rate");
        }
        let finite = |a: &ForceAxis| {
            [a.mean_m_s2, a.amplitude_m_s2, a.frequency_hz]
                .iter()
                .all(|v| v.is_finite())
        };
        if self.specific_force.is_some_and(|f| !f.iter().all(finite)) {
            return bad("a flight's specific force must be finite");
        }
        Ok(())
    }

    /// The inputs in segment `seg` at time `t` with table rate `w` (rad/s) about `up`.
    pub fn inputs(&self, seg: usize, t: f64, w: f64) -> Inputs {
        let s = &self.segments[seg];
        let mut rate = s.up.map(|u| w * u);
        if let Some(lat) = self.latitude_rad {
            let theta = w * (t - s.start_s);
            let west = cross(&s.up, &s.north);
            let (sin_t, cos_t) = (libm::sin(theta), libm::cos(theta));
            let (sin_l, cos_l) = (libm::sin(lat), libm::cos(lat));
            for i in 0..3 {
                let n = s.north[i] * cos_t - west[i] * sin_t;
                rate[i] += EARTH_RATE * (sin_l * s.up[i] + cos_l * n);
            }
        }
        Inputs {
            rate_rad_s: rate,
            specific_force_m_s2: match &self.specific_force {
                Some(f) => f.map(|a| a.at(t)),
                None => s.up.map(|u| self.gravity_m_s2 * u),
            },
        }
    }
}
