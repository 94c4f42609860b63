use super::*;
use crate::MobilityAnalysis;
use screwkit_test_support::graphs::read_graph;

fn request(vary: Option<&str>, tasks: &[&str]) -> Request {
    Request {
        vary: vary.map(String::from),
        params: Vec::new(),
        tasks: tasks.iter().map(|t| t.to_string()).collect(),
        repeats: 2,
        budget_s: 5.0,
        input: Vec::new(),
        steps: 3,
        increment: None,
    }
}

fn plan(file: &str, r: &Request) -> Result<Plan, Error> {
    r.plan(|| Ok(Source::new(file, read_graph(file))))
}

#[test]
fn every_task_of_every_size_is_a_row_with_positive_times_and_the_mobility_of_the_command() {
    let p = plan("lazy-tongs.toml", &request(Some("n=2,4"), &[])).unwrap();
    let mut seen = Vec::new();
    let configs = p.run(|at| seen.push((at.index, at.task)), None);
    assert_eq!(seen.len(), 2 * 4, "told before every task of every size");
    let bench = Bench {
        plan: &p,
        configs: &configs,
    };
    let rows = bench.rows();
    assert_eq!(rows.len(), 2 * 4);
    for r in &rows {
        assert_eq!(r.status, "ok", "{r:?}");
        assert!(r.min_s.unwrap() > 0.0, "{r:?}");
        assert!(r.min_s <= r.median_s && r.median_s <= r.max_s, "{r:?}");
        assert!((1..=2).contains(&r.runs.unwrap()));
    }
    for (n, r) in [(2, &rows[0]), (4, &rows[4])] {
        assert_eq!(r.task, "mobility");
        assert_eq!(r.joints, Some(3 * n + 1), "lazy tongs: 3n + 1 joints");
        assert_eq!(r.loops, Some(n));
        let m = resolve(
            &p.source,
            &[ParamOverride {
                name: "n".into(),
                value: n.to_string(),
            }],
        )
        .unwrap();
        let command = MobilityAnalysis::at_reference(&m, 1e-9, &p.source).unwrap();
        assert_eq!(r.mobility, Some(command.mobility.mobility));
    }
    let csv = bench.csv();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "param:n,joints,freedoms,loops,task,implementation,runs,min_s,median_s,mean_s,max_s,min_per_joint_s,mobility,agreement,status,note"
    );
    assert_eq!(lines.count(), 8);
    let chart = bench.chart();
    assert_eq!(chart.series.len(), 4);
    let [(x0, y0), (x1, y1)] = chart.reference.unwrap();
    assert_eq!((x0, x1), (7.0, 13.0));
    assert!((y1 / y0 - x1 / x0).abs() < 1e-12, "slope 1 on log axes");
    assert!(bench.summary(1.0).is_ok());
    assert!(bench.table().contains("mobility 1"), "{}", bench.table());
}

#[test]
fn bad_requests_are_refused_before_anything_runs() {
    let msg = |file: &str, r: Request| match plan(file, &r) {
        Ok(_) => panic!("{file} {r:?} should be refused"),
        Err(e) => e.to_string(),
    };
    assert!(msg("lazy-tongs.toml", request(Some("n=4..x"), &[])).contains("`--vary n=4..x`"));
    let e = msg("lazy-tongs.toml", request(Some("units=4,6"), &[]));
    assert!(e.contains("the file has no param `units`"), "{e}");
    let e = msg("lazy-tongs.toml", request(None, &["mobility,speed"]));
    assert!(e.contains("there is no task `speed`"), "{e}");
    // spatial-4r-generic.toml has no [input]: mobility alone is fine, the others need one.
    let e = msg("spatial-4r-generic.toml", request(None, &[]));
    assert!(e.contains("drives an input"), "{e}");
    assert!(plan("spatial-4r-generic.toml", &request(None, &["mobility"])).is_ok());
    let mut r = request(None, &[]);
    r.repeats = 0;
    assert!(msg("lazy-tongs.toml", r).contains("--repeats 0"));
}

#[test]
fn the_peer_is_asked_for_its_tasks_and_its_answer_joins_the_rows() {
    let p = plan(
        "lazy-tongs.toml",
        &request(None, &["mobility", "position", "motion"]),
    )
    .unwrap();
    let mut calls = Vec::new();
    let mut runner = |call: &PeerCall| -> Result<String, String> {
        calls.push(call.clone());
        // Mobility right; the point far off.
        Ok(r#"{"linear_algebra": "fake", "mobility": {"mobility": 1, "mean_s": 0.002, "min_s": 0.001, "reps": 3},
              "position": {"points": {"tip#5": [9, 9, 9]}, "mean_s": 0.02, "min_s": 0.01, "reps": 4}}"#
            .to_string())
    };
    let configs = p.run(|_| {}, Some(&mut runner));
    assert_eq!(calls.len(), 1);
    assert_eq!(calls[0].args[..3], ["-", "--tasks", "mobility,position"]);
    let model: Value = serde_json::from_str(&calls[0].stdin).unwrap();
    assert_eq!(model["inputs"][0], "S", "the bench's input, as exported");
    let bench = Bench {
        plan: &p,
        configs: &configs,
    };
    let rows = bench.rows();
    let peer: Vec<&output::Row> = rows
        .iter()
        .filter(|r| r.implementation == "numpy")
        .collect();
    assert_eq!(peer.len(), 2);
    assert_eq!((peer[0].min_s, peer[0].runs), (Some(0.001), Some(3)));
    assert_eq!(
        peer[0].agreement.as_deref(),
        Some("yes (mobility 1, screwkit 1)")
    );
    assert!(
        peer[1].agreement.as_deref().unwrap().starts_with("NO ("),
        "{:?}",
        peer[1]
    );
    // A peer that fails is one note, and screwkit's rows stay.
    let mut failing = |_: &PeerCall| -> Result<String, String> { Err("exit status 1".into()) };
    let configs = p.run(|_| {}, Some(&mut failing));
    assert_eq!(configs[0].peer_note.as_deref(), Some("exit status 1"));
    assert_eq!(configs[0].timed.len(), 3);
}
use serde_json::Value;
