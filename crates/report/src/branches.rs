//! The "Motion branches" section of the generic report: a mechanism family (a graph file whose
//! module count is a param, as A02's `n`) analysed at count 1, 2, …, its first-order and finite
//! mobility, the branches through the reference configuration and what the analysis cost, with
//! each branch named by the ground joints that turn along it. Renders a
//! [`screwkit_kinematics::BranchStudy`]; computes nothing.

use crate::format::fixed;
use screwkit_kinematics::BranchStudy;
use screwkit_kinematics::NamedBranch;
use serde::Serialize;

/// One row of the table.
#[derive(Serialize)]
pub struct RowView {
    pub count: usize,
    pub freedoms: usize,
    pub first_order: usize,
    pub finite: usize,
    pub branches: usize,
    pub singular: String,
    pub millis: String,
}

fn counts(r: &screwkit_kinematics::CountRow) -> RowView {
    let failed = r.failure.is_some();
    RowView {
        count: r.count,
        freedoms: r.freedoms,
        first_order: r.first_order,
        finite: r.finite,
        branches: r.branches.len(),
        singular: match (&r.failure, r.singular) {
            (Some(f), _) => format!("not analysed: {f}"),
            (None, true) => "singular".to_string(),
            (None, false) => "regular".to_string(),
        },
        millis: if failed {
            String::new()
        } else {
            fixed(r.millis, 1)
        },
    }
}

/// The branches of one count, named.
#[derive(Serialize)]
pub struct NamesView {
    pub count: usize,
    pub names: Vec<String>,
}

/// The section as the template reads it.
#[derive(Serialize)]
pub struct BranchesView {
    pub text: String,
    pub rows: Vec<RowView>,
    pub named: Vec<NamesView>,
    pub note: String,
}

/// At most this many branches named per count (the rest are counted).
const NAMED: usize = 12;

/// "branch 2 (rank deficient along it): O#2, O#3 turn; O0, O#1 stay".
fn branch_name(number: usize, b: &NamedBranch) -> String {
    let mut out = format!("branch {number}");
    let mut what = Vec::new();
    if b.dimension != 1 {
        what.push(format!("dimension {}", b.dimension));
    }
    if b.rank_deficient {
        what.push("rank deficient along it".to_string());
    }
    if !what.is_empty() {
        out.push_str(&format!(" ({})", what.join(", ")));
    }
    let list = |v: &[String]| v.join(", ");
    match (b.turn.is_empty(), b.stay.is_empty()) {
        (true, _) => out.push_str(": no ground joint turns"),
        (false, true) => out.push_str(&format!(": {} turn", list(&b.turn))),
        (false, false) => {
            out.push_str(&format!(": {} turn; {} stay", list(&b.turn), list(&b.stay)))
        }
    }
    out
}

/// The section's view of a study.
pub fn branches_view(study: &BranchStudy) -> BranchesView {
    let at = if study.settings.is_empty() {
        "the file's own params".to_string()
    } else {
        format!("--param {}", study.settings.join(" --param "))
    };
    let text = format!(
        "The file's module count `{}` varied from 1 to {} (at {at}), each mechanism analysed at its \
         reference configuration: the first-order mobility (freedoms − rank), the finite mobility \
         (the dimension of the motion that really passes through it), and the motion branches \
         through it (the components of the second-order tangent cone confirmed by the position \
         solver), each named by the joints on the ground body that turn along it. `solve` and \
         `simulate` take a branch by its number with --branch K.",
        study.param,
        study.rows.len()
    );
    let rows = study.rows.iter().map(counts).collect();
    let named = study
        .rows
        .iter()
        .filter(|r| r.singular)
        .map(|r| {
            let mut names: Vec<String> = (r.branches.iter().enumerate())
                .take(NAMED)
                .map(|(i, b)| branch_name(i + 1, b))
                .collect();
            if r.branches.len() > NAMED {
                names.push(format!("and {} more", r.branches.len() - NAMED));
            }
            NamesView {
                count: r.count,
                names,
            }
        })
        .collect();
    BranchesView {
        text,
        rows,
        named,
        note: "The cost is the wall time of one analysis (model, forms, cone search, confirmation \
               by stepping) in the build that wrote this report; it varies from run to run."
            .to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_branch_is_named_by_what_turns_and_what_stays() {
        let b = NamedBranch {
            dimension: 1,
            rank_deficient: true,
            turn: vec!["O#2".into(), "O#3".into()],
            stay: vec!["O0".into(), "O#1".into()],
        };
        assert_eq!(
            branch_name(3, &b),
            "branch 3 (rank deficient along it): O#2, O#3 turn; O0, O#1 stay"
        );
        let b = NamedBranch {
            dimension: 2,
            rank_deficient: false,
            turn: vec!["O0".into()],
            stay: vec![],
        };
        assert_eq!(branch_name(1, &b), "branch 1 (dimension 2): O0 turn");
    }
}
