//! Small dense numerics shared by calibration and analysis: one Householder QR with its
//! triangular solves ([`qr`]), Lawson–Hanson NNLS on top of it ([`nnls`]) and the χ²
//! distribution ([`chi2`]).

pub mod chi2;
pub mod nnls;
pub mod qr;
pub mod special;
