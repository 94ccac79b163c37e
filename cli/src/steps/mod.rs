//! The steps of the loop (identify, calibrate, compensate, compare) that a command and the
//! demo both run: the computation's CLI side and its report. Commands never import each
//! other; what two of them share lives here.

pub mod comparison;
pub mod compensation;
pub mod imu;
pub mod noise;
pub mod thermal;
