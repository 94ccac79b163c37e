//! An IMU: a gyro triad and an accelerometer triad as plain SI data, their simulator and
//! their calibration.
//!
//! Each axis is a single-axis model ([`GyroModel`]: noise, turn-on draws, thermal terms,
//! output chain) whose input is that axis's *indicated* value `y = K·x + b + G·f + G2·(f∘f)`
//! ([`crate::kernel::triad`]). An accelerometer axis reuses the same model with m/s² in
//! place of rad/s (VRW in m/s/√s where the gyro has ARW in rad/√s, and so on): the runtime
//! is unit-agnostic, the compiler checks the dimensions.

/// Calibration of the axis terms (feature `analysis`).
#[cfg(feature = "analysis")]
pub mod calibrate;
/// The scene driver (feature `sim`).
#[cfg(feature = "sim")]
pub mod run;
/// Scenes: attitude, Earth rate and table rotations.
pub mod scene;
/// The simulator (feature `sim`).
#[cfg(feature = "sim")]
pub mod sim;

use std::string::String;

use crate::kernel::KernelError;
use crate::kernel::compensator::Compensator;
use crate::kernel::imu::ImuCompensator;
use crate::kernel::triad::{ImuInverse, TriadInverse, TriadTerms};
use crate::model::GyroModel;

/// One triad: each axis's single-axis model and the axis terms that couple them.
#[derive(Debug, Clone, PartialEq)]
pub struct Triad {
    /// The single-axis model of each axis, in the order of [`ImuModel::axes`].
    pub axes: [GyroModel; 3],
    /// Misalignment, cross-axis, fixed scale factors and biases, g-sensitivity.
    pub terms: TriadTerms,
}

/// A whole IMU.
#[derive(Debug, Clone, PartialEq)]
pub struct ImuModel {
    /// The spec's name.
    pub name: String,
    /// The body axes' names (e.g. `x`, `y`, `z`).
    pub axes: [String; 3],
    /// The gyro triad.
    pub gyro: Triad,
    /// The accelerometer triad; `None`: the specific force is known exactly (a gyro-only IMU).
    pub accel: Option<Triad>,
}

impl ImuModel {
    /// The compensator of this IMU at sample period `dt`: each axis's thermal model as its
    /// calibration, the axis terms inverted. A gyro-only IMU gets ideal accelerometers
    /// (feed it the true specific force, in m/s², as their outputs).
    pub fn compensator(&self, dt: f64) -> Result<ImuCompensator, KernelError> {
        let gyro = self.gyro.compensators(dt)?;
        let (accel, accel_terms) = match &self.accel {
            Some(a) => (a.compensators(dt)?, a.terms),
            None => (ideal_accels(dt)?, TriadTerms::IDEAL),
        };
        let inverse = ImuInverse {
            gyro: TriadInverse::new(self.gyro.terms)?,
            accel: TriadInverse::new(accel_terms)?,
        };
        Ok(ImuCompensator::new(gyro, accel, inverse))
    }
}

impl Triad {
    fn compensators(&self, dt: f64) -> Result<[Compensator; 3], KernelError> {
        let [a, b, c] = &self.axes;
        Ok([
            Compensator::from_model(a, dt)?,
            Compensator::from_model(b, dt)?,
            Compensator::from_model(c, dt)?,
        ])
    }
}

fn ideal_accels(dt: f64) -> Result<[Compensator; 3], KernelError> {
    let c = crate::kernel::imu::ideal_accel(dt)?;
    Ok([c.clone(), c.clone(), c])
}

#[cfg(all(test, feature = "sim"))]
pub(crate) mod tests;
