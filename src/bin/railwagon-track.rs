//! Writes RailWagon's own track (the synthetic PSD track of eqs. 7-11 or the FRA coherent one,
//! exactly as the FMU builds it from its parameters) as a measured-track file in the FMU's
//! 7-column format, for the partner FMU RailGeometry (partners/rail-geometry) or any other tool:
//!
//! ```text
//! cargo run --release --bin railwagon-track -- <from m> <to m> <dx m> [name=value ...] > track.csv
//! ```
//!
//! `name=value` sets an Integer or Real parameter of the FMU (grade, rail_irregularity, seed,
//! spectrum_unit, amplitude_convention, fade_in_length). Columns: x, left z, right z, left y,
//! right y (m), curvature (1/m) and cant (m), both 0 (the synthetic track is tangent). Sample
//! it finer than a tenth of the shortest wavelength (0.14 m by default: dx <= 0.01 m) for a
//! spline through the rows to follow it.

use std::io::{self, BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use railwagon::model::profile::Side;
use railwagon::model::simulation::{Parameters, Simulation};

fn parse(args: &[String]) -> Result<(f64, f64, f64, Parameters), String> {
    let number = |k: usize| -> Result<f64, String> {
        args.get(k)
            .and_then(|s| s.parse::<f64>().ok())
            .filter(|v| v.is_finite())
            .ok_or_else(|| "usage: railwagon-track <from m> <to m> <dx m> [name=value ...]".into())
    };
    let (from, to, dx) = (number(0)?, number(1)?, number(2)?);
    if !(to > from && dx > 0.0 && (to - from) / dx < 1e8) {
        return Err(format!(
            "from {from} m, to {to} m, dx {dx} m: need to > from, dx > 0"
        ));
    }
    let mut p = Parameters::default();
    for a in &args[3..] {
        let (name, value) = a
            .split_once('=')
            .ok_or_else(|| format!("{a}: name=value expected"))?;
        let int = || {
            value
                .parse::<i32>()
                .map_err(|_| format!("{a}: an integer expected"))
        };
        let real = || {
            value
                .parse::<f64>()
                .map_err(|_| format!("{a}: a number expected"))
        };
        match name {
            "grade" => p.grade = int()?,
            "rail_irregularity" => p.rail_irregularity = int()?,
            "seed" => p.seed = int()?,
            "spectrum_unit" => p.spectrum_unit = int()?,
            "amplitude_convention" => p.amplitude_convention = int()?,
            "fade_in_length" => p.fade_in_length = real()?,
            _ => return Err(format!("{name}: not a track parameter")),
        }
    }
    p.validate().map_err(|e| e.to_string())?;
    Ok((from, to, dx, p))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (from, to, dx, p) = match parse(&args) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("railwagon-track: {e}");
            return ExitCode::from(2);
        }
    };
    let resources = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources");
    let simulation = match Simulation::new(&p, &resources) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("railwagon-track: {e}");
            return ExitCode::FAILURE;
        }
    };
    match write_track(
        &simulation,
        &p,
        from,
        dx,
        ((to - from) / dx).round() as usize,
    ) {
        Ok(()) => ExitCode::SUCCESS,
        // A reader that stops early (`| head`) closes the pipe: that ends the output, not an error.
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("railwagon-track: writing the track: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Writes the header and the `n + 1` rows from `from` in steps of `dx` (m) to stdout.
fn write_track(
    simulation: &Simulation,
    p: &Parameters,
    from: f64,
    dx: f64,
    n: usize,
) -> io::Result<()> {
    let track = simulation.wagon().track();
    let mut out = BufWriter::new(io::stdout().lock());
    writeln!(
        out,
        "# RailWagon's track: grade {}, rail_irregularity {}, seed {}, spectrum_unit {}, \
         amplitude_convention {}, fade_in_length {} m",
        p.grade,
        p.rail_irregularity,
        p.seed,
        p.spectrum_unit,
        p.amplitude_convention,
        p.fade_in_length
    )?;
    writeln!(
        out,
        "# x, left z, right z, left y, right y (m), curvature (1/m), cant (m)"
    )?;
    for k in 0..=n {
        let x = from + k as f64 * dx;
        let (l, r) = (track.rail(Side::Left, x), track.rail(Side::Right, x));
        writeln!(out, "{x:.6},{:e},{:e},{:e},{:e},0,0", l.z, r.z, l.y, r.y)?;
    }
    out.flush()
}
