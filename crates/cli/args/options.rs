//! Each command's options (clap), with the help text of every option.

use clap::{Args, ValueEnum};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ImportArgs {
    /// The model: a URDF (.urdf) or an MJCF (.xml).
    pub file: PathBuf,
    /// The loop closures (and points and inputs) of a URDF, as TOML.
    #[arg(long, value_name = "C.toml")]
    pub closures: Option<PathBuf>,
    /// Write the graph file here instead of stdout.
    #[arg(long, value_name = "OUT.toml")]
    pub out: Option<PathBuf>,
}

/// Arguments every command that reads a graph file takes.
#[derive(Debug, Args)]
pub struct GraphArgs {
    /// The mechanism graph file (TOML), or a URDF (.urdf) or MJCF (.xml) model.
    pub file: PathBuf,
    /// A URDF's loop closures (and points and inputs), as TOML (see `screwkit import`).
    #[arg(long, value_name = "C.toml")]
    pub closures: Option<PathBuf>,
    /// Override a [params] entry: NAME=VALUE, VALUE a number or expression (`units=18`, `phi=25deg`).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
}

#[derive(Debug, Args)]
pub struct MobilityArgs {
    #[command(flatten)]
    pub graph: GraphArgs,
    /// Print one JSON object (fields as in the CLI contract) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Relative singular-value threshold for the rank decision (σ/σ_max).
    #[arg(long, allow_hyphen_values = true, default_value_t = screwkit_kinematics::DEFAULT_RANK_TOLERANCE)]
    pub tolerance: f64,
    /// Decide the rank by dense SVD whatever the size and print every singular value
    /// (`singular_values` in the JSON); refused above the dense limit.
    #[arg(long)]
    pub spectrum: bool,

    /// Use a ring's cyclic symmetry: `auto` decides the rank of a symmetric ring whose matrix is
    /// above the dense limit by its Fourier blocks (without expanding the copies); `off`
    /// always expands and takes the general path.
    #[arg(long, value_enum, default_value = "auto")]
    pub symmetry: SymmetryArg,
}

/// `--symmetry`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SymmetryArg {
    Auto,
    Off,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum LoopFormat {
    Text,
    Latex,
    Json,
}

#[derive(Debug, Args)]
pub struct LoopsArgs {
    #[command(flatten)]
    pub graph: GraphArgs,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    pub format: LoopFormat,
}

#[derive(Debug, Args)]
pub struct SolveArgs {
    #[command(flatten)]
    pub graph: GraphArgs,
    /// An input joint's value, J=V (radians or metres; `90deg` allowed). Repeat per input.
    #[arg(long = "set", value_name = "J=V")]
    pub set: Vec<String>,
    /// An input joint's rate, J=V (rad/s or m/s). Default 0.
    #[arg(long = "rate", value_name = "J=V")]
    pub rate: Vec<String>,
    /// An input joint's acceleration, J=V (rad/s² or m/s²). Default 0.
    #[arg(long = "accel", value_name = "J=V")]
    pub accel: Vec<String>,
    /// The input joints, comma-separated (default: the file's [input]).
    #[arg(long = "input", value_name = "J,K", value_delimiter = ',')]
    pub input: Vec<String>,
    /// Also report the exact derivatives of every joint's q, qd, qdd and every point's
    /// position, velocity, acceleration and speed with respect to the [params] entry PARAM
    /// (params that use it follow), the inputs' values, rates and accelerations held fixed.
    /// Computed with dual numbers, not differences. Repeat for several params.
    #[arg(long = "sensitivity", value_name = "PARAM")]
    pub sensitivity: Vec<String>,
    /// Print one JSON object (fields as in the CLI contract) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also the inverse dynamics: the generalised force τ each input must apply (N·m for a
    /// rotation, N for a slide), the kinetic and potential energy, the drive power Σ τ·q̇, and
    /// every joint's wrench on its second body (world frame, moment about the joint's `at`
    /// point; the minimum-norm one, marked not determinate, where the mechanism is
    /// overconstrained). Needs mass properties: `[[body]]` tables (id, mass, com, inertia) and
    /// `[dynamics] gravity`, or a `[structure]` table whose members give the masses.
    #[arg(long)]
    pub dynamics: bool,
    /// At a singular reference configuration (a bifurcation), leave it along motion branch K,
    /// numbered as `screwkit mobility FILE` lists them. Without it a singular reference is left
    /// along the only branch that moves the inputs as asked, or refused when several do.
    #[arg(long, value_name = "K")]
    pub branch: Option<usize>,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub graph: GraphArgs,
    /// The driven joint freedom (`O2`; `S.2` for the second freedom of a multi-freedom joint).
    #[arg(long, value_name = "J")]
    pub input: String,
    /// Start value of the input (radians or metres from the reference; `-30deg` allowed).
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub from: String,
    /// End value of the input (radians or metres from the reference; `300deg` allowed).
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub to: String,
    /// Duration of the motion in seconds (> 0).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub duration: String,
    /// Number of time steps N (≥ 1); N + 1 rows are written.
    #[arg(long, value_name = "N")]
    pub steps: usize,
    /// Motion profile: quintic, cycloidal, trapezoid, triangular or constant.
    #[arg(long, value_name = "P", default_value = "quintic")]
    pub profile: String,
    /// Write the CSV into this file instead of stdout.
    #[arg(long, value_name = "F.csv")]
    pub out: Option<PathBuf>,
    /// Output format: csv (text, the default) or npy (a NumPy structured array of the same
    /// columns, exact doubles; for large runs). Without it an --out ending in .npy is npy.
    #[arg(long, value_name = "csv|npy")]
    pub format: Option<String>,
    /// Add the inverse dynamics after the other columns: tau:ID, the force the drive must
    /// apply (N·m or N), then kinetic, potential (J) and power (W, τ·q̇). Needs mass
    /// properties (`[[body]]` tables, or a `[structure]` table); see the long help.
    #[arg(long)]
    pub dynamics: bool,
    /// At a singular reference configuration (a bifurcation), leave it along motion branch K,
    /// numbered as `screwkit mobility FILE` lists them. Without it a singular reference is left
    /// along the only branch that moves the input as asked, or refused when several do; a
    /// motion driven through a bifurcation stays on its branch either way.
    #[arg(long, value_name = "K")]
    pub branch: Option<usize>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SweepTask {
    /// Rank, mobility, redundant constraints at the reference configuration.
    Mobility,
    /// The position solve to the --set input values.
    Solve,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SweepFormat {
    Table,
    Csv,
    Json,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub graph: GraphArgs,
    /// A param to vary: NAME=FROM..TO, NAME=FROM..TO:COUNT, NAME=FROM..TO/STEP or NAME=V1,V2,….
    /// Repeat for a cartesian product (the first changes slowest).
    #[arg(long = "vary", value_name = "NAME=RANGE", required = true)]
    pub vary: Vec<String>,
    /// What to compute per configuration.
    #[arg(long, value_enum, default_value = "mobility")]
    pub task: SweepTask,
    /// --task solve: an input joint's value, J=V (radians or metres; `90deg` allowed).
    #[arg(long = "set", value_name = "J=V")]
    pub set: Vec<String>,
    /// --task solve: the input joints, comma-separated (default: the file's [input]).
    #[arg(long = "input", value_name = "J,K", value_delimiter = ',')]
    pub input: Vec<String>,
    /// --task mobility: relative singular-value threshold for the rank decision (σ/σ_max);
    /// default 1e-9.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub tolerance: Option<f64>,
    /// --task mobility: also the finite mobility and whether the configuration is singular
    /// (slower).
    #[arg(long)]
    pub finite: bool,
    /// Workers computing configurations in parallel, one thread each (default: all cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub jobs: Option<u32>,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: SweepFormat,
    /// Write the output into this file instead of stdout.
    #[arg(long, value_name = "F")]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The mechanism graph file (TOML), or a URDF or MJCF model. Without it: the TSDAM paper
    /// reproduction.
    pub file: Option<PathBuf>,
    /// A URDF's loop closures (and points and inputs), as TOML (see `screwkit import`).
    #[arg(long, value_name = "C.toml")]
    pub closures: Option<PathBuf>,
    /// Override a [params] entry of FILE: NAME=VALUE, VALUE a number or expression (`units=18`, `phi=25deg`).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    /// The directory to write into (created if missing; files of the same names are replaced).
    /// Default: reports/<file stem>/, or reports/tsdam/ without FILE.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// The paper: a directory holding paper.toml, or a paper file.
    #[arg(value_name = "DIR_OR_FILE")]
    pub path: PathBuf,
    /// The directory to write index.html and audit.csv into (created if missing).
    /// Default: reports/NAME/.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Args)]
#[command(
    group(clap::ArgGroup::new("format").args(["json", "mjcf", "opensees", "gltf"]).required(true).multiple(false)),
    after_long_help = "Formats (give exactly one):\n  \
        --json  the numeric model, for peer implementations: each freedom's label, joint, kind \
        and unit screw [wx, wy, wz, vx, vy, vz]; each loop as its signed factors in product order; \
        the spanning tree (each body's parent and the factors that carry the parent to it); the \
        points at the reference; the inputs; the conditioning centre and length scale.\n  \
        --mjcf  a MuJoCo model (MJCF XML) whose qpos = 0 is the file's reference configuration \
        and whose joint qpos are screwkit's joint variables: the spanning tree as nested <body> \
        elements (frames parallel to the world at the reference); one joint per freedom, named by \
        its label (revolute and the rotations of universal, cylindrical, spherical and helical \
        joints are hinges, translations slides; a helical joint's slide LABEL~slide follows its \
        hinge through an <equality><joint> with the pitch); every joint outside the tree (a \
        chord) closed by the lowest equality that holds exactly that joint: a spherical one by a \
        <connect> named ID at its centre, a revolute one by two <connect>s ID and ID~2 on its axis \
        (their freedoms then have no MuJoCo joint), any other (or one carrying an input) on a \
        small body ID~closure of its first body, held to its second body by a <weld> named ID at \
        their reference relative pose; a <site> per point; a <position> actuator per \
        input (ctrl = the target value). No gravity, no contacts, thin display capsules, 1 ms step, \
        uniform small masses: a kinematic model to start from, not a dynamic one.\n  \
        --gltf OUT.glb  a binary glTF 2.0 file for viewers (Blender, three.js, the Khronos sample \
        viewer): one node per body, its bars drawn as lines between its anchors (the members of \
        `screwkit structure`; a rigid body a line between every two of its anchors), at the \
        reference; with --input J --from V --to V --duration T --steps N [--profile P] (as \
        `simulate`) the motion as one animation, a rotation and a translation sampler per moving \
        body over the N + 1 sample times, and the nodes at its first sample (docs/export.md).\n  \
        --opensees  an OpenSeesPy script of the structure `screwkit structure FILE` analyses \
        (same --param and --set, the file's [structure] table), to check a result in a well-known \
        FE code: the nodes at the analysed configuration; every element an ElasticTimoshenkoBeam \
        with -cMass (the OpenSees element whose consistent mass has rotary inertia, as \
        screwkit's; Euler-Bernoulli members get infinite shear areas) and its own geomTransf \
        Linear whose vecxz is screwkit's local z; joints as equalDOF on the world freedoms they \
        hold (a revolute about y: 1 2 3 4 6; latched: all six), rigid bodies as rigidLink beam; \
        supports as fix; each load case a Plain pattern of nodal loads and self-weight as \
        -beamUniform element loads; --modes K modes by eigen. `python3 OUT.py` prints one JSON \
        object (per case the displacements of every anchor and node; eigenvalues and \
        frequencies; timings) to compare with `screwkit structure FILE --json`. OpenSees ties \
        world freedoms only: a joint that releases a rotation about an axis not along x, y or z \
        (or a helical joint) cannot be written exactly and exits 1 naming it; latch it, or \
        orient the model so that its axes are world axes.\n\n\
        Examples:\n  \
        screwkit export graphs/tsdam-ring.toml --param units=24 --json > ring24.json\n  \
        screwkit export graphs/four-bar.toml --mjcf > four-bar.xml   # python -m mujoco.viewer \
        --mjcf four-bar.xml\n  \
        screwkit export graphs/portal-frame.toml --opensees --out portal.py && python3 portal.py"
)]
pub struct ExportArgs {
    #[command(flatten)]
    pub graph: GraphArgs,
    /// Write the numeric model as JSON (screws, loops, tree, points, inputs) on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write a MuJoCo MJCF model (XML) on stdout: the tree as bodies, a joint per freedom, the
    /// loops closed by connects (spherical and revolute chords) and welds, a site per point, a
    /// position actuator per input.
    #[arg(long)]
    pub mjcf: bool,
    /// Write an OpenSeesPy script of the structure that `screwkit structure` analyses (nodes,
    /// elements, releases, supports, loads, modes); it prints its results as JSON.
    #[arg(long)]
    pub opensees: bool,
    /// With --opensees: an input joint's value for the analysed configuration, J=V (as in
    /// `structure` and `solve`).
    #[arg(long = "set", value_name = "J=V")]
    pub set: Vec<String>,
    /// With --opensees: how many of the lowest modes the script computes (0: none) [default: 6,
    /// as `structure`].
    #[arg(long, value_name = "K")]
    pub modes: Option<usize>,
    /// Write a binary glTF 2.0 file (.glb): a node per body drawn as its bars, and with
    /// --input/--from/--to/--duration/--steps the motion as an animation.
    #[arg(long, value_name = "OUT.glb")]
    pub gltf: Option<PathBuf>,
    /// With --gltf: the driven joint freedom of the animated motion (as `simulate --input`).
    #[arg(long, value_name = "J", requires_all = ["gltf", "from", "to", "duration", "steps"])]
    pub input: Option<String>,
    /// With --gltf --input: the input's start value (as `simulate --from`).
    #[arg(long, value_name = "V", allow_hyphen_values = true, requires = "input")]
    pub from: Option<String>,
    /// With --gltf --input: the input's end value (as `simulate --to`).
    #[arg(long, value_name = "V", allow_hyphen_values = true, requires = "input")]
    pub to: Option<String>,
    /// With --gltf --input: the motion's duration in seconds (as `simulate --duration`).
    #[arg(long, value_name = "T", allow_hyphen_values = true, requires = "input")]
    pub duration: Option<String>,
    /// With --gltf --input: the number of time steps N; N + 1 samples are animated.
    #[arg(long, value_name = "N", requires = "input")]
    pub steps: Option<usize>,
    /// With --gltf --input: the motion profile (as `simulate --profile`) [default: quintic].
    #[arg(long, value_name = "P", requires = "input")]
    pub profile: Option<String>,
    /// Write into this file instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct StructureArgs {
    #[command(flatten)]
    pub graph: GraphArgs,
    /// An input joint's value for the analysed configuration, J=V (as in `solve`).
    #[arg(long = "set", value_name = "J=V")]
    pub set: Vec<String>,
    /// How many of the lowest natural frequencies (0: none).
    #[arg(long, default_value_t = 6)]
    pub modes: usize,
    /// Linear buckling of this load case: the load factors λ at which the case's loads, all
    /// multiplied by λ, make the structure buckle (λ = 2: twice the loads buckle it; λ < 1:
    /// the loads as given already exceed the critical load). From the case's member axial
    /// forces (their geometric stiffness); a case whose members are all in tension has none.
    #[arg(long, value_name = "CASE")]
    pub buckling: Option<String>,
    /// How many of the lowest positive load factors --buckling reports, with their mode shapes.
    #[arg(long, value_name = "K", default_value_t = 1, requires = "buckling")]
    pub buckling_modes: usize,
    /// Print one JSON object (fields as in the contract) instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct ToleranceArgs {
    #[command(flatten)]
    pub graph: GraphArgs,
    /// A param's manufacturing error, NAME=SIGMA: one standard deviation with its unit
    /// (`L2=0.1mm`, `alpha=0.05deg`). Repeat per param.
    #[arg(long = "sigma", value_name = "NAME=SIGMA", required = true)]
    pub sigma: Vec<String>,
    /// An input joint's value, J=V (as in `solve`). Repeat per input.
    #[arg(long = "set", value_name = "J=V")]
    pub set: Vec<String>,
    /// The input joints, comma-separated (default: the file's [input], else those --set names).
    #[arg(long = "input", value_name = "J,K", value_delimiter = ',')]
    pub input: Vec<String>,
    /// The points to report, comma-separated (default: every point of the file).
    #[arg(long = "point", value_name = "P,Q", value_delimiter = ',')]
    pub point: Vec<String>,
    /// Also a Monte Carlo of this many designs drawn at random (0: first order only).
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub samples: u64,
    /// The Monte Carlo's seed.
    #[arg(long, default_value_t = 1, value_name = "S")]
    pub seed: u64,
    /// Threads for the Monte Carlo (default: all cores). The samples do not depend on it.
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Print one JSON object (docs/tolerance.md) instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PeersMode {
    /// Run the NumPy peer when its environment (or --python) is there; else say how to
    /// install it and go on.
    Auto,
    /// Never run the peers.
    Off,
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    #[command(flatten)]
    pub graph: GraphArgs,
    /// The param to vary, NAME=RANGE as `screwkit sweep --vary` takes it (`units=4,8,16,32`,
    /// `n=10..100/30`). Without it the file is timed as it is.
    #[arg(long, value_name = "NAME=RANGE")]
    pub vary: Option<String>,
    /// The tasks, comma-separated: mobility, position, motion, step (default: all four).
    #[arg(long = "task", value_name = "T,U", value_delimiter = ',')]
    pub task: Vec<String>,
    /// Timed runs per configuration and task after one untimed warm-up, at most.
    #[arg(long, value_name = "R", default_value_t = screwkit_api::bench::DEFAULT_REPEATS)]
    pub repeats: usize,
    /// Seconds per configuration and task after which no new run starts (a huge size gets
    /// one or two runs instead of hours).
    #[arg(long, value_name = "S", default_value_t = screwkit_api::bench::DEFAULT_BUDGET_S)]
    pub budget: f64,
    /// Steps of the step task's quintic motion (its time is per step).
    #[arg(long, value_name = "K", default_value_t = screwkit_api::bench::DEFAULT_STEPS)]
    pub steps: usize,
    /// The input joints, comma-separated (default: the file's [input]). position and motion
    /// move them all, step drives the first and holds the others.
    #[arg(long = "input", value_name = "J,K", value_delimiter = ',')]
    pub input: Vec<String>,
    /// The input increment of position and motion, V radians or metres (`0.5deg` allowed);
    /// the step task's quintic travels 30 of them over 1000 steps [default: 0.01 rad for a
    /// rotation, 0.001 m for a slide].
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub increment: Option<String>,
    /// Also write the rows as CSV into this file (columns in `--help` and docs/bench.md).
    #[arg(long, value_name = "OUT.csv")]
    pub csv: Option<PathBuf>,
    /// Also write an HTML page with the log-log chart (and bench.csv) into this directory.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
    /// Whether to run the NumPy peer beside screwkit.
    #[arg(long, value_enum, default_value = "auto")]
    pub peers: PeersMode,
    /// The Python that runs the peer (default: benches/peers/.venv/bin/python).
    #[arg(long, value_name = "PATH")]
    pub python: Option<PathBuf>,
    /// Print the rows as one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}
