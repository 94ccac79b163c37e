//! The checked `imu:` section (SI) and its lowering to the runtime's [`ImuModel`].
//!
//! Each axis has a whole single-axis [`Model`]: the gyros the spec's `model:` with the
//! axis's `per_axis` overrides merged in, the accelerometers `imu.accel` likewise. The triad
//! terms (fixed biases, scale factors, misalignment, cross-axis, g- and g²-sensitivity) couple
//! the axes ([`sagnac_runtime::kernel::triad`]).

use std::ops::Range;

use sagnac_runtime::imu::{ImuModel, Triad};
use sagnac_runtime::kernel::triad::TriadTerms;

use crate::ir::{Ir, Model, Quantity};

/// A 3×3 matrix of SI values, row i = axis i.
pub type Mat3 = [[f64; 3]; 3];

/// The `imu:` section.
#[derive(Debug, Clone, PartialEq)]
pub struct Imu {
    /// The body axes' names, in order (`[x, y, z]`).
    pub axes: [String; 3],
    /// The gyro triad.
    pub gyro: GyroTriad,
    /// The accelerometer triad, if the spec has one.
    pub accel: Option<AccelTriad>,
    /// The `imu` key.
    pub span: Range<usize>,
}

/// The fixed terms that couple a triad's axes (SI; zero where the spec says nothing).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AxisTerms {
    /// Fixed bias per axis (rad/s or m/s²).
    pub bias: [f64; 3],
    /// Fixed scale-factor error per axis (ratio).
    pub scale_factor: [f64; 3],
    /// Misalignment, rad: `[i][j]` tilts axis i toward axis j; zero diagonal.
    pub misalignment: Mat3,
    /// Cross-axis sensitivity (ratio), zero diagonal.
    pub cross_axis: Mat3,
    /// g-sensitivity, rad/s per m/s² (gyros only).
    pub g_sensitivity: Mat3,
    /// g²-sensitivity, rad/s per (m/s²)² (gyros only).
    pub g2_sensitivity: Mat3,
}

impl AxisTerms {
    /// The runtime's form: K = I + diag(s) + M + C.
    pub fn lower(&self) -> TriadTerms {
        TriadTerms {
            bias: self.bias,
            sensitivity: TriadTerms::sensitivity_from(
                self.scale_factor,
                &self.misalignment,
                &self.cross_axis,
            ),
            g: self.g_sensitivity,
            g2: self.g2_sensitivity,
        }
    }
}

/// The gyro triad: each axis's model and the coupling terms.
#[derive(Debug, Clone, PartialEq)]
pub struct GyroTriad {
    /// Each axis's model (`model:` with the axis's overrides).
    pub models: [Model; 3],
    /// The coupling terms.
    pub terms: AxisTerms,
}

/// The accelerometer triad.
#[derive(Debug, Clone, PartialEq)]
pub struct AccelTriad {
    /// ± measured specific force, m/s².
    pub range: Quantity,
    /// Nominal scale factor S0 (V or counts per m/s²); 1 when absent (output in m/s²).
    pub scale_factor: Quantity,
    /// Each axis's model: VRW in `noise.arw` (m/s/√s), bias instability in m/s², acceleration
    /// random walk in `noise.rrw` (m/s²/√s), turn-on bias in m/s².
    pub models: [Model; 3],
    /// The coupling terms (no g-sensitivity).
    pub terms: AxisTerms,
}

/// One channel of an IMU as a single-axis spec: its name in generated code (`gyro_x`) and the
/// spec with that axis's model in place of `model:` (scenes and `imu:` dropped).
#[derive(Debug, Clone)]
pub struct Channel {
    /// `gyro_x` … `accel_z`.
    pub ident: String,
    /// The axis as a single-gyro spec.
    pub ir: Ir,
}

impl Ir {
    /// The IMU's channels, gyros x, y, z then accelerometers x, y, z (as many as it has);
    /// empty for a single-gyro spec.
    pub fn imu_channels(&self) -> Vec<Channel> {
        let Some(imu) = self.imu.as_ref() else {
            return Vec::new();
        };
        let axis = |m: &Model, kind: &str, i: usize, ds: Option<(&Quantity, &Quantity)>| {
            let mut ir = Ir {
                scenes: Vec::new(),
                imu: None,
                model: m.clone(),
                gyro: format!("{} {kind} {}", self.gyro, imu.axes[i]),
                ..self.clone()
            };
            if let Some((range, sf)) = ds {
                ir.datasheet.range = range.clone();
                ir.datasheet.scale_factor = sf.clone();
            }
            Channel {
                ident: format!("{kind}_{}", imu.axes[i]),
                ir,
            }
        };
        let mut out: Vec<Channel> = (0..3)
            .map(|i| axis(&imu.gyro.models[i], "gyro", i, None))
            .collect();
        if let Some(a) = &imu.accel {
            out.extend(
                (0..3).map(|i| axis(&a.models[i], "accel", i, Some((&a.range, &a.scale_factor)))),
            );
        }
        out
    }

    /// The IMU in SI as the runtime's simulator and compensator take it; `None` for a
    /// single-gyro spec.
    pub fn imu_model(&self) -> Option<ImuModel> {
        let imu = self.imu.as_ref()?;
        let models: Vec<_> = self.imu_channels().iter().map(|c| c.ir.model()).collect();
        let triad = |first: usize| [0, 1, 2].map(|i| models[first + i].clone());
        let gyro = Triad {
            axes: triad(0),
            terms: imu.gyro.terms.lower(),
        };
        let accel = imu.accel.as_ref().map(|a| Triad {
            axes: triad(3),
            terms: a.terms.lower(),
        });
        Some(ImuModel {
            name: self.gyro.clone(),
            axes: imu.axes.clone(),
            gyro,
            accel,
        })
    }
}

/// Where an IMU scene's table stands: body-frame unit vectors (see
/// [`sagnac_runtime::imu::scene`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// Up, along the table axis.
    pub up: [f64; 3],
    /// North, ⟂ `up` (matters only with a latitude).
    pub north: [f64; 3],
    /// As written (`+z up`, `roll 10 deg, pitch 0 deg`), for summaries.
    pub text: String,
}

/// What an IMU scene adds to a single-axis scene: the attitude, Earth rate and the table axis
/// of each rate step. The scene's rate turns the table about `up`.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// The scene's attitude (`+z up` unless `attitude:` says otherwise, `z` the last axis).
    pub attitude: Pose,
    /// Latitude, rad, for the Earth rate; `None`: no Earth rate.
    pub latitude: Option<Quantity>,
    /// One pose per entry of the scene's `rate: {steps}` list when its steps name their axes
    /// (or the scene is a built-in profile); empty: every step at `attitude`.
    pub step_poses: Vec<Pose>,
    /// The built-in profile the scene expands (`twelve_position`), if any.
    pub profile: Option<String>,
    /// A flight's specific force per body axis (in the order of the axes), in place of
    /// gravity along `up`.
    pub specific_force: Option<Vec<ForceAxis>>,
}

/// One body axis of a flight's specific force: `mean + amplitude·sin(2π·frequency·t)`.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceAxis {
    /// m/s².
    pub mean: Quantity,
    /// m/s² (0 unless written).
    pub amplitude: Quantity,
    /// Hz (0 unless written).
    pub frequency: Quantity,
}

impl Ir {
    /// The named scene as an IMU scene; `None` if there is no such scene or the spec has no
    /// `imu:` section. Each rate step starts a segment of its own.
    pub fn imu_scene(&self, name: &str) -> Option<sagnac_runtime::imu::scene::ImuScene> {
        use sagnac_runtime::imu::scene::{ImuScene, STANDARD_GRAVITY, Segment};
        let s = self.scenes.iter().find(|s| s.name == name)?;
        let motion = s.motion.as_ref()?;
        let scene = crate::ir::lower::lower_scene(s);
        let seg = |start_s: f64, p: &Pose| Segment {
            start_s,
            up: p.up,
            north: p.north,
        };
        let segments = match &scene.rate {
            sagnac_runtime::model::RateProfile::Steps { start_s, .. } => start_s
                .iter()
                .enumerate()
                .map(|(i, &t)| match motion.step_poses.len() {
                    0 => seg(t, &motion.attitude),
                    n => seg(t, &motion.step_poses[i % n]),
                })
                .collect(),
            _ => vec![seg(0.0, &motion.attitude)],
        };
        Some(ImuScene {
            scene,
            segments,
            gravity_m_s2: STANDARD_GRAVITY,
            latitude_rad: motion.latitude.as_ref().map(|q| q.si),
            specific_force: motion.specific_force.as_ref().map(|f| {
                let axis = |a: &ForceAxis| sagnac_runtime::imu::scene::ForceAxis {
                    mean_m_s2: a.mean.si,
                    amplitude_m_s2: a.amplitude.si,
                    frequency_hz: a.frequency.si,
                };
                [axis(&f[0]), axis(&f[1]), axis(&f[2])]
            }),
        })
    }
}
