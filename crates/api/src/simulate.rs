//! `simulate`: the settings checked, a driven motion run, its failures said, and its CSV
//! (the CLI contract's columns).
//!
//! Owns the messages of a simulation that cannot be set up or that stopped, and the CSV text
//! (header, rows, numbers that read back exactly). Not: the motion itself (crates/kinematics'
//! `Trajectory`), progress bars and files (the CLI).

use crate::Error;
use screwkit_graph::Source;
use screwkit_kinematics::trajectory::{profile_names, short};
use screwkit_kinematics::{
    InvalidTrajectory, InverseDynamics, KinematicsError, Profile, Sample, Trajectory,
};
use std::fmt::Write as _;

/// Help for a displacement value.
pub const VALUE_HELP: &str =
    "give a displacement from the reference in SI units or with a deg suffix, e.g. 300deg";
/// Help for a duration.
pub const DURATION_HELP: &str = "give the duration in seconds, e.g. --duration 2";

/// A number or an expression of numbers (`300deg`, `pi/2`, `-0.25`), finite.
pub fn value(text: &str, flag: &str, help: &str) -> Result<f64, Error> {
    let bad = |why: String| Error::input(format!("`{flag} {text}`: {why}"), help.to_string());
    let expr = screwkit_graph::expr::parse(text.trim()).map_err(|e| bad(e.message.clone()))?;
    let v = expr
        .eval::<f64>(&|_| None)
        .map_err(|e| bad(format!("{e} (values are numbers, not params)")))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(bad(format!("the value is {v}, not a finite number")))
    }
}

/// A `--profile` name.
pub fn profile(name: &str) -> Result<Profile, Error> {
    name.parse().map_err(|e| {
        Error::input(
            format!("`--profile {name}`: {e}"),
            format!(
                "choose one of {} (see `screwkit simulate --help`)",
                profile_names()
            ),
        )
    })
}

/// Steps and duration, checked before the file is read.
pub fn check_settings(steps: usize, duration: f64) -> Result<(), Error> {
    if steps == 0 {
        return Err(Error::input(
            "--steps 0: the number of steps must be at least 1",
            "--steps N samples the motion at N + 1 times, e.g. --steps 100",
        ));
    }
    if duration <= 0.0 || !duration.is_finite() {
        return Err(Error::input(
            format!("--duration {duration}: the duration must be positive"),
            DURATION_HELP,
        ));
    }
    Ok(())
}

/// A trajectory that cannot be set up.
pub fn invalid(e: InvalidTrajectory, source: &Source, input: &str) -> Error {
    let help = match &e {
        InvalidTrajectory::Input(_) => {
            "name one joint freedom of the file with --input, e.g. --input O2 (`screwkit loops FILE` lists the joints)"
        }
        InvalidTrajectory::NoSteps => {
            "--steps N samples the motion at N + 1 times, e.g. --steps 100"
        }
        InvalidTrajectory::Duration(_) => DURATION_HELP,
        InvalidTrajectory::Value { .. } => {
            "give a displacement from the reference in SI units or with a deg suffix"
        }
    };
    match e {
        InvalidTrajectory::Input(_) => {
            Error::input(format!("{}: `--input {input}`: {e}", source.name), help)
        }
        _ => Error::input(format!("{}: {e}", source.name), help),
    }
}

/// A run that stopped; `nothing` says what was not written ("no CSV was written"). What the
/// user asked for and could not be done at all (inputs that do not fix the motion, found
/// before the first sample) is bad input; everything else — the mechanism stopping at a dead
/// centre, leaving its workspace — is a computation that failed.
pub fn stopped(
    e: &screwkit_kinematics::SimulationError,
    traj: &Trajectory,
    source: &Source,
    nothing: &str,
) -> Error {
    let done = e.samples.len();
    let total = traj.len();
    if done == 0 && e.kinematics().is_some_and(KinematicsError::is_input_error) {
        let help = match e.kinematics() {
            Some(KinematicsError::Underactuated { .. }) => format!(
                "`{}` alone does not drive this mechanism (see `screwkit mobility {}`); simulate drives exactly one input",
                traj.spec().input,
                source.name
            ),
            _ => "see `screwkit simulate --help`".to_string(),
        };
        return Error::input(format!("{}: {}; {nothing}", source.name, e.failure), help);
    }
    let last = match e.samples.last() {
        Some(s) => format!(
            "; the last good sample is t = {} s ({} = {})",
            short(s.t),
            traj.spec().input,
            short(s.input[0])
        ),
        None => String::new(),
    };
    Error::compute(format!(
        "{}: the simulation stopped {}{last}; {done} of {total} samples were computed and {nothing}",
        source.name, e.failure
    ))
}

/// The table of a driven motion: the contract's columns (and `--dynamics`' when computed), the
/// values row by row, and how many samples (rows) it has.
#[derive(Debug, Clone)]
pub struct Table {
    /// The column names.
    pub names: Vec<String>,
    /// The values, `names.len()` per sample, in time order.
    pub values: Vec<f64>,
    /// The number of samples.
    pub samples: usize,
}

/// Run `traj` of `source`'s mechanism into its [`Table`], with the drive forces and energies
/// of `inverse` at every sample when given; `progress` sees each sample once its row is in.
/// A run that stops, or whose dynamics fail at a sample, is an error and no table: `nothing`
/// says what was therefore not written (the stop is told before a dynamics failure).
pub fn run_table(
    traj: &Trajectory,
    inverse: Option<&InverseDynamics>,
    source: &Source,
    nothing: &str,
    mut progress: impl FnMut(&Sample),
) -> Result<Table, Error> {
    let model = &traj.kinematics().model;
    let mut names = columns(
        model.freedoms.iter().map(|f| f.label.as_str()),
        model.point_ids.iter().map(String::as_str),
    );
    if inverse.is_some() {
        names.extend(dynamics_columns(&traj.spec().input));
    }
    let mut values: Vec<f64> = Vec::with_capacity(traj.len() * names.len());
    let mut failed: Option<Error> = None;
    let run = traj.run(|s| {
        if failed.is_some() {
            return;
        }
        let drive = match inverse.map(|inv| inv.at(traj.kinematics(), &s.state)) {
            None => None,
            Some(Ok(d)) => Some(d),
            Some(Err(e)) => {
                let at = format!("at t = {} s (sample {})", short(s.t), s.index);
                failed = Some(crate::dynamics::dynamics_error(e, source, &at));
                return;
            }
        };
        row_values(&mut values, s);
        if let Some(d) = &drive {
            dynamics_values(&mut values, d);
        }
        progress(s);
    });
    let samples = run.map_err(|e| stopped(&e, traj, source, nothing))?;
    if let Some(e) = failed {
        return Err(e);
    }
    Ok(Table {
        names,
        values,
        samples: samples.len(),
    })
}

/// A CSV field, quoted when it holds a comma, a quote or a line break (quotes doubled).
pub fn field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The column names of the contract: t; q:, qd:, qdd: per freedom; x…az: per point.
pub fn columns<'a>(
    freedoms: impl Iterator<Item = &'a str>,
    points: impl Iterator<Item = &'a str>,
) -> Vec<String> {
    let mut cols = vec!["t".to_string()];
    for f in freedoms {
        for pre in ["q", "qd", "qdd"] {
            cols.push(format!("{pre}:{f}"));
        }
    }
    for p in points {
        for pre in ["x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"] {
            cols.push(format!("{pre}:{p}"));
        }
    }
    cols
}

/// The columns `--dynamics` appends to the contract's (shared/design/dynamics.md): the drive
/// force of `input`, the kinetic and potential energy and the drive power.
pub fn dynamics_columns(input: &str) -> [String; 4] {
    [
        format!("tau:{input}"),
        "kinetic".to_string(),
        "potential".to_string(),
        "power".to_string(),
    ]
}

/// The values of [`dynamics_columns`] at one sample, appended to `out`.
pub fn dynamics_values(out: &mut Vec<f64>, d: &screwkit_kinematics::dynamics::DriveState) {
    out.extend(d.tau.iter().chain(&[d.kinetic, d.potential, d.power]));
}

/// The header row of the contract: [`columns`] as CSV fields.
pub fn header<'a>(
    freedoms: impl Iterator<Item = &'a str>,
    points: impl Iterator<Item = &'a str>,
) -> String {
    header_of(&columns(freedoms, points))
}

/// A CSV header line of column names.
pub fn header_of(names: &[String]) -> String {
    let mut line = names.iter().map(|c| field(c)).collect::<Vec<_>>().join(",");
    line.push('\n');
    line
}

/// A sample's values in the order of [`columns`], appended to `out`.
pub fn row_values(out: &mut Vec<f64>, s: &Sample) {
    let st = &s.state;
    out.push(s.t);
    for f in 0..st.q.len() {
        out.extend([st.q[f], st.qd[f], st.qdd[f]]);
    }
    for p in &st.points {
        out.extend(p.position.iter().chain(&p.velocity).chain(&p.acceleration));
    }
}

/// The CSV of a table: the header of `names`, then `values` row by row (`names.len()` per
/// row) as [`number`]s.
pub fn csv(names: &[String], values: &[f64]) -> String {
    let mut text = header_of(names);
    // About 20 bytes a number.
    text.reserve(values.len() * 20);
    for row in values.chunks(names.len().max(1)) {
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                text.push(',');
            }
            push_number(&mut text, *v);
        }
        text.push('\n');
    }
    text
}

/// The same table as a NumPy `.npy` file (format 1.0, or 2.0 when the header is longer than
/// 65,535 bytes, 3.0 when a name is not ASCII): a one-dimensional structured array with one
/// little-endian float64 field per column, named as the CSV header names it, one record per
/// sample. `numpy.load(F)["q:O2"]` is a column; `numpy.load(F).view("<f8").reshape(n, -1)`
/// the whole table as a 2-D array. Numbers are the exact doubles, no text on the way.
pub fn npy(names: &[String], values: &[f64]) -> Vec<u8> {
    let fields: Vec<String> = names
        .iter()
        .map(|n| {
            format!(
                "('{}', '<f8')",
                n.replace('\\', "\\\\").replace('\'', "\\'")
            )
        })
        .collect();
    let records = values.len() / names.len().max(1);
    let mut dict = format!(
        "{{'descr': [{}], 'fortran_order': False, 'shape': ({records},), }}",
        fields.join(", ")
    );
    let version: u8 = if !dict.is_ascii() {
        3
    } else if dict.len() + 11 > 65535 {
        2
    } else {
        1
    };
    let prefix = if version == 1 { 10 } else { 12 };
    // Pad with spaces to a multiple of 64 bytes, newline last, as the format asks.
    let total = (prefix + dict.len() + 1).div_ceil(64) * 64;
    while prefix + dict.len() + 1 < total {
        dict.push(' ');
    }
    dict.push('\n');
    let mut out = Vec::with_capacity(total + 8 * values.len());
    out.extend_from_slice(b"\x93NUMPY");
    out.extend_from_slice(&[version, 0]);
    if version == 1 {
        out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    } else {
        out.extend_from_slice(&(dict.len() as u32).to_le_bytes());
    }
    out.extend_from_slice(dict.as_bytes());
    for v in values {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

/// Output formats of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableFormat {
    /// Comma-separated text with a header row (the contract's CSV).
    Csv,
    /// A NumPy `.npy` structured array of the same columns (docs/simulate-output.md).
    Npy,
}

/// `--format NAME`, or without it the format the output file's extension names (`.npy`;
/// anything else, and stdout, is CSV).
pub fn table_format(
    name: Option<&str>,
    out: Option<&std::path::Path>,
) -> Result<TableFormat, Error> {
    match name.map(|n| n.trim().to_ascii_lowercase()) {
        Some(n) if n == "csv" => Ok(TableFormat::Csv),
        Some(n) if n == "npy" => Ok(TableFormat::Npy),
        Some(n) => Err(Error::input(
            format!("`--format {n}`: unknown output format"),
            "choose csv (text, the default) or npy (NumPy binary, for large runs)",
        )),
        None => Ok(
            match out.and_then(|p| p.extension()).and_then(|e| e.to_str()) {
                Some(e) if e.eq_ignore_ascii_case("npy") => TableFormat::Npy,
                _ => TableFormat::Csv,
            },
        ),
    }
}

/// A number as the shortest text that reads back to it; exponent form only for very small or
/// very large magnitudes (below 1e-5 or from 1e16: `1e-20`, `3e17`; `0` for either zero).
pub fn number(x: f64) -> String {
    let mut out = String::new();
    push_number(&mut out, x);
    out
}

/// [`number`] appended to `out`, without a temporary string: ryu's shortest digits (as
/// `format!("{x}")` and `format!("{x:e}")`, the shortest text that reads back; ryu switches to
/// exponent form at exactly 1e-5 and 1e16 as `number` always has), with ryu's `.0` on whole
/// numbers dropped as `{x}` drops it. Where several 17-digit texts read back to the same
/// double the two may pick different last digits.
pub fn push_number(out: &mut String, x: f64) {
    if x == 0.0 {
        out.push('0');
    } else if !x.is_finite() {
        // Never in a sample (the trajectory refuses them); as `{x}` writes them.
        let _ = write!(out, "{x}");
    } else {
        let mut buffer = ryu::Buffer::new();
        let text = buffer.format_finite(x);
        out.push_str(text.strip_suffix(".0").unwrap_or(text));
    }
}

/// One CSV row of a sample, appended to `csv`.
pub fn row(csv: &mut String, s: &Sample) {
    let st = &s.state;
    push_number(csv, s.t);
    for f in 0..st.q.len() {
        for v in [st.q[f], st.qd[f], st.qdd[f]] {
            csv.push(',');
            push_number(csv, v);
        }
    }
    for p in &st.points {
        for v in p.position.iter().chain(&p.velocity).chain(&p.acceleration) {
            csv.push(',');
            push_number(csv, *v);
        }
    }
    csv.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_quoted_when_they_must_be() {
        assert_eq!(field("q:O2"), "q:O2");
        assert_eq!(field("q:a,b"), "\"q:a,b\"");
        assert_eq!(field("x:say \"hi\""), "\"x:say \"\"hi\"\"\"");
        assert_eq!(field("x:two\nlines"), "\"x:two\nlines\"");
    }

    #[test]
    fn the_header_follows_the_contract() {
        let h = header(["O2", "S.1"].into_iter(), ["P"].into_iter());
        assert_eq!(
            h,
            "t,q:O2,qd:O2,qdd:O2,q:S.1,qd:S.1,qdd:S.1,x:P,y:P,z:P,vx:P,vy:P,vz:P,ax:P,ay:P,az:P\n"
        );
    }

    #[test]
    fn numbers_read_back_exactly() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -2.5,
            1e-20,
            3.0e17,
            0.1,
            1.0 / 3.0,
            -7.25e-6,
            123456.789,
        ] {
            let t = number(x);
            assert_eq!(t.parse::<f64>().unwrap(), x, "{t}");
            assert!(!t.contains("inf") && !t.contains("NaN"));
        }
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(1e-20), "1e-20");
    }

    #[test]
    fn the_npy_header_is_aligned_and_names_the_columns() {
        let names: Vec<String> = ["t", "q:O'2", "x:P"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let values = [0.0, 1.5, -2.0, 0.5, 3.0, 1e-20];
        let bytes = npy(&names, &values);
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + len) % 64, 0);
        let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
        assert!(header.ends_with('\n'));
        assert!(header.contains("('q:O\\'2', '<f8')"), "{header}");
        assert!(header.contains("'shape': (2,)"), "{header}");
        let data = &bytes[10 + len..];
        assert_eq!(data.len(), 8 * values.len());
        let back: Vec<f64> = data
            .chunks(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(back, values);
    }

    #[test]
    fn the_csv_of_a_table_is_header_then_rows() {
        let names: Vec<String> = ["t", "q:a,b"].iter().map(|s| s.to_string()).collect();
        assert_eq!(
            csv(&names, &[0.0, 0.25, 1.0, -3.0]),
            "t,\"q:a,b\"\n0,0.25\n1,-3\n"
        );
    }

    /// What `number` wrote before ryu: the reference its text must match exactly.
    fn fmt_number(x: f64) -> String {
        let a = x.abs();
        if x == 0.0 {
            "0".to_string()
        } else if (1e-5..1e16).contains(&a) {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
    }

    #[test]
    fn numbers_are_written_as_fmt_writes_them() {
        // Boundaries of the two forms, whole numbers, and a spread of bit patterns (a fixed
        // xorshift over the exponents and mantissas of finite doubles).
        let mut cases = vec![
            1e-5,
            9.999999999999999e-6,
            1e16,
            9999999999999998.0,
            1.0,
            -42.0,
            123456789012345.0,
            0.1 + 0.2,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
        ];
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let x = f64::from_bits(state);
            if x.is_finite() {
                cases.push(x);
                // Also values of the magnitudes a motion has.
                cases.push(x.abs().fract() * 10f64.powi((state % 24) as i32 - 12));
            }
        }
        // Both print the shortest digits that read back; where several 17-digit texts do,
        // each library picks its own (1658206780088562.2 against .3 for the same double), so
        // what must agree is the value read back, the length and the form.
        let mut same = 0usize;
        let total = cases.len();
        for x in cases {
            let (ours, theirs) = (number(x), fmt_number(x));
            assert_eq!(
                ours.parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{ours}"
            );
            assert_eq!(ours.len(), theirs.len(), "{ours} against {theirs}");
            assert_eq!(
                ours.contains('e'),
                theirs.contains('e'),
                "{ours} against {theirs}"
            );
            same += usize::from(ours == theirs);
        }
        assert!(
            same as f64 >= 0.999 * total as f64,
            "{same} of {total} identical"
        );
    }
}
