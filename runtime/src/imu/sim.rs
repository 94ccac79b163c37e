//! The IMU simulator: six single-axis simulators fed with their axes' indicated values.
//!
//! Channel c (gyros x, y, z = 0, 1, 2; accelerometers = 3, 4, 5) runs the single-axis
//! simulator with seed `channel_seed(seed, c)`, so channels are independent and a channel's
//! numbers depend only on (seed, c).

use crate::imu::ImuModel;
use crate::kernel::triad::{TriadTerms, Vec3};
use crate::model::SimError;
use crate::sim::simulator::{Output, Simulator};

/// The SplitMix64 finaliser (Steele, Lea & Flood 2014), as in `sim::fleet`, under its own
/// domain tag so a channel seed never equals a fleet unit or run seed by construction.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The seed of channel `channel` of an IMU run with `seed`.
pub fn channel_seed(seed: u64, channel: u64) -> u64 {
    const IMU_TAG: u64 = 3;
    [IMU_TAG, seed, channel]
        .iter()
        .fold(0x7361_676e_6163_6d63, |h, &p| mix(h ^ p))
}

/// One simulated IMU sample: each channel's single-axis output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuOutput {
    /// Gyros x, y, z.
    pub gyro: [Output; 3],
    /// Accelerometers x, y, z; `None` for a gyro-only IMU.
    pub accel: Option<[Output; 3]>,
}

/// A triad's three simulators and its axis terms.
#[derive(Debug, Clone)]
struct TriadSim {
    axes: [Simulator; 3],
    terms: TriadTerms,
}

impl TriadSim {
    fn step(&mut self, x: &Vec3, f: &Vec3, ambient_k: f64) -> [Output; 3] {
        let y = self.terms.indicated(x, f);
        let [a, b, c] = &mut self.axes;
        [
            a.step(y[0], ambient_k),
            b.step(y[1], ambient_k),
            c.step(y[2], ambient_k),
        ]
    }
}

/// The IMU simulator for one run.
#[derive(Debug, Clone)]
pub struct ImuSimulator {
    gyro: TriadSim,
    accel: Option<TriadSim>,
}

impl ImuSimulator {
    /// The simulator of `model` for one run with `seed`, sampled every `dt` seconds.
    pub fn new(model: &ImuModel, seed: u64, dt: f64) -> Result<Self, SimError> {
        let sims = |t: &crate::imu::Triad, first: u64| -> Result<TriadSim, SimError> {
            let [a, b, c] = &t.axes;
            Ok(TriadSim {
                axes: [
                    Simulator::new(a, channel_seed(seed, first), dt)?,
                    Simulator::new(b, channel_seed(seed, first + 1), dt)?,
                    Simulator::new(c, channel_seed(seed, first + 2), dt)?,
                ],
                terms: t.terms,
            })
        };
        Ok(Self {
            gyro: sims(&model.gyro, 0)?,
            accel: model.accel.as_ref().map(|a| sims(a, 3)).transpose()?,
        })
    }

    /// The turn-on draws of each channel: (bias, relative SF), gyros then accelerometers
    /// (zeros for absent accelerometers).
    pub fn turn_on(&self) -> [(f64, f64); 6] {
        let mut out = [(0.0, 0.0); 6];
        for i in 0..3 {
            out[i] = self.gyro.axes[i].turn_on();
            if let Some(a) = &self.accel {
                out[3 + i] = a.axes[i].turn_on();
            }
        }
        out
    }

    /// One sample for true rate `omega` (rad/s) and specific force `f` (m/s²) in the body
    /// frame, at ambient temperature `ambient_k`.
    pub fn step(&mut self, omega: &Vec3, f: &Vec3, ambient_k: f64) -> ImuOutput {
        ImuOutput {
            gyro: self.gyro.step(omega, f, ambient_k),
            accel: self.accel.as_mut().map(|a| a.step(f, &[0.0; 3], ambient_k)),
        }
    }
}
