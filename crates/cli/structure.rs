//! `screwkit structure`: the latched mechanism as a 3D frame — statics of every load case, the
//! lowest natural frequencies, the equilibrium-matrix counts (contract: structure.md) and,
//! with --buckling, the critical load factors of one case (docs/structure.md).

use crate::args::{GraphArgs, StructureArgs};
use crate::commands::{kinematics_error, load};
use crate::diagnostics::CliError;
use crate::solve::{assignment, choose_inputs, per_input};
use screwkit_graph::{Mechanism, Source, Topology};
use screwkit_kinematics::Kinematics;
use screwkit_structure::from_mechanism::{BuildError, MechanismStructure, build};
use screwkit_structure::results::{AnalysisError, analyse_with};

/// The structure of a graph file at the configuration `solve` reaches with `set` (shared with
/// `export --opensees`, which must write the very model analysed here).
pub fn analysed_structure(
    graph: &GraphArgs,
    set: &[String],
) -> Result<(Source, Mechanism, MechanismStructure), CliError> {
    let (source, m) = load(graph)?;
    let spec = m.structure.clone().unwrap_or_default();
    let topology = Topology::new(&m);
    let mut k = Kinematics::new(&m, &topology).map_err(|e| kinematics_error(e, &source))?;
    let sets = set
        .iter()
        .map(|s| assignment(s, "--set"))
        .collect::<Result<Vec<_>, _>>()?;
    let q = if sets.is_empty() {
        k.reference()
    } else {
        choose_inputs(&mut k, &[], &sets, &source)?;
        let targets = per_input(&k, &sets, "--set", &source)?;
        k.position(&k.reference(), &targets)
            .map_err(|e| kinematics_error(e, &source))?
            .q
    };
    let s = build(&m, &k, &q, &spec).map_err(|e| match e {
        BuildError::Input(g) => CliError::graph(g, Some(&source)),
        BuildError::Kinematics(e) => kinematics_error(e, &source),
        BuildError::Structure(e) => CliError::compute(format!("{}: {e}", source.name)),
    })?;
    Ok((source, m, s))
}

pub fn structure(a: StructureArgs) -> Result<(), CliError> {
    let (source, m, s) = analysed_structure(&a.graph, &a.set)?;
    if let Some(case) = &a.buckling
        && !s.model.cases.iter().any(|c| &c.name == case)
    {
        let names: Vec<String> = s
            .model
            .cases
            .iter()
            .map(|c| format!("`{}`", c.name))
            .collect();
        return Err(CliError::input(
            format!("{}: --buckling {case}: no such load case", source.name),
            if names.is_empty() {
                "the file has no [[structure.load]]: add a load case to buckle".to_string()
            } else {
                format!("the file's load cases: {}", names.join(", "))
            },
        ));
    }
    let buckling = a.buckling.as_deref().map(|c| (c, a.buckling_modes));
    let result =
        analyse_with(&s, a.modes, buckling, screwkit_structure::Par::Seq).map_err(|e| match e {
            AnalysisError::Mechanism(message) => {
                CliError::compute(format!("{}: {message}", source.name))
            }
            AnalysisError::Structure(e) => CliError::compute(format!("{}: {e}", source.name)),
        })?;
    if a.json {
        let document = screwkit_api::structure::StructureDocument::new(&m.name, &s, &result);
        println!("{}", document.to_json());
    } else {
        print!(
            "{}",
            screwkit_api::structure::structure_text(&m.name, &s, &result)
        );
    }
    // The command ends here: freeing the mechanism, the model and the solutions piece by piece
    // (50,000 joints' expressions on the 2,000-unit ring) took 5 % of its time; the OS takes
    // the memory back at exit in one go.
    std::mem::forget((m, s, result));
    Ok(())
}
