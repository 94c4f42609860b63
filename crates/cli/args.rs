//! Command-line arguments (clap), with the help text that teaches each command.

use clap::{Parser, Subcommand};

mod options;
pub use options::*;

#[derive(Debug, Parser)]
#[command(
    name = "screwkit",
    version,
    about = "Screw-theory kinematics of closed-loop mechanisms",
    long_about = "Screw-theory kinematics of closed-loop mechanisms.\n\n\
        A mechanism is a graph file (TOML): bodies are vertices, joints are edges, all given in one \
        assembled reference configuration. screwkit generates its loop-closure equations from the \
        graph's cycle basis and its mobility from the rank of the screw constraint matrix — right \
        for overconstrained linkages (Bennett, Sarrus, Bricard) where Grübler–Kutzbach fails.\n\n\
        Examples:\n  \
        screwkit mobility graphs/bennett.toml\n  \
        screwkit mobility graphs/lazy-tongs.toml --param n=40 --json\n  \
        screwkit loops graphs/four-bar.toml --format latex\n\n\
        With no command at all (`screwkit`, or `cargo run --release`) it builds the TSDAM paper \
        reproduction into reports/tsdam/index.html, as `screwkit report` with no FILE does.\n\n\
        The graph-file format is described in docs/graph-format.md.",
    after_help = "Exit status: 0 success, 1 a computation failed, 2 bad usage or input."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Mobility from the rank of the loop-closure screw matrix at the reference configuration.
    #[command(
        long_about = "Mobility from the rank of the loop-closure screw matrix at the \
        reference configuration.\n\n\
        Stacks, for every independent loop, the signed unit screws of its joints (6 rows per loop, \
        one column per joint freedom) and decides the rank by its singular values: one counts when \
        it exceeds --tolerance times the largest. mobility = freedoms − rank (first order); \
        redundant constraints = 6·loops − rank; the Grübler–Kutzbach count is printed beside it to \
        show where counting fails.\n\n\
        Small matrices are decided by dense SVD; from 20 000 entries the smallest singular values \
        are found by a sparse shift-invert iteration, kept where it is sure and otherwise decided \
        again by dense SVD (docs/mobility-json.md). --spectrum decides by dense SVD at any size it \
        takes and lists every singular value.\n\n\
        Example: screwkit mobility graphs/bennett.toml --json"
    )]
    Mobility(MobilityArgs),
    /// Print the loop-closure equations generated from the graph's cycle basis.
    #[command(
        long_about = "Print the loop-closure equations generated from the graph's cycle \
        basis: one equation Σ ±ω_i $_i = 0 per independent loop, also in the two-branch form \
        left = right, followed by each joint's unit screw (ω; v) — as expressions of the params \
        where the geometry is written with params.\n\n\
        Example: screwkit loops graphs/four-bar.toml --format latex"
    )]
    Loops(LoopsArgs),
    /// Position, velocity and acceleration kinematics for given input values and rates.
    #[command(
        long_about = "Position, velocity and acceleration kinematics for given input \
        values and rates.\n\n\
        --set gives the input joints' values as displacements from the reference configuration \
        (SI, or with a deg suffix); the solver follows the assembly branch continuously from the \
        reference (Newton continuation on the product-of-exponentials loop closure). --rate and \
        --accel give the inputs' rates and accelerations (default 0). The inputs are the file's \
        [input] joints (or, when it has none, the joints named by --set); --input overrides them.\n\n\
        Everything is reported in the ground frame: joint values q, rates qd, accelerations qdd; \
        point positions, velocities, accelerations; body displacements from the reference pose \
        with angular velocity and acceleration. A solve that does not converge exits 1 and says \
        where it stopped and why (singular configuration, no assembly, iteration limit).\n\n\
        --dynamics adds the inverse dynamics at that state, from the bodies' mass properties \
        (`[[body]]` tables and `[dynamics] gravity`, or a [structure] table's members): the \
        generalised force tau each input must apply, the kinetic and potential energy and the \
        drive power, and every joint's wrench on its second body (force, and moment about the \
        joint's `at` point, world frame; a driven joint's includes its drive). Where the \
        mechanism is overconstrained (Bennett, a planar linkage taken spatially) the rigid-body \
        wrenches are not unique: the minimum-norm ones are given, and the joints a state of \
        self-stress loads are marked not determinate. With --json: \"tau\", \"kinetic\", \
        \"potential\", \"power\", \"reactions\" ({\"J\": {\"force\", \"moment\", \"determinate\", \
        \"at\"}}) and \"reactions_rank\" (the rank decision behind them, with its gap).\n\n\
        At a singular reference (a bifurcation: `screwkit mobility` lists its branches) the solve \
        leaves along --branch K, or along the only branch that moves the inputs as asked; when \
        several do it exits 2 and names them.\n\n\
        Example: screwkit solve graphs/four-bar.toml --set O2=90deg --rate O2=1 --json\n  \
        screwkit solve graphs/slider-crank.toml --set O=30deg --rate O=10 --dynamics"
    )]
    Solve(SolveArgs),
    /// Export the numeric model (screws, loops, tree, points), an MJCF or an OpenSees script.
    #[command(
        long_about = "Export the numeric model of a mechanism for other tools and peer \
        implementations: every freedom's unit screw (ω; v) in the world frame at the reference \
        configuration, every independent loop as its ordered list of signed factors (the product \
        of exp(sign · q · screw) in that order is the identity when the loop is closed), the \
        spanning tree that places each body, the named points and the inputs. All SI. Or the \
        mechanism as a MuJoCo model (--mjcf), or its structure as an OpenSeesPy script \
        (--opensees).\n\n\
        Example: screwkit export graphs/tsdam-ring.toml --param units=24 --json > ring24.json"
    )]
    Export(ExportArgs),
    /// A driven motion of one input joint, sampled in time, as CSV.
    #[command(
        long_about = "A driven motion of one input joint, sampled in time, as CSV.\n\n\
        Drives the joint freedom --input from --from to --to (displacements from the reference \
        configuration, SI or with a deg suffix) over --duration seconds, sampled at the --steps + 1 \
        times t_k = k·T/N. The input follows q(t) = from + (to − from)·s(t/T) along a motion \
        profile s with s(0) = 0, s(1) = 1:\n  \
        quintic     10τ³ − 15τ⁴ + 6τ⁵; starts and stops at rest with zero acceleration (default)\n  \
        cycloidal   τ − sin(2πτ)/2π; also starts and stops smoothly\n  \
        trapezoid   trapezoidal velocity: accelerate, cruise, decelerate, a third of T each\n  \
        triangular  triangular velocity: accelerate for T/2, decelerate for T/2\n  \
        constant    constant velocity (to − from)/T, jumping from and to rest at the ends\n\n\
        The mechanism is first driven from the reference to --from; every sample is then solved \
        by continuation from the one before, so the motion stays on its assembly branch. The \
        joint named by --input is the only input, whatever the file's [input] says.\n\n\
        Output: CSV with a header row — t, then for each joint freedom q:ID, qd:ID, qdd:ID, then \
        for each point x:ID, y:ID, z:ID, vx:ID, vy:ID, vz:ID, ax:ID, ay:ID, az:ID (SI units, \
        ground frame) — on stdout, or into the --out file. Progress is shown on stderr when it \
        is a terminal. A run that cannot proceed (a dead centre, no assembly, a singular \
        configuration) exits 1 and says at which time and why; nothing is written then, to stdout \
        or --out. An input that cannot drive the mechanism on its own exits 2.\n\n\
        A motion driven through a bifurcation (a four-bar at its change point, a parallelogram \
        folding flat) stays on its branch: the tangent is continuous across it. A singular \
        reference is left along --branch K (numbered as `screwkit mobility` lists the branches), \
        or along the only branch that moves the input as asked; when several do it exits 2 and \
        names them (screwkit simulate graphs/parallelogram-flat.toml --input O2 --branch 2 \
        --from -30deg --to 30deg --duration 1 --steps 3).\n\n\
        --dynamics adds the inverse dynamics, after those columns: tau:ID, the generalised force \
        the drive must apply to the input (N·m for a rotation, N for a slide), then kinetic and \
        potential (J) and power (W, tau·qd). They come from the bodies' mass properties — \
        `[[body]]` tables with id, mass (kg), com (the centre of mass, m, reference configuration) \
        and inertia [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] about the com (kg m², world axes, Ixy = ∫ x y dm), \
        and `[dynamics] gravity = [0, -9.80665, 0]` for weight; a file with a [structure] table \
        gets the masses of its members — by virtual power: each sample's Newton–Euler wrench of \
        every body paired with the body twists of a unit input rate. The energy balance \
        d(kinetic + potential)/dt = power holds along the motion. A file without mass properties \
        exits 2 and says how to add them (graphs/pendulum.toml is an example).\n\n\
        Example: screwkit simulate graphs/four-bar.toml --input O2 --from 0 --to 300deg \
        --duration 2 --steps 200 --profile cycloidal --out four-bar.csv\n  \
        screwkit simulate graphs/pendulum.toml --input O --from 0 --to 90deg --duration 1 \
        --steps 100 --dynamics"
    )]
    Simulate(SimulateArgs),
    /// An HTML report of a mechanism (or, with no FILE, the TSDAM paper reproduction).
    #[command(
        long_about = "An HTML report of a mechanism: DIR/index.html with its SVG figures and CSV \
        data beside it, self-contained and offline (open it from the file system; no script, no \
        web font, no external link; equations are MathML).\n\n\
        The report of a graph file holds: a summary (bodies, joints, freedoms, loops, mobility, \
        rank, redundant constraints, and the Grübler–Kutzbach count beside them); the params; \
        the bodies and joints; a drawing of the topology graph with its loops in colour; a \
        drawing of the mechanism in its reference configuration; the loop-closure equations and \
        joint screws; the mobility with its singular-value spectrum (log scale, tolerance and \
        gap marked); and, when the file has [input] joints, a sweep of the first input (±60° \
        for a rotation, a fraction of the mechanism's size for a slide) with the joint values, \
        point positions and speeds plotted and written to motion.csv. A sweep that meets a \
        singular configuration stops there and the report says where and why.\n\n\
        The same file gives the same bytes every time, so reports can be kept under version \
        control and compared.\n\n\
        With no FILE it builds the TSDAM paper reproduction into reports/tsdam/ (or --out DIR): \
        the paper's geometry (Table 1, eqs. 1–6, Table 2 both as our mechanism gives it and as \
        the formulas that regenerate the printed numbers), the deployment of the 12-unit hub ring \
        (drawings at stowed, 26 s and deployed, an animated SVG, Table 3, the drive), the mobility \
        (loops I–VIII, unit and rings of 12/18/24, the lock, eq. 9), the node kinematics in the \
        unit and ring frames (Figs. 13–16, Table 6), the adjacent units (Figs. 18–19, MSE/RMSE), \
        the audit of every number with its verdict, and what of the FEA is not reproduced; with \
        node-stats.csv, audit.csv and deployment.csv beside it. It solves the ring deployment \
        (about half a minute in a release build) and prints a progress line per stage on stderr. \
        `cargo run --release` with no arguments does the same.\n\n\
        Examples:\n  \
        screwkit report                                # writes reports/tsdam/index.html\n  \
        screwkit report graphs/bennett.toml            # writes reports/bennett/index.html\n  \
        screwkit report graphs/lazy-tongs.toml --param n=6 --out /tmp/tongs"
    )]
    Report(ReportArgs),
    /// A parameter sweep: mobility or a position solve over a grid of param values, in parallel.
    #[command(
        long_about = "A parameter sweep: the mobility (as `screwkit mobility` computes it) or a \
        position solve (as `screwkit solve`) of FILE for every combination of param values, the \
        configurations computed in parallel, one row per configuration.\n\n\
        Each --vary NAME=RANGE varies one [params] entry:\n  \
        NAME=FROM..TO          every whole number from FROM to TO (for a whole-number param,\n                         \
        such as a module count: `units=6..48`)\n  \
        NAME=FROM..TO:COUNT    COUNT evenly spaced values, both ends included (`a=1.0..2.0:11`)\n  \
        NAME=FROM..TO/STEP     FROM, FROM + STEP, … as far as TO (STEP > 0; a TO below FROM\n                         \
        counts down: `units=48..6/6`)\n  \
        NAME=V1,V2,…           the listed values (`units=12,18,24`)\n\
        Values are numbers or expressions of numbers (`25deg`, `pi/4`); in a range, put an \
        expression that holds a `/` in parentheses (`phi=0..(pi/3):5`). Several --vary give the \
        cartesian product, the first --vary changing slowest; at most 100000 configurations. \
        --param fixes other params for every configuration.\n\n\
        --task mobility (default), per configuration: bodies, joints, freedoms, loops, rank, \
        mobility, redundant constraints, the Grübler–Kutzbach count, the smallest kept and the \
        largest dropped singular value relative to the largest (the rank gap), a warning when \
        the rank decision is ill-conditioned, and the time. --finite adds the finite mobility \
        and whether the configuration is singular (the confirmation steps of `screwkit \
        mobility`, much slower on large mechanisms).\n\
        --task solve --set J=V…: drives the inputs from the reference configuration to the \
        --set values (inputs as in `screwkit solve`: --input, else the file's [input], else the \
        joints named by --set); per configuration: converged or why not, the closure residual, \
        the Newton iterations of the last corrector, the continuation steps, the time of the \
        solve and of the whole configuration.\n\n\
        Parallelism is across configurations: --jobs workers (default: all cores) each take the \
        next configuration in sweep order, and the solvers inside one configuration stay \
        single-threaded (each worker is a one-thread rayon pool), so a configuration's numbers \
        are the same whatever --jobs is. \
        The rows come in the sweep order whatever order the workers finish in, so the output is \
        deterministic but for the times. A configuration that fails (a param value the file \
        refuses, a singular or unassemblable configuration, a mechanism too large for the dense \
        solver) is a row with its error message and the sweep goes on. While it runs, a progress \
        bar (configurations done/total, ETA) is drawn on stderr when stderr is a terminal; a \
        one-line summary follows on stderr.\n\n\
        Formats: table (aligned columns, for reading; default); csv (a header row: param:NAME \
        per --vary, status (ok, invalid, failed), the numbers, time_s, error; fields holding a \
        comma, quote or line break are quoted, quotes doubled); json (one object: mechanism, \
        task, vary, counts, and rows with params, status, the numbers or error). --out F writes \
        it into F instead of stdout.\n\n\
        Exit status: 0 every configuration succeeded; 1 at least one failed (the whole table is \
        still written, the failed rows say why); 2 bad usage or input (a malformed --vary, a param \
        the file does not have, an unreadable file) — nothing is computed then.\n\n\
        Examples:\n  \
        screwkit sweep graphs/tsdam-ring.toml --vary units=6..48 --jobs 2\n  \
        screwkit sweep graphs/lazy-tongs.toml --vary n=1..40 --vary phi=10deg..80deg:8 --format csv\n  \
        screwkit sweep graphs/four-bar.toml --vary b=0.10..0.14:5 --task solve --set O2=90deg"
    )]
    Sweep(SweepArgs),
    /// The mechanism as a latched 3D frame: statics, natural frequencies, self-stress counts.
    #[command(
        long_about = "The mechanism as a 3D frame: its bodies become straight beams between their \
        anchors (the joints' `at` points and the named points), its joints nodes that transmit \
        every force and moment except along the joint's freedoms, the ground's anchors supports. \
        Joints named in `latched` transmit everything.\n\n\
        Prints the static solution of every load case (anchor displacements and rotations, \
        reactions, largest von Mises stress), the --modes lowest natural frequencies, and the \
        equilibrium-matrix counts of Pellegrino and Calladine: mechanisms (motions the structure \
        still has, = the screw mobility with the latched joints locked) and states of \
        self-stress (= the redundant constraints). A structure that is a mechanism exits 1 and \
        names the joints that move. It is analysed in the configuration `solve` reaches with the \
        same --param and --set (the reference without --set). Without a [structure] table: \
        aluminium 7075-T6, tubes 40 mm x 2 mm, Timoshenko beams, 4 elements a member, no loads.\n\n\
        A [structure] table (SI; lengths may carry mm, cm, m):\n\n  \
        [structure]\n  \
        material = \"al7075-t6\"            # or { E = 71.7e9, nu = 0.33, rho = 2810 }\n  \
        section = { tube = { outer = \"40 mm\", wall = \"2 mm\" } }   # or solid / generic\n  \
        beam = \"timoshenko\"               # or \"euler-bernoulli\"\n  \
        elements = 8                      # elements per member\n  \
        latched = [\"B\", \"C\"]              # or \"all\"\n\n  \
        [[structure.member]]              # members of a body (default: from its anchors)\n  \
        body = \"beam\"\n  \
        between = [\"B\", \"C\"]\n\n  \
        [[structure.support]]\n  \
        at = \"P\"\n  \
        fix = [\"x\", \"y\", \"z\"]             # any of x y z rx ry rz, or \"all\"\n\n  \
        [[structure.load]]\n  \
        case = \"push\"\n  \
        at = \"B\"                          # an anchor: a joint or point id\n  \
        force = [1000, 0, 0]              # N, world frame; moment = [..] in N m\n\n  \
        [[structure.load]]\n  \
        case = \"1g\"\n  \
        acceleration = [0, 0, -9.80665]   # self-weight of every member\n\n\
        --buckling CASE: linear buckling of that load case. The case's loads give every member an         axial force N (static solution); its geometric stiffness K_G(N) softens members in         compression and stiffens those in tension, and (K + λ K_G) φ = 0 gives the load factors         λ: the case's loads times λ are the critical (bifurcation) loads, φ the buckling mode.         λ > 1 is the safety factor against buckling of the loads as given; λ < 1 means they         already exceed it. Linear buckling takes the deformation before buckling as small and         ignores imperfections and plasticity: real structures buckle at or below λ. A case whose         members are all in tension has no positive λ (said so, exit 0). The --buckling-modes         lowest (default 1) are printed with the anchors' motion in each mode (largest node         translation 1).\n\n\
        Example: screwkit structure graphs/portal-frame.toml --modes 4 --json"
    )]
    Structure(StructureArgs),
    /// Check a paper's printed numbers against screwkit's computations (papers/NAME/paper.toml).
    #[command(
        long_about = "Check a paper's printed numbers against screwkit's computations, by rule.\n\n\
        A paper is data: DIR/paper.toml (or the FILE given) lists [paper] (title, citation), \
        [[study]] computations run once each (task mobility, solve, simulate or structure on a \
        graph file, with optional --param-like params), [[claim]]s (each printed number with its source, \
        quantity, unit, and `ours`, an expression over the studies' results, or `needs`, what the \
        paper omits) and [[check]]s (printed numbers that must agree with each other).\n\n\
        Example:\n  \
        [paper]\n  \
        title = \"A new mechanism\"\n  \
        citation = \"G. T. Bennett, Engineering 76 (1903) 777-778\"\n\n  \
        [[study]]\n  \
        id = \"bennett\"\n  \
        graph = \"../../graphs/bennett.toml\"   # relative to paper.toml\n  \
        task = \"mobility\"\n\n  \
        [[claim]]\n  \
        id = \"bennett.mobility\"\n  \
        source = \"Bennett 1903\"\n  \
        quantity = \"degrees of freedom of the skew 4R loop\"\n  \
        paper = \"1\"                        # exactly as printed: its digits set the tolerance\n  \
        unit = \"-\"\n  \
        ours = \"bennett.mobility\"\n  \
        tolerance = \"exact\"\n\n\
        Paths follow the tasks' JSON: STUDY.mobility, STUDY.joints.J.q, STUDY.points.P.position.0, \
        STUDY.bodies.B.angular_velocity; a simulate study gives series (STUDY.t, \
        STUDY.joints.J.q, STUDY.points.P.velocity) reduced by max, min, mean (time average), first, \
        last; a task = \"structure\" study (set = {…} as solve, modes = K, default 6) gives \
        STUDY.mass, STUDY.mechanism_modes, STUDY.self_stress_states, \
        STUDY.cases.CASE.max_displacement, STUDY.cases.CASE.anchors.P.displacement, \
        STUDY.modes.0.frequency (as `screwkit structure --json`); norm(v) is a vector's length. Expressions are the graph files' (numbers, + - * / ^, \
        sin cos tan asin acos atan atan2 sqrt abs, pi, deg). Study values take units: \
        \"90 deg\", \"1 rad\", \"20 mm\".\n\n\
        Units of claims: - % m cm mm km rad deg s ms min m/s mm/s m/s^2 mm/s^2 rad/s deg/s rpm \
        rad/s^2 deg/s^2 Hz N kN Pa kPa MPa GPa kg g m^2 mm^2 m^3 kg/m g/m unstated. Ours is SI \
        and is converted to the printed \
        unit. Tolerance: \"printed\" (default: half a unit in the last printed digit, so \"15.3\" \
        allows ±0.05), \"exact\", { rel = 0.05 }, { abs = 0.005 } (in the printed unit).\n\n\
        Verdicts: reproduced (ours within the tolerance), inconsistent (outside it, or named by a \
        check whose printed numbers have no value within all their tolerances), not-reproducible \
        (the claim `needs` what the paper omits). Reasons are generated: ours, printed, deviation, \
        tolerance, then the note.\n\n\
        Beyond that (docs/claims.md): task = \"measure\" with measurement = \"tsdam.geometry\" \
        or \"tsdam.deployment\" (quantities no generic task expresses); readings = [{ reading = \
        \"…\", ours | at_least | at_most = \"…\", informative = true }] for a paper that can be \
        read two ways (reproduced only if every judged reading agrees, inconsistent only if every \
        one contradicts); statement = \"…\" with holds = \"A <= B\"; [[check]] holds = \"a <= b\" \
        between printed numbers; [[table]] file = \"t.csv\" with [[table.claim]] templates for a \
        printed table; [[conclusion]] text and the claims it rests on. The TSDAM paper uses them \
        all: papers/tsdam.\n\n\
        Writes audit.csv (id,source,quantity,paper,ours,unit,verdict,reason; one row per claim \
        in file order) and index.html into --out (default reports/NAME/, NAME the paper's \
        directory).\n\n\
        Exit status: 0 whatever the verdicts (findings are results); 2 for a bad file, at \
        file:line:column (an unknown field, study, task, unit, a path the task's result does not \
        have, a claim with neither ours nor needs); 1 when a study cannot be computed (naming \
        it).\n\n\
        Example: screwkit validate papers/classic-linkages --out /tmp/classic"
    )]
    Validate(ValidateArgs),
    /// Read a URDF or MJCF model and write the equivalent graph file (TOML).
    #[command(
        long_about = "Read a robot or simulation model and write the equivalent graph file \
        (TOML), which every command reads: a URDF (.urdf) with its loops in a closure file \
        (--closures C.toml: [[closure]] tables with id, kind, bodies, at, axis; [[point]] and \
        [input] too), or an MJCF (.xml) with its loops as <equality><connect> and <weld>. \
        Every command also takes the model itself (`screwkit mobility robot.urdf --closures \
        C.toml`); import shows what screwkit reads from it. Geometry is composed into world \
        coordinates at the reference configuration (every joint value zero, MuJoCo's qpos0); \
        welds (URDF fixed joints, MJCF bodies without joints and <weld>s) make one body. What \
        cannot be used (floating, planar and free joints, mimic, <include>, joint equalities) \
        is refused with its file:line:column (exit 2); what is left out is listed on stderr. \
        The reference is docs/import.md.\n\n\
        Example: screwkit import graphs/interop/four-bar-connect.xml --out four-bar.toml"
    )]
    Import(ImportArgs),
    /// How manufacturing errors in the params scatter the points: first-order covariance.
    #[command(
        long_about = "How manufacturing errors in the design params scatter the points, at \
        one configuration.\n\n\
        Each --sigma NAME=VALUE makes the [params] entry NAME an independent normal error of \
        standard deviation VALUE (with its unit: `0.1mm`, `0.05deg`); params whose expressions \
        use it follow it. The configuration is the one `solve` reaches with the same --set \
        (the inputs held at those values). For each point (every point of the file, or those \
        named by --point) it prints the nominal position and, to first order, the position's \
        covariance Σ = Σ_k σ_k² s_k s_kᵀ from the exact design sensitivities s_k = ∂x/∂p_k (dual \
        numbers, as `solve --sensitivity`): the standard deviation along x, y, z, the rms \
        distance √trace Σ, and each param's one-σ displacement.\n\n\
        --samples N adds a Monte Carlo beside it: N designs drawn from the errors (sample i of \
        --seed S is the same however the run is split), each re-solved with the inputs held, \
        and their sample mean and covariance. For small σ the two agree within the sampling \
        error (the standard deviation's relative error is about 1/√(2N)); where they do not, the \
        response is nonlinear over ±σ. A param the mechanism cannot follow at first order (one \
        that breaks Bennett's condition) is refused, as by `solve --sensitivity`.\n\n\
        Example: screwkit tolerance graphs/four-bar.toml --set O2=90deg --sigma L2=0.1mm \
        --sigma L3=0.1mm --point P\n  \
        screwkit tolerance graphs/four-bar.toml --set O2=90deg --sigma L2=0.1mm --samples 2000 --json"
    )]
    Tolerance(ToleranceArgs),
    /// Time mobility, position, motion and a trajectory step of your mechanism as it grows.
    #[command(
        long_about = "Time mobility, position, motion and a trajectory step of FILE at each value \
        of one varied param (a module count, a cell count), to see how screwkit scales on your \
        own mechanism: a table on stdout, a CSV with --csv, an HTML page with a log-log chart \
        with --report, and the NumPy peer of benches/peers/ on the same configurations beside \
        it when its environment is installed.\n\n\
        What is timed (loading the file, the topology and the preparation of each task are \
        not):\n  \
        mobility  the rank decision of the loop-closure screw matrix at the reference, as \
        `screwkit mobility` takes it (dense SVD, or the sparse iteration on large mechanisms)\n  \
        position  one Newton corrector from the reference with every input moved by \
        --increment (default 0.01 rad, a slide 1 mm), on the sparse solver, whose symbolic \
        analysis is built once beforehand as every later solve reuses it\n  \
        motion    velocity and acceleration of every joint at that solved configuration\n  \
        step      one time step of a driven quintic motion of the first input (--steps steps \
        of 1 ms, 0.03 increments each on average, what `screwkit simulate` computes per \
        sample: a Taylor-predicted position, \
        velocity and acceleration of every joint, body and point); the run's time divided by \
        its steps\n\
        These are the tasks of benches/solver.rs, from the same library code.\n\n\
        How: per configuration and task, one untimed warm-up, then up to --repeats timed runs \
        (default 5); no new run starts once the runs so far, the warm-up included, have taken \
        --budget seconds (default 10), so a huge size does not run for hours: it gets one or \
        two runs. A warm-up that alone takes the budget is the one run, marked cold (it \
        includes first-run costs). One thread, configurations one after the other.\n\n\
        Reading the figures: min, median and max of the runs; min/joint is the fastest run \
        divided by the joints — flat across sizes where a task scales as O(n), growing where it \
        does worse. The fastest run is the least disturbed by other work: on a shared machine \
        timings are noisy (compare min with median; run again when the machine is quiet), \
        and only their ratios across sizes, on one machine in one run, mean much.\n\n\
        --vary NAME=RANGE takes `screwkit sweep`'s syntax (FROM..TO whole numbers, \
        FROM..TO:COUNT, FROM..TO/STEP, V1,V2,…); for a log-log chart give sizes spread by \
        factors: `units=4,8,16,32,64`. Without --vary the file is timed as it is.\n\n\
        Output: the table has one row per configuration × task × implementation: the varied \
        param, joints, freedoms, loops, task, by (screwkit or numpy), runs, min, median, max, \
        min/joint, and the mobility, the peer's agreement or the error. --csv F writes the same \
        rows as CSV (columns param:NAME, joints, freedoms, loops, task, implementation, runs, \
        min_s, median_s, mean_s, max_s, min_per_joint_s, mobility, agreement, status, note; \
        seconds; docs/bench.md); --json prints them as one JSON object instead of the table; \
        --report DIR writes DIR/index.html with the chart (fastest run against joints, both \
        log scales, an O(n) reference line of slope 1) and bench.csv. Progress goes to stderr.\n\n\
        Peers: --peers auto (default) runs benches/peers/numpy_peer.py (screwkit's algorithm \
        in NumPy/SciPy) with benches/peers/.venv/bin/python when it exists, or with --python \
        PATH, on each configuration's exported model (`screwkit export --json`): its \
        mobility, position and trajectory1000 (per step: divided by 1000) beside screwkit's \
        mobility, position and step, with agreement (the same mobility; points within 1e-6 m \
        of screwkit's solve). Without the environment one line says how to install it \
        (benches/peers/run --help) and the run goes on; --peers off never runs it. The peer \
        is stopped after 60 s + 20 × --budget per configuration.\n\n\
        Exit status: 0 every row timed; 1 a task failed on some configuration (every row is \
        still written, the failed ones say why); 2 bad usage or input (a malformed --vary, a \
        param the file does not have, an unknown task, a task that drives an input on a \
        mechanism without one) — nothing is timed then.\n\n\
        Examples:\n  \
        screwkit bench graphs/tsdam-ring.toml --vary units=4,8,16,32 --csv ring.csv --report bench-ring\n  \
        screwkit bench graphs/lazy-tongs.toml --vary n=10,100,1000 --task position,step\n  \
        screwkit bench graphs/bennett.toml --task mobility --repeats 20"
    )]
    Bench(BenchArgs),
}
