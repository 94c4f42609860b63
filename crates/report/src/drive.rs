//! The generic report's drive-force figures: each input's generalised force and the power along
//! the sweep, from the study's [`DriveSweep`] (computed in the kinematics layer; drawn here).

use crate::ReportError;
use crate::ReportFiles;
use crate::chart::{LineChart, Series};
use crate::format::fixed;
use crate::html::Figure;
use screwkit_kinematics::DriveSweep;
use screwkit_kinematics::input_sweep::Sweep;

/// The drive-torque and power figures (and `drive.csv`) of `d` along `s`, into `files`; the
/// figures for the page.
pub fn drive_figures(
    s: &Sweep,
    d: &DriveSweep,
    files: &mut ReportFiles,
) -> Result<Vec<Figure>, ReportError> {
    let to_axis = |x: f64| if s.linear { x } else { x.to_degrees() };
    let x_label = format!(
        "input {} from the reference ({})",
        s.label,
        if s.linear { "m" } else { "deg" }
    );
    let rate = if s.linear { "1 m/s" } else { "1 rad/s" };
    let marker = Some((0.0, "reference".to_string()));
    let mut tau = LineChart::new(
        format!("Drive forces vs {}", s.label),
        x_label.clone(),
        "generalised force (N·m for a rotation, N for a translation)",
    );
    tau.x_marker = marker.clone();
    for (i, label) in d.inputs.iter().enumerate() {
        let pts = (d.samples.iter())
            .map(|x| (to_axis(x.input), x.tau[i]))
            .collect();
        let unit = if d.linear[i] { "N" } else { "N·m" };
        tau.series
            .push(Series::new(format!("τ of {label} ({unit})"), pts));
    }
    let mut power = LineChart::new(
        format!("Drive power vs {}", s.label),
        x_label,
        format!("power Σ τ q̇ (W at {rate} of {})", s.label),
    );
    power.x_marker = marker;
    let pts = (d.samples.iter())
        .map(|x| (to_axis(x.input), x.power))
        .collect();
    power.series.push(Series::new("power", pts));
    files.insert("drive-force.svg".to_string(), tau.to_svg()?);
    files.insert("drive-power.svg".to_string(), power.to_svg()?);

    let mut csv = String::from("input");
    for label in &d.inputs {
        csv.push_str(&format!(",tau:{}", crate::format::csv_field(label)));
    }
    csv.push_str(",power,kinetic,potential\n");
    for x in &d.samples {
        let mut row = vec![fixed(x.input, 9)];
        row.extend(x.tau.iter().map(|t| fixed(*t, 9)));
        row.extend([
            fixed(x.power, 9),
            fixed(x.kinetic, 9),
            fixed(x.potential, 9),
        ]);
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    files.insert("drive.csv".to_string(), csv.into_bytes());

    let held = if s.held.is_empty() {
        String::new()
    } else {
        format!(", {} held", s.held.join(", "))
    };
    Ok(vec![
        Figure {
            src: "drive-force.svg".into(),
            alt: format!("Drive forces against the input {}", s.label),
            caption: format!(
                "The generalised force each input needs when {} moves at a constant {rate}{held}, in the file's gravity: the weight the drive carries plus the velocity terms at that speed (inverse dynamics by virtual power; drive.csv has the numbers).",
                s.label
            ),
        },
        Figure {
            src: "drive-power.svg".into(),
            alt: format!("Drive power against the input {}", s.label),
            caption: format!(
                "The power Σ τ q̇ the drives put in at {rate} of {}: where it is negative the mechanism drives its input (it gives back potential energy).",
                s.label
            ),
        },
    ])
}
