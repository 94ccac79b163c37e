//! Files in and out: recordings (CSV and `.npy`), the checked columns the loop commands take
//! from them, atomic writes, and the SVG plots.

pub mod atomic;
pub mod columns;
pub mod guard;
pub mod memory;
pub mod plot;
pub mod recording;
pub mod signals;
