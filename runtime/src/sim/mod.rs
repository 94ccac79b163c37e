//! The reference simulator: named random streams ([`stream`]), exact discrete-time noise
//! generators ([`noise`], [`kasdin`]), the generic [`simulator`] of one run and the
//! [`scene`] driver over profiles. Feature `sim` (rand, realfft).

mod batch;
pub mod fleet;
pub mod kasdin;
pub mod noise;
pub mod scene;
pub mod simulator;
pub mod stream;
