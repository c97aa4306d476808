//! A track that gives (issue 11 item 3, FMU parameter `track_model` = 1): under each wheel a
//! rail mass on a rail pad (spring and damper) over a sleeper mass on the ballast (spring and
//! damper), vertically and laterally, integrated implicitly with the wagon.
//!
//! # The model
//! Per wheel w (eight of them) four coordinates, displacements from the unloaded track in track
//! axes (the track's own weight is carried by the ballast's preload and is not in them):
//! ```text
//!   z_r, z_s   vertical displacement of the rail head and of the sleeper, m (up +)
//!   y_r, y_s   lateral displacement of the rail head and of the sleeper, m (left +)
//!
//!   m_r z_r'' + c_p (z_r' - z_s') + k_p (z_r - z_s)                 = F_z   (the wheel on the rail)
//!   m_s z_s'' - c_p (z_r' - z_s') - k_p (z_r - z_s) + c_b z_s' + k_b z_s = 0
//! ```
//! and the same laterally with F_y and the lateral masses, pads and ballast. F is minus the
//! contact force the rail exerts on the wheel ([`Wagon::wheel_forces`]); the contact sees the
//! rail head where these coordinates put it and moving at their rates
//! ([`Wagon::set_rail_motion`]). The track masses move with the wheel (a moving lumped track, as
//! in the P2-force models of Jenkins et al. and of Knothe & Grassie's review): sleeper passing
//! and the wave propagation in the rail are not modelled.
//!
//! # From the published per-seat values to one wheel (Rayleigh, beam on elastic foundation)
//! The parameter file ([`TrackParameters`], `resources/track/ballasted_uic60.txt`) gives what the
//! literature tabulates: the rail's bending stiffness and mass per metre, the pad, ballast and
//! subgrade of one rail seat, the sleeper spacing s and half-sleeper mass. The ballast and
//! subgrade are springs in series, `k_b = 1/(1/k_ballast + 1/k_subgrade)` with the damping of two
//! Kelvin-Voigt elements in series at low frequency, `c_b = k_b^2 (c_1/k_1^2 + c_2/k_2^2)`.
//! A rail seat then supports `k_seat = 1/(1/k_p + 1/k_b)`, a foundation modulus `u = k_seat / s`
//! under a beam of bending stiffness EI, whose deflection under a point load F is
//! ```text
//!   w(x) = F beta / (2 u) exp(-beta |x|) (cos beta x + sin beta x),   beta = (u / (4 EI))^(1/4)
//! ```
//! (Timoshenko / Hetenyi). Its point stiffness is `F / w(0) = 2 u / beta`, i.e. the wheel loads
//! `n_k = 2 / (beta s)` rail seats' worth of pad and ballast: the per-wheel springs and dampers are
//! `n_k` times the seat's, so the static deflection under P0 is exactly that of the pad and
//! ballast springs in series, `P0 / (2 u / beta)`. The masses move in that same shape: the
//! kinetic energy of `w(x)` equals that of a mass `m L_m` moving with `w(0)`, with
//! `L_m = integral (w/w(0))^2 dx = 3 / (2 beta)` (Rayleigh): the rail mass per wheel is
//! `m_rail L_m` (an effective length of rail) and the sleeper mass `(L_m / s)` half sleepers.
//! The lateral direction is the same with the rail's lateral bending stiffness and the lateral
//! pad and ballast.
//!
//! # The P2 mode
//! The wheel (half the wheelset, M_u = m_w / 2) and the rail head move together on the stiff
//! Hertz contact, the pad and the sleeper on the ballast: a two-mass estimate of the
//! wheelset-on-track frequency is the lower root of
//! ```text
//!   | k_p - w^2 (M_u + m_r)      -k_p            |
//!   | -k_p                  k_p + k_b - w^2 m_s  | = 0       ([`TrackSupport::p2_two_mass`])
//! ```
//!
//! # Integration
//! The eight wheels' 32 track coordinates join the wagon's 48 in one Newmark system of
//! [`N_SUPPORTED_DOF`] = 80 ([`SupportedWagon`]), so the stiff contact between wheel and rail
//! head stays inside the implicit step. [`WagonStepper`] holds either integrator; the rigid rail
//! keeps its 48-DOF stepper untouched, bit for bit and at the same cost.

use std::fmt;
use std::path::Path;

use crate::model::textfile::KeyValueLine;

use crate::model::newmark::{
    finite_difference_tangents, FailedIterate, IterationMatrices, Newmark, NewmarkError,
    NewmarkSettings, NewmarkStatistics, SecondOrderSystem, SwitchingDamping, SwitchingLaw, Vector,
    MAX_SWITCHING,
};
use crate::model::rail_heads::RailHeadStepper;
use crate::model::wagon::{
    DofMatrix, Dofs, RailMotion, RailMotions, Wagon, WagonError, WheelForces, N_DOF, N_WHEELSETS,
};

/// Track coordinates per wheel: z_r, z_s, y_r, y_s.
pub const TRACK_DOF_PER_WHEEL: usize = 4;
/// Track coordinates of the eight wheels.
pub const N_TRACK_DOF: usize = 2 * N_WHEELSETS * TRACK_DOF_PER_WHEEL;
/// The wagon's 48 coordinates and the track's 32.
pub const N_SUPPORTED_DOF: usize = N_DOF + N_TRACK_DOF;
/// A vector of the 80 coordinates of the wagon on a track that gives.
pub type SupportedDofs = Vector<N_SUPPORTED_DOF>;

/// Offset of wheel (`wheelset`, `side`)'s track coordinates in the 80-vector.
pub const fn track_dof(wheelset: usize, side: usize) -> usize {
    N_DOF + TRACK_DOF_PER_WHEEL * (2 * wheelset + side)
}

/// Published per-seat track values, as in the track file (SI; one rail on one half sleeper).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrackParameters {
    /// Young's modulus of the rail, Pa.
    pub rail_young_modulus: f64,
    /// Rail second moment of area for vertical bending, m^4.
    pub rail_vertical_second_moment: f64,
    /// Rail second moment of area for lateral bending, m^4.
    pub rail_lateral_second_moment: f64,
    /// Rail mass per metre, kg/m.
    pub rail_mass_per_length: f64,
    /// Rail pad vertical stiffness, N/m, and damping, N s/m.
    pub pad_vertical: Layer,
    /// Rail pad (fastening) lateral stiffness and damping.
    pub pad_lateral: Layer,
    /// Sleeper spacing, m.
    pub sleeper_spacing: f64,
    /// Mass of half a sleeper, kg.
    pub sleeper_half_mass: f64,
    /// Ballast under one rail seat, vertical.
    pub ballast_vertical: Layer,
    /// Subgrade under one rail seat, vertical (in series with the ballast).
    pub subgrade_vertical: Layer,
    /// Lateral support of the half sleeper in the ballast.
    pub ballast_lateral: Layer,
}

/// A spring and a damper in parallel (Kelvin-Voigt).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Layer {
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N s/m.
    pub damping: f64,
}

impl Layer {
    /// Two layers in series: `k = 1/(1/k1 + 1/k2)` and, to first order in the frequency,
    /// `c = k^2 (c1/k1^2 + c2/k2^2)` (the compliances add: 1/(k + i w c) ~ (1 - i w c/k)/k).
    pub fn series(self, other: Layer) -> Layer {
        let k = 1.0 / (1.0 / self.stiffness + 1.0 / other.stiffness);
        let c = k
            * k
            * (self.damping / (self.stiffness * self.stiffness)
                + other.damping / (other.stiffness * other.stiffness));
        Layer {
            stiffness: k,
            damping: c,
        }
    }

    /// `n` such layers in parallel.
    pub fn times(self, n: f64) -> Layer {
        Layer {
            stiffness: n * self.stiffness,
            damping: n * self.damping,
        }
    }
}

/// One direction (vertical or lateral) of the per-wheel lumped track.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LumpedSupport {
    /// Rail mass moving with the rail head under the wheel, kg (m_rail L_m).
    pub rail_mass: f64,
    /// Sleeper mass moving with it, kg ((L_m / s) half sleepers).
    pub sleeper_mass: f64,
    /// Pad spring and damper per wheel (n_k seats).
    pub pad: Layer,
    /// Ballast (and subgrade) spring and damper per wheel (n_k seats).
    pub ballast: Layer,
    /// Wavenumber of the static rail deflection, beta, 1/m.
    pub beta: f64,
    /// Rail seats carrying the wheel, n_k = 2 / (beta s).
    pub loaded_seats: f64,
    /// Kinetic-energy length of the deflection, L_m = 3 / (2 beta), m.
    pub mass_length: f64,
}

impl LumpedSupport {
    /// Lumps a beam of bending stiffness `ei` (N m^2) and mass `rail_mass_per_length` on seats of
    /// `pad` and `ballast` every `spacing` m, each with `half_sleeper` kg (module docs).
    pub fn from_seats(
        ei: f64,
        rail_mass_per_length: f64,
        pad: Layer,
        ballast: Layer,
        spacing: f64,
        half_sleeper: f64,
    ) -> LumpedSupport {
        let seat = pad.series(ballast);
        let modulus = seat.stiffness / spacing;
        let beta = (modulus / (4.0 * ei)).powf(0.25);
        let loaded_seats = 2.0 / (beta * spacing);
        let mass_length = 1.5 / beta;
        LumpedSupport {
            rail_mass: rail_mass_per_length * mass_length,
            sleeper_mass: half_sleeper * mass_length / spacing,
            pad: pad.times(loaded_seats),
            ballast: ballast.times(loaded_seats),
            beta,
            loaded_seats,
            mass_length,
        }
    }

    /// Static stiffness of the pad and ballast in series under the wheel, N/m (= 2 u / beta).
    pub fn stiffness(&self) -> f64 {
        self.pad.series(self.ballast).stiffness
    }

    /// Static rail and sleeper displacements under a force `f` (N) on the rail head, m:
    /// (f / k_b + f / k_p, f / k_b).
    pub fn static_deflection(&self, f: f64) -> (f64, f64) {
        let sleeper = f / self.ballast.stiffness;
        (sleeper + f / self.pad.stiffness, sleeper)
    }

    /// Residuals (N) of the rail and sleeper equations at positions (x_r, x_s), rates (v_r, v_s)
    /// and accelerations (a_r, a_s) under the force `f` of the wheel on the rail head.
    #[allow(clippy::too_many_arguments)]
    fn residual(
        &self,
        x_r: f64,
        x_s: f64,
        v_r: f64,
        v_s: f64,
        a_r: f64,
        a_s: f64,
        f: f64,
    ) -> (f64, f64) {
        let pad = self.pad.stiffness * (x_r - x_s) + self.pad.damping * (v_r - v_s);
        let ballast = self.ballast.stiffness * x_s + self.ballast.damping * v_s;
        (
            self.rail_mass * a_r + pad - f,
            self.sleeper_mass * a_s - pad + ballast,
        )
    }
}

/// The per-wheel lumped track in both directions, derived from a [`TrackParameters`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackSupport {
    /// The published values it was derived from.
    pub parameters: TrackParameters,
    /// Vertical direction.
    pub vertical: LumpedSupport,
    /// Lateral direction.
    pub lateral: LumpedSupport,
}

impl TrackSupport {
    /// Derives the lumped track (module docs) from checked published values.
    pub fn new(p: &TrackParameters) -> Result<TrackSupport, TrackFileError> {
        p.validate()?;
        let e = p.rail_young_modulus;
        Ok(TrackSupport {
            parameters: *p,
            vertical: LumpedSupport::from_seats(
                e * p.rail_vertical_second_moment,
                p.rail_mass_per_length,
                p.pad_vertical,
                p.ballast_vertical.series(p.subgrade_vertical),
                p.sleeper_spacing,
                p.sleeper_half_mass,
            ),
            lateral: LumpedSupport::from_seats(
                e * p.rail_lateral_second_moment,
                p.rail_mass_per_length,
                p.pad_lateral,
                p.ballast_lateral,
                p.sleeper_spacing,
                p.sleeper_half_mass,
            ),
        })
    }

    /// Reads a track file (`key = value  # comment`, every key of [`TrackParameters`] once).
    pub fn from_file(path: &Path) -> Result<TrackSupport, TrackFileError> {
        let file = path.display().to_string();
        // Bounded reading (regular files only, at most 64 MiB, UTF-8 with an optional BOM).
        let text = crate::model::textfile::read_text(path).map_err(|e| TrackFileError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        // A refused value names the file too (found by tests/proptest_parsers.rs).
        TrackSupport::new(&TrackParameters::parse(&text, &file)?).map_err(|e| match e {
            e @ (TrackFileError::Value { .. } | TrackFileError::OutOfRange { .. }) => {
                TrackFileError::InFile {
                    file,
                    error: Box::new(e),
                }
            }
            other => other,
        })
    }

    /// The two-mass estimate of the wheelset-on-track (P2) frequency for an unsprung mass
    /// `unsprung` (kg per wheel) riding rigidly on the rail head, Hz (module docs).
    pub fn p2_two_mass(&self, unsprung: f64) -> f64 {
        let s = &self.vertical;
        let (kp, kb) = (s.pad.stiffness, s.ballast.stiffness);
        let (m1, m2) = (unsprung + s.rail_mass, s.sleeper_mass);
        // m1 m2 w^4 - (m1 (kp + kb) + m2 kp) w^2 + kp kb = 0, the lower root.
        let b = m1 * (kp + kb) + m2 * kp;
        let disc = (b * b - 4.0 * m1 * m2 * kp * kb).sqrt();
        let w2 = 2.0 * kp * kb / (b + disc);
        w2.sqrt() / (2.0 * std::f64::consts::PI)
    }

    /// Static rail-head motions under the wheel forces (the rail's on the wheels, N).
    pub fn static_motions(&self, forces: &WheelForces) -> RailMotions {
        let mut m = [[RailMotion::default(); 2]; N_WHEELSETS];
        for (mi, fi) in m.iter_mut().zip(forces) {
            for (ms, f) in mi.iter_mut().zip(fi) {
                ms.z = self.vertical.static_deflection(-f.force.z).0;
                ms.y = self.lateral.static_deflection(-f.force.y).0;
            }
        }
        m
    }
}

/// Why a track file was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum TrackFileError {
    /// The file could not be read.
    Io {
        /// File name.
        file: String,
        /// The system's message.
        message: String,
    },
    /// A line is not `key = number`.
    Syntax {
        /// File name.
        file: String,
        /// 1-based line.
        line: usize,
        /// The line.
        text: String,
    },
    /// A key that is not a track parameter.
    UnknownKey {
        /// File name.
        file: String,
        /// 1-based line.
        line: usize,
        /// The key.
        key: String,
    },
    /// A key given twice.
    DuplicateKey {
        /// File name.
        file: String,
        /// 1-based line.
        line: usize,
        /// The key.
        key: String,
    },
    /// A key missing.
    MissingKey {
        /// File name.
        file: String,
        /// The key.
        key: &'static str,
    },
    /// A value that is not positive and finite.
    Value {
        /// The key.
        key: &'static str,
        /// The value.
        value: f64,
    },
    /// A value beyond the physical range of its key ([`physical_range`]).
    OutOfRange {
        /// The key.
        key: &'static str,
        /// The value.
        value: f64,
        /// Smallest accepted value.
        min: f64,
        /// Largest accepted value.
        max: f64,
        /// SI unit of the key.
        unit: &'static str,
    },
    /// An error of the values read from a file ([`TrackFileError::Value`],
    /// [`TrackFileError::OutOfRange`]), naming the file.
    InFile {
        /// File name.
        file: String,
        /// The error.
        error: Box<TrackFileError>,
    },
}

impl fmt::Display for TrackFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrackFileError::Io { file, message } => write!(f, "{file}: {message}"),
            TrackFileError::Syntax { file, line, text } => {
                write!(f, "{file}:{line}: expected `key = number`, found `{text}`")
            }
            TrackFileError::UnknownKey { file, line, key } => {
                write!(f, "{file}:{line}: unknown track parameter `{key}`")
            }
            TrackFileError::DuplicateKey { file, line, key } => {
                write!(f, "{file}:{line}: track parameter `{key}` given twice")
            }
            TrackFileError::MissingKey { file, key } => {
                write!(f, "{file}: track parameter `{key}` missing")
            }
            TrackFileError::Value { key, value } => {
                write!(
                    f,
                    "track parameter `{key}` = {value:?} must be positive and finite"
                )
            }
            TrackFileError::OutOfRange {
                key,
                value,
                min,
                max,
                unit,
            } => write!(
                f,
                "track parameter `{key}` = {value:?} {unit} is outside its physical range \
                 {min:e}..{max:e} {unit}"
            ),
            TrackFileError::InFile { file, error } => write!(f, "{file}: {error}"),
        }
    }
}

impl std::error::Error for TrackFileError {}

type Slot = fn(&mut TrackParameters) -> &mut f64;

/// Every key of the track file with its field.
const KEYS: [(&str, Slot); 16] = [
    ("rail.young_modulus", |p| &mut p.rail_young_modulus),
    ("rail.vertical_second_moment", |p| {
        &mut p.rail_vertical_second_moment
    }),
    ("rail.lateral_second_moment", |p| {
        &mut p.rail_lateral_second_moment
    }),
    ("rail.mass_per_length", |p| &mut p.rail_mass_per_length),
    ("pad.vertical_stiffness", |p| &mut p.pad_vertical.stiffness),
    ("pad.vertical_damping", |p| &mut p.pad_vertical.damping),
    ("pad.lateral_stiffness", |p| &mut p.pad_lateral.stiffness),
    ("pad.lateral_damping", |p| &mut p.pad_lateral.damping),
    ("sleeper.spacing", |p| &mut p.sleeper_spacing),
    ("sleeper.half_mass", |p| &mut p.sleeper_half_mass),
    ("ballast.vertical_stiffness", |p| {
        &mut p.ballast_vertical.stiffness
    }),
    ("ballast.vertical_damping", |p| {
        &mut p.ballast_vertical.damping
    }),
    ("subgrade.vertical_stiffness", |p| {
        &mut p.subgrade_vertical.stiffness
    }),
    ("subgrade.vertical_damping", |p| {
        &mut p.subgrade_vertical.damping
    }),
    ("ballast.lateral_stiffness", |p| {
        &mut p.ballast_lateral.stiffness
    }),
    ("ballast.lateral_damping", |p| {
        &mut p.ballast_lateral.damping
    }),
];

impl TrackParameters {
    /// Parses the text of a track file; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<TrackParameters, TrackFileError> {
        let mut p = TrackParameters::default();
        let mut seen = [false; KEYS.len()];
        for entry in crate::model::textfile::key_value_lines(text) {
            let syntax = |line: usize, text: &str| TrackFileError::Syntax {
                file: file.to_string(),
                line,
                text: text.to_string(),
            };
            let KeyValueLine {
                line,
                key,
                value,
                text,
            } = entry.map_err(|e| syntax(e.line, e.text))?;
            let value: f64 = value.parse().map_err(|_| syntax(line, text))?;
            let Some(slot) = KEYS.iter().position(|(k, _)| *k == key) else {
                return Err(TrackFileError::UnknownKey {
                    file: file.to_string(),
                    line,
                    key: key.to_string(),
                });
            };
            if seen[slot] {
                return Err(TrackFileError::DuplicateKey {
                    file: file.to_string(),
                    line,
                    key: key.to_string(),
                });
            }
            seen[slot] = true;
            *(KEYS[slot].1)(&mut p) = value;
        }
        if let Some(missing) = seen.iter().position(|s| !s) {
            return Err(TrackFileError::MissingKey {
                file: file.to_string(),
                key: KEYS[missing].0,
            });
        }
        Ok(p)
    }

    /// Every value positive and finite (dampings may be 0), naming the first that is not.
    pub fn validate(&self) -> Result<(), TrackFileError> {
        let mut p = *self;
        for (key, slot) in KEYS {
            let value = *slot(&mut p);
            let damping = key.ends_with("_damping");
            let ok = value.is_finite() && if damping { value >= 0.0 } else { value > 0.0 };
            if !ok {
                return Err(TrackFileError::Value { key, value });
            }
            let (min, max, unit) = physical_range(key);
            if !(min..=max).contains(&value) {
                return Err(TrackFileError::OutOfRange {
                    key,
                    value,
                    min,
                    max,
                    unit,
                });
            }
        }
        Ok(())
    }
}

/// The values a track key may take (min, max, SI unit): wide bands around the published ones
/// (Zhai et al. 2004, the shipped file), so that a typo by orders of magnitude or an
/// overflowing product (a second moment of 1e300 m^4 made EI infinite: found by
/// tests/proptest_parsers.rs) is refused at load. Steel rails: E 2.06e11 Pa, I 5e-6 to 3.2e-5
/// m^4, 30 to 75 kg/m; pads and ballast 1e6 to 1e9 N/m; sleepers 0.5 to 0.75 m apart.
pub fn physical_range(key: &str) -> (f64, f64, &'static str) {
    match key {
        "rail.young_modulus" => (1e10, 1e12, "Pa"),
        "rail.vertical_second_moment" | "rail.lateral_second_moment" => (1e-7, 1e-3, "m^4"),
        "rail.mass_per_length" => (5.0, 300.0, "kg/m"),
        "sleeper.spacing" => (0.2, 2.0, "m"),
        "sleeper.half_mass" => (5.0, 2000.0, "kg"),
        k if k.ends_with("_damping") => (0.0, 1e8, "N s/m"),
        _ => (1e4, 1e11, "N/m"),
    }
}

/// The rail-head motions that the 80-vectors `q`, `v` describe.
pub fn rail_motions(q: &SupportedDofs, v: &SupportedDofs) -> RailMotions {
    let mut m = [[RailMotion::default(); 2]; N_WHEELSETS];
    for (i, mi) in m.iter_mut().enumerate() {
        for (s, ms) in mi.iter_mut().enumerate() {
            let d = track_dof(i, s);
            *ms = RailMotion {
                z: q[d],
                y: q[d + 2],
                vz: v[d],
                vy: v[d + 2],
            };
        }
    }
    m
}

/// The wagon on a track that gives: the 80-DOF system the Newmark integrator solves when
/// `track_model` = 1. Borrows the wagon for the duration of a step.
pub struct SupportedWagon<'a> {
    /// The 48-DOF wagon, whose rail heads this system moves.
    pub wagon: &'a mut Wagon,
    /// The lumped track under each wheel.
    pub support: &'a TrackSupport,
}

fn head(x: &SupportedDofs) -> Dofs {
    x.fixed_rows::<N_DOF>(0).into_owned()
}

impl SecondOrderSystem<N_SUPPORTED_DOF> for SupportedWagon<'_> {
    fn residual(
        &mut self,
        t: f64,
        q: &SupportedDofs,
        v: &SupportedDofs,
        a: &SupportedDofs,
        r: &mut SupportedDofs,
    ) {
        self.wagon.set_rail_motion(Some(rail_motions(q, v)));
        let mut rw = Dofs::zeros();
        self.wagon
            .residual(t, &head(q), &head(v), &head(a), &mut rw);
        r.fixed_rows_mut::<N_DOF>(0).copy_from(&rw);
        let forces = self.wagon.wheel_forces();
        for (i, wheelset) in forces.iter().enumerate() {
            for (s, f) in wheelset.iter().enumerate() {
                let d = track_dof(i, s);
                // The wheel pushes its rail head with minus the rail's force on it.
                let (rz, sz) = self.support.vertical.residual(
                    q[d],
                    q[d + 1],
                    v[d],
                    v[d + 1],
                    a[d],
                    a[d + 1],
                    -f.force.z,
                );
                let (ry, sy) = self.support.lateral.residual(
                    q[d + 2],
                    q[d + 3],
                    v[d + 2],
                    v[d + 3],
                    a[d + 2],
                    a[d + 3],
                    -f.force.y,
                );
                r[d] = rz;
                r[d + 1] = sz;
                r[d + 2] = ry;
                r[d + 3] = sy;
            }
        }
    }

    fn iteration_matrices(
        &mut self,
        t: f64,
        q: &SupportedDofs,
        v: &SupportedDofs,
        a: &SupportedDofs,
        out: &mut IterationMatrices<N_SUPPORTED_DOF>,
    ) {
        // The mass matrix is exact (the wagon's, and the lumped track masses on the diagonal);
        // damping and stiffness by forward differences as for the wagon alone.
        let mut m = DofMatrix::zeros();
        self.wagon.mass_matrix(&head(q), &mut m);
        out.mass.fill(0.0);
        out.mass.fixed_view_mut::<N_DOF, N_DOF>(0, 0).copy_from(&m);
        for i in 0..N_WHEELSETS {
            for s in 0..2 {
                let d = track_dof(i, s);
                out.mass[(d, d)] = self.support.vertical.rail_mass;
                out.mass[(d + 1, d + 1)] = self.support.vertical.sleeper_mass;
                out.mass[(d + 2, d + 2)] = self.support.lateral.rail_mass;
                out.mass[(d + 3, d + 3)] = self.support.lateral.sleeper_mass;
            }
        }
        let mut r0 = SupportedDofs::zeros();
        self.residual(t, q, v, a, &mut r0);
        finite_difference_tangents(self, t, q, v, a, &r0, 1e-2, out);
        // Leave the wagon's scratch describing (t, q, v, a).
        self.residual(t, q, v, a, &mut r0);
    }

    fn force_law_branch(&self) -> u64 {
        self.wagon.force_law_branch()
    }

    fn load_scale(&self) -> f64 {
        self.wagon.load_scale()
    }

    /// The wagon's switching elements; their rates do not involve the track's coordinates.
    fn switching_damping(
        &mut self,
        t: f64,
        q: &SupportedDofs,
        v: &SupportedDofs,
        a: &SupportedDofs,
        out: &mut SwitchingDamping<N_SUPPORTED_DOF>,
    ) {
        let mut own = SwitchingDamping::<N_DOF>::default();
        self.wagon.set_rail_motion(Some(rail_motions(q, v)));
        self.wagon
            .switching_damping(t, &head(q), &head(v), &head(a), &mut own);
        own.embed_into(out);
        // Leave the whole scratch describing (t, q, v, a).
        let mut r = SupportedDofs::zeros();
        self.residual(t, q, v, a, &mut r);
    }

    fn switching_laws(&self, laws: &mut [SwitchingLaw; MAX_SWITCHING]) {
        self.wagon.switching_laws(laws);
    }
}

/// The static equilibrium of the wagon on the lumped track at t = 0: the wagon's own
/// equilibrium ([`Wagon::static_equilibrium`]) with its rail heads placed where the static
/// wheel forces push them, repeated until the rail heads move by less than 1e-12 m (the loads
/// hardly depend on a uniform rail drop: two or three rounds). Returns the 80-vectors (q, v).
pub fn static_equilibrium(
    wagon: &mut Wagon,
    support: &TrackSupport,
) -> Result<(SupportedDofs, SupportedDofs), WagonError> {
    // The track coordinates of wheel (i, s) under the force f = (f_y, f_z) of the wheel on it.
    let place = |forces: &WheelForces| {
        let mut u = [[[0.0; TRACK_DOF_PER_WHEEL]; 2]; N_WHEELSETS];
        for (ui, fi) in u.iter_mut().zip(forces) {
            for (us, f) in ui.iter_mut().zip(fi) {
                let (rail_z, sleeper_z) = support.vertical.static_deflection(-f.force.z);
                let (rail_y, sleeper_y) = support.lateral.static_deflection(-f.force.y);
                *us = [rail_z, sleeper_z, rail_y, sleeper_y];
            }
        }
        u
    };
    let motions_of = |u: &[[[f64; TRACK_DOF_PER_WHEEL]; 2]; N_WHEELSETS]| {
        let mut m = [[RailMotion::default(); 2]; N_WHEELSETS];
        for (mi, ui) in m.iter_mut().zip(u) {
            for (ms, us) in mi.iter_mut().zip(ui) {
                ms.z = us[0];
                ms.y = us[2];
            }
        }
        m
    };
    let mut u = [[[0.0; TRACK_DOF_PER_WHEEL]; 2]; N_WHEELSETS];
    let mut result = None;
    for _ in 0..10 {
        wagon.set_rail_motion(Some(motions_of(&u)));
        let (q, v, _) = wagon.static_equilibrium()?;
        let next = place(wagon.wheel_forces());
        let change = next
            .iter()
            .flatten()
            .zip(u.iter().flatten())
            .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
            .fold(0.0f64, f64::max);
        result = Some((q, v, u));
        u = next;
        if change < 1e-12 {
            break;
        }
    }
    let (q, v, u) = result.expect("at least one round");
    let mut q80 = SupportedDofs::zeros();
    let mut v80 = SupportedDofs::zeros();
    q80.fixed_rows_mut::<N_DOF>(0).copy_from(&q);
    v80.fixed_rows_mut::<N_DOF>(0).copy_from(&v);
    for (i, ui) in u.iter().enumerate() {
        for (s, us) in ui.iter().enumerate() {
            let d = track_dof(i, s);
            for (k, x) in us.iter().enumerate() {
                q80[d + k] = *x;
            }
        }
    }
    wagon.set_rail_motion(Some(motions_of(&u)));
    Ok((q80, v80))
}

/// The 80-DOF integrator of the wagon on a track that gives, with the wagon's part of its
/// state kept as 48-vectors for the outputs.
#[derive(Clone, Debug)]
pub struct SupportedStepper {
    /// Boxed: its 80 x 80 matrices (51 kB each) stay off the stack.
    newmark: Box<Newmark<N_SUPPORTED_DOF>>,
    support: TrackSupport,
    q: Dofs,
    v: Dofs,
    a: Dofs,
}

impl SupportedStepper {
    fn refresh(&mut self) {
        self.q = head(self.newmark.q());
        self.v = head(self.newmark.v());
        self.a = head(self.newmark.a());
    }

    /// The 80-DOF Newmark stepper.
    pub fn newmark(&self) -> &Newmark<N_SUPPORTED_DOF> {
        &self.newmark
    }
}

/// The integrator of the simulation: the paper's 48-DOF wagon on its rigid rail, or the
/// 80-DOF wagon on a track that gives.
// The rigid variant keeps its 48-DOF stepper inline, exactly as the simulation held it before
// the track option (the paper's default path is untouched); the 80-DOF one is boxed.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub enum WagonStepper {
    /// Rigid rail (or the massless lateral rail spring of `rail_lateral_stiffness`).
    Rigid(Newmark<N_DOF>),
    /// Per-wheel rail and sleeper masses (`track_model` = 1).
    Supported(SupportedStepper),
    /// The flexible rail's head deflections as unknowns (`newton_mode` 7, rail_heads.rs).
    RailHeads(RailHeadStepper),
}

impl WagonStepper {
    /// Starts the wagon on the lumped track from its static equilibrium.
    pub fn supported(
        settings: NewmarkSettings,
        wagon: &mut Wagon,
        support: TrackSupport,
    ) -> Result<WagonStepper, StartError> {
        let (q, v) = static_equilibrium(wagon, &support).map_err(StartError::Equilibrium)?;
        let mut system = SupportedWagon {
            wagon,
            support: &support,
        };
        let newmark = Box::new(
            Newmark::new(settings, &mut system, 0.0, &q, &v).map_err(StartError::Integrator)?,
        );
        let mut s = SupportedStepper {
            newmark,
            support,
            q: Dofs::zeros(),
            v: Dofs::zeros(),
            a: Dofs::zeros(),
        };
        s.refresh();
        Ok(WagonStepper::Supported(s))
    }

    /// Time of the last accepted step, s.
    pub fn time(&self) -> f64 {
        match self {
            WagonStepper::Rigid(n) => n.time(),
            WagonStepper::Supported(s) => s.newmark.time(),
            WagonStepper::RailHeads(s) => s.newmark().time(),
        }
    }
    /// The wagon's 48 coordinates.
    pub fn q(&self) -> &Dofs {
        match self {
            WagonStepper::Rigid(n) => n.q(),
            WagonStepper::Supported(s) => &s.q,
            WagonStepper::RailHeads(s) => s.q(),
        }
    }
    /// The wagon's 48 velocities.
    pub fn v(&self) -> &Dofs {
        match self {
            WagonStepper::Rigid(n) => n.v(),
            WagonStepper::Supported(s) => &s.v,
            WagonStepper::RailHeads(s) => s.v(),
        }
    }
    /// The wagon's 48 accelerations.
    pub fn a(&self) -> &Dofs {
        match self {
            WagonStepper::Rigid(n) => n.a(),
            WagonStepper::Supported(s) => &s.a,
            WagonStepper::RailHeads(s) => s.a(),
        }
    }
    /// The integrator settings.
    pub fn settings(&self) -> &NewmarkSettings {
        match self {
            WagonStepper::Rigid(n) => n.settings(),
            WagonStepper::Supported(s) => s.newmark.settings(),
            WagonStepper::RailHeads(s) => s.newmark().settings(),
        }
    }
    /// Counters of steps, iterations and factorisations.
    pub fn statistics(&self) -> &NewmarkStatistics {
        match self {
            WagonStepper::Rigid(n) => n.statistics(),
            WagonStepper::Supported(s) => s.newmark.statistics(),
            WagonStepper::RailHeads(s) => s.newmark().statistics(),
        }
    }
    /// Sets the counters to zero.
    pub fn reset_statistics(&mut self) {
        match self {
            WagonStepper::Rigid(n) => n.reset_statistics(),
            WagonStepper::Supported(s) => s.newmark.reset_statistics(),
            WagonStepper::RailHeads(s) => s.reset_statistics(),
        }
    }
    /// The wagon's part of the last iterate of the last step that failed to converge (`time`
    /// NaN: none yet), for the discontinuity diagnosis of the 48-DOF wagon.
    pub fn failed_iterate(&self) -> FailedIterate<N_DOF> {
        match self {
            WagonStepper::Rigid(n) => *n.failed_iterate(),
            WagonStepper::Supported(s) => head_of_failed(s.newmark.failed_iterate()),
            WagonStepper::RailHeads(s) => head_of_failed(s.newmark().failed_iterate()),
        }
    }
    /// The lumped track, if the rails give.
    pub fn track_support(&self) -> Option<&TrackSupport> {
        match self {
            WagonStepper::Rigid(_) | WagonStepper::RailHeads(_) => None,
            WagonStepper::Supported(s) => Some(&s.support),
        }
    }
    /// The rail head under wheel (`wheelset`, `side`), zero on the rigid rail.
    pub fn rail_motion(&self, wheelset: usize, side: usize) -> RailMotion {
        match self {
            WagonStepper::Rigid(_) | WagonStepper::RailHeads(_) => RailMotion::default(),
            WagonStepper::Supported(s) => {
                rail_motions(s.newmark.q(), s.newmark.v())[wheelset][side]
            }
        }
    }
    /// Vertical displacement of the sleeper under wheel (`wheelset`, `side`), m (0 when rigid).
    pub fn sleeper_z(&self, wheelset: usize, side: usize) -> f64 {
        match self {
            WagonStepper::Rigid(_) | WagonStepper::RailHeads(_) => 0.0,
            WagonStepper::Supported(s) => s.newmark.q()[track_dof(wheelset, side) + 1],
        }
    }
    /// Steps to `target` as [`Newmark::step_with_halving`].
    pub fn step_with_halving(
        &mut self,
        wagon: &mut Wagon,
        target: f64,
        depth: u32,
    ) -> Result<(), NewmarkError> {
        match self {
            WagonStepper::Rigid(n) => n.step_with_halving(wagon, target, depth),
            WagonStepper::Supported(s) => {
                let SupportedStepper {
                    newmark, support, ..
                } = s;
                let mut system = SupportedWagon { wagon, support };
                let result = newmark.step_with_halving(&mut system, target, depth);
                s.refresh();
                result
            }
            WagonStepper::RailHeads(s) => s.step_with_halving(wagon, target, depth),
        }
    }
    /// Replaces the wagon's 48 velocities at the present time by `v` (the track's are kept)
    /// and solves for the consistent accelerations ([`Newmark::set_state`]); on error the
    /// state is unchanged.
    pub fn set_velocities(&mut self, wagon: &mut Wagon, v: &Dofs) -> Result<(), NewmarkError> {
        match self {
            WagonStepper::Rigid(n) => {
                let (t, q) = (n.time(), *n.q());
                n.set_state(wagon, t, &q, v)
            }
            WagonStepper::Supported(s) => {
                let SupportedStepper {
                    newmark, support, ..
                } = s;
                let (t, q) = (newmark.time(), *newmark.q());
                let mut full = *newmark.v();
                for k in 0..N_DOF {
                    full[k] = v[k];
                }
                let mut system = SupportedWagon { wagon, support };
                let result = newmark.set_state(&mut system, t, &q, &full);
                s.refresh();
                result
            }
            WagonStepper::RailHeads(s) => s.set_velocities(wagon, v),
        }
    }
    /// Appends the integrator's whole state ([`Newmark::write_state`]).
    pub fn write_state(&self, out: &mut Vec<u8>) {
        match self {
            WagonStepper::Rigid(n) => n.write_state(out),
            WagonStepper::Supported(s) => s.newmark.write_state(out),
            WagonStepper::RailHeads(s) => s.newmark().write_state(out),
        }
    }
    /// Restores a state written by [`Self::write_state`] of the same kind of stepper.
    pub fn read_state(&mut self, data: &[u8]) -> Result<(), NewmarkError> {
        match self {
            WagonStepper::Rigid(n) => n.read_state(data),
            WagonStepper::Supported(s) => {
                s.newmark.read_state(data)?;
                s.refresh();
                Ok(())
            }
            WagonStepper::RailHeads(s) => s.read_state(data),
        }
    }

    /// Puts the wagon's rail heads where the accepted state has them (the rail heads as
    /// unknowns; the other steppers' wagons need nothing), before an evaluation outside a step.
    pub fn place_rails(&self, wagon: &mut Wagon) {
        if let WagonStepper::RailHeads(s) = self {
            s.place_rails(wagon);
        }
    }
}

/// The wagon's part of an extended system's failed iterate.
fn head_of_failed<const M: usize>(f: &FailedIterate<M>) -> FailedIterate<N_DOF> {
    let part = |x: &Vector<M>| x.fixed_rows::<N_DOF>(0).into_owned();
    FailedIterate {
        time: f.time,
        step: f.step,
        q: part(&f.q),
        v: part(&f.v),
        a: part(&f.a),
        da: part(&f.da),
    }
}

/// Why the supported run could not start.
#[derive(Clone, Debug, PartialEq)]
pub enum StartError {
    /// The static equilibrium on the lumped track was not found.
    Equilibrium(WagonError),
    /// The integrator refused its start.
    Integrator(NewmarkError),
}

impl fmt::Display for StartError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StartError::Equilibrium(e) => write!(f, "static equilibrium on the track: {e}"),
            StartError::Integrator(e) => write!(f, "initial acceleration: {e}"),
        }
    }
}

impl std::error::Error for StartError {}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::{ContactGeometry, WheelRailContact};
    use crate::model::creep::CreepSolver;
    use crate::model::profile::{RailProfile, WheelProfile};
    use crate::model::track::{RailIrregularity, Track, TrackSpec};
    use crate::model::vehicle::VehicleParameters;
    use crate::model::wagon::RunParameters;
    use nalgebra::DMatrix;
    use std::sync::Arc;

    /// The shipped wagon on S1002 / UIC60 over `grade` at `speed`, mu = 0.3.
    fn wagon_on(grade: u8, irregularity: RailIrregularity, speed: f64) -> Wagon {
        let geometry = ContactGeometry::default();
        let contact =
            WheelRailContact::new(&WheelProfile::s1002(), &RailProfile::uic60(), &geometry)
                .expect("contact tables");
        let track = Track::new(&TrackSpec::synthetic(grade, irregularity, 1)).expect("track");
        let run = RunParameters {
            speed,
            friction_coefficient: 0.3,
            shear_modulus: geometry.young_modulus / (2.0 * (1.0 + geometry.poisson_ratio)),
            poisson_ratio: geometry.poisson_ratio,
        };
        Wagon::new(
            &VehicleParameters::default_passenger_wagon(),
            &run,
            Arc::new(track),
            Arc::new(contact),
            CreepSolver::default(),
        )
        .expect("wagon")
    }

    fn shipped() -> TrackSupport {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("resources/track/ballasted_uic60.txt");
        TrackSupport::from_file(&path).expect("shipped track file")
    }

    #[test]
    fn lumped_track_from_the_published_seat_values() {
        let t = shipped();
        // By hand from the file (Zhai et al. 2004): ballast and subgrade in series, then the
        // seat, the foundation modulus over 0.6 m and the Winkler wavenumber.
        let kb = 1.0 / (1.0 / 1.3775e8 + 1.0 / 7.75e7);
        let seat = 1.0 / (1.0 / 6.5e7 + 1.0 / kb);
        let u = seat / 0.6;
        let beta: f64 = (u / (4.0 * 2.059e11 * 3.217e-5_f64)).powf(0.25);
        let v = &t.vertical;
        assert!((v.beta / beta - 1.0).abs() < 1e-12, "{} vs {beta}", v.beta);
        // The point stiffness of a beam on an elastic foundation is 2 u / beta (Hetenyi).
        assert!((v.stiffness() / (2.0 * u / beta) - 1.0).abs() < 1e-12);
        assert!((v.rail_mass / (60.64 * 1.5 / beta) - 1.0).abs() < 1e-12);
        assert!((v.sleeper_mass / (125.5 * 1.5 / beta / 0.6) - 1.0).abs() < 1e-12);
        // Two Kelvin-Voigt elements in series: the low-frequency damping of their compliance.
        let layer = Layer {
            stiffness: 2.0,
            damping: 3.0,
        }
        .series(Layer {
            stiffness: 2.0,
            damping: 3.0,
        });
        assert!((layer.stiffness - 1.0).abs() < 1e-15 && (layer.damping - 1.5).abs() < 1e-15);
        println!(
            "vertical: beta {:.4} 1/m, {:.3} seats, L_m {:.3} m, m_r {:.1} kg, m_s {:.1} kg, \
             k_p {:.4e}, c_p {:.4e}, k_b {:.4e}, c_b {:.4e}, k {:.4e} N/m",
            v.beta,
            v.loaded_seats,
            v.mass_length,
            v.rail_mass,
            v.sleeper_mass,
            v.pad.stiffness,
            v.pad.damping,
            v.ballast.stiffness,
            v.ballast.damping,
            v.stiffness()
        );
        let l = &t.lateral;
        println!(
            "lateral: beta {:.4} 1/m, {:.3} seats, L_m {:.3} m, m_r {:.1} kg, m_s {:.1} kg, \
             k_p {:.4e}, c_p {:.4e}, k_b {:.4e}, c_b {:.4e}, k {:.4e} N/m",
            l.beta,
            l.loaded_seats,
            l.mass_length,
            l.rail_mass,
            l.sleeper_mass,
            l.pad.stiffness,
            l.pad.damping,
            l.ballast.stiffness,
            l.ballast.damping,
            l.stiffness()
        );
    }

    #[test]
    fn track_file_errors_name_the_key() {
        let text = std::fs::read_to_string(
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("resources/track/ballasted_uic60.txt"),
        )
        .unwrap();
        let missing = text.replace("sleeper.spacing = 0.6", "");
        assert!(matches!(
            TrackParameters::parse(&missing, "t"),
            Err(TrackFileError::MissingKey {
                key: "sleeper.spacing",
                ..
            })
        ));
        let negative = text.replace("sleeper.spacing = 0.6", "sleeper.spacing = -0.6");
        let p = TrackParameters::parse(&negative, "t").unwrap();
        assert!(matches!(
            TrackSupport::new(&p),
            Err(TrackFileError::Value {
                key: "sleeper.spacing",
                ..
            })
        ));
        let unknown = format!("{text}\nsleeper.colour = 3\n");
        assert!(matches!(
            TrackParameters::parse(&unknown, "t"),
            Err(TrackFileError::UnknownKey { line, .. }) if line == text.lines().count() + 2
        ));
    }

    /// The wagon at rest on ideal track on the lumped track.
    fn at_rest() -> (Wagon, TrackSupport, SupportedDofs, SupportedDofs) {
        let support = shipped();
        let mut w = wagon_on(0, RailIrregularity::Similar, 40.0);
        let (q, v) = static_equilibrium(&mut w, &support).expect("equilibrium");
        (w, support, q, v)
    }

    #[test]
    fn static_deflection_is_the_pad_and_ballast_in_series() {
        let (mut w, support, q, v) = at_rest();
        let p0 = w.static_wheel_load();
        let mut r = SupportedDofs::zeros();
        SupportedWagon {
            wagon: &mut w,
            support: &support,
        }
        .residual(0.0, &q, &v, &SupportedDofs::zeros(), &mut r);
        let k = support.vertical.stiffness();
        for i in 0..N_WHEELSETS {
            for s in 0..2 {
                let d = track_dof(i, s);
                let p = w.wheel_forces()[i][s].force.z;
                // The rail head sinks by P / k with k = 1/(1/k_p + 1/k_b), the sleeper by P / k_b.
                assert!((q[d] + p / k).abs() < 1e-12, "rail {} vs {}", q[d], -p / k);
                assert!((q[d + 1] + p / support.vertical.ballast.stiffness).abs() < 1e-12);
                // The wheel loads are P0 (the rail drop is uniform), so the drop is P0 / k.
                assert!((q[d] + p0 / k).abs() < 1e-3 * p0 / k);
                // The track equations hold at rest.
                for j in 0..TRACK_DOF_PER_WHEEL {
                    assert!(
                        r[d + j].abs() < 1e-3,
                        "track residual {} at {}",
                        r[d + j],
                        d + j
                    );
                }
            }
        }
        println!(
            "static rail drop {:.4} mm under P0 = {:.1} N (k = {:.4e} N/m), sleeper {:.4} mm",
            -q[track_dof(0, 0)] * 1e3,
            p0,
            k,
            -q[track_dof(0, 0) + 1] * 1e3
        );
    }

    /// Undamped modes (Hz) of the linearised 80-DOF system with, for each, the share of its
    /// kinetic energy in the wheelsets' vertical coordinates and the vertical track masses.
    fn modes(
        w: &mut Wagon,
        support: &TrackSupport,
        q: &SupportedDofs,
        v: &SupportedDofs,
    ) -> Vec<(f64, f64)> {
        let mut m = Box::new(IterationMatrices::<N_SUPPORTED_DOF>::default());
        SupportedWagon { wagon: w, support }.iteration_matrices(
            0.0,
            q,
            v,
            &SupportedDofs::zeros(),
            &mut m,
        );
        let n = N_SUPPORTED_DOF;
        let mass = DMatrix::from_fn(n, n, |i, j| m.mass[(i, j)]);
        let k = DMatrix::from_fn(n, n, |i, j| {
            0.5 * (m.stiffness[(i, j)] + m.stiffness[(j, i)])
        });
        let l_inv = mass
            .clone()
            .cholesky()
            .expect("M > 0")
            .l()
            .try_inverse()
            .unwrap();
        let a = &l_inv * k * l_inv.transpose();
        let eig = ((&a + a.transpose()) * 0.5).symmetric_eigen();
        let vertical = |i: usize| {
            (i >= N_DOF && (i - N_DOF) % TRACK_DOF_PER_WHEEL < 2)
                || (24..N_DOF).contains(&i) && matches!((i - 24) % 6, 2 | 4)
        };
        let mut out = Vec::new();
        for (j, &lambda) in eig.eigenvalues.iter().enumerate() {
            if lambda <= 0.0 {
                continue;
            }
            let x = l_inv.transpose() * eig.eigenvectors.column(j);
            let mx = &mass * &x;
            let total: f64 = (0..n).map(|i| x[i] * mx[i]).sum();
            let share: f64 = (0..n).filter(|&i| vertical(i)).map(|i| x[i] * mx[i]).sum();
            out.push((lambda.sqrt() / (2.0 * std::f64::consts::PI), share / total));
        }
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        out
    }

    #[test]
    fn p2_frequency_of_the_linearised_wagon_on_the_track() {
        let (mut w, support, q, v) = at_rest();
        let modes = modes(&mut w, &support, &q, &v);
        // The wheelset-on-track modes: the lowest whose kinetic energy is mostly in the
        // wheelsets' bounce and roll and the vertical track masses (8 of them: 4 wheelsets,
        // bounce and roll).
        let p2: Vec<f64> = modes
            .iter()
            .filter(|m| m.1 > 0.8 && m.0 > 10.0)
            .map(|m| m.0)
            .collect();
        assert!(p2.len() >= 8, "{modes:?}");
        let estimate = support.p2_two_mass(1180.0 / 2.0);
        println!(
            "P2 modes {:.2?} Hz, two-mass estimate {estimate:.2} Hz",
            &p2[..8]
        );
        // Closed form: half the wheelset (590 kg, Table 3) riding rigidly on the rail head
        // above the sleeper (module docs). The Hertz spring in series (~190 Hz with the
        // wheelset alone) lowers the real mode a little, the primary suspension raises it
        // a little: within 5 %.
        for f in &p2[..8] {
            assert!((f / estimate - 1.0).abs() < 0.05, "{f} vs {estimate}");
        }
        // Published: the P2 (wheelset-on-track) resonance of ballasted track lies at about
        // 50-100 Hz (Knothe & Grassie, VSD 22, 1993); the Zhai et al. (2004) track values give
        // the lower end with this light passenger wheelset.
        assert!((48.0..100.0).contains(&p2[0]), "{}", p2[0]);
        // The rigid rail's wheelset bounce sits on the Hertz spring alone, ~188 Hz
        // (docs/wagon.md): the track brings it down by a factor of more than three.
        assert!(p2[7] < 188.0 / 3.0);
    }
}
