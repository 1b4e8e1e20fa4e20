//! The articulated-body algorithm (algorithm/aba.rs) against the CRBA + tree-sparse LᵀDL
//! forward dynamics (algorithm/forward_dynamics.rs, itself checked against Pinocchio's
//! `aba` by tests/test_pinocchio_*agreement.py) on random chains and random trees, in
//! f64 and through the symbolic graph; and the operation counts of both on real robots
//! (the figures docs/codegen.md quotes for the choice of FD algorithm).

mod algorithm_support;

use algorithm_support::*;
use codegen::algorithm::{
    articulated_body_forward_dynamics, forward_dynamics, inverse_dynamics, ChainModel,
    Configuration,
};
use codegen::derive::{derive_symbolic, forward_dynamics_choice};
use symbolic::{with_graph, Expr, Graph};
use urdf_model::{parse_urdf, Chain, ChainOptions, FrameOption};

#[test]
fn aba_equals_the_mass_matrix_factorisation_on_random_chains_and_trees() {
    let mut rng = Rng::new(0xABA);
    let mut worst = 0.0_f64;
    let mut worst_id = 0.0_f64;
    for case in 0..60 {
        let dof = 1 + case % 12;
        let chain = if case % 2 == 0 {
            random_chain(&mut rng, dof)
        } else {
            random_tree(&mut rng, dof)
        };
        let model = ChainModel::<f64>::new(&chain);
        for _ in 0..5 {
            let q = rng.vec(dof, -3.0, 3.0);
            let dq = rng.vec(dof, -2.0, 2.0);
            let tau = rng.vec(dof, -20.0, 20.0);
            let gravity = [rng.range(-10.0, 10.0), 0.0, rng.range(-10.0, 10.0)];
            let config = Configuration::new(&model, &q).expect("lengths");
            let aba =
                articulated_body_forward_dynamics(&config, &dq, &tau, gravity).expect("lengths");
            let ltdl = forward_dynamics(&config, &dq, &tau, gravity).expect("lengths");
            worst = worst.max(relative_difference(&aba, &ltdl));
            // And the equation of motion: ID(q, q̇, ABA(q, q̇, τ)) = τ.
            let tau_back = inverse_dynamics(&config, &dq, &aba, gravity).expect("lengths");
            let id_error = relative_difference(&tau_back, &tau);
            assert!(id_error < 1e-10, "ID∘ABA ≠ id on {dof} DOF");
            worst_id = worst_id.max(id_error);
        }
    }
    println!(
        "ABA vs LᵀDL, 300 random states: worst relative difference {worst:.2e}; \
         ID(ABA(τ)) vs τ {worst_id:.2e}"
    );
    // docs/codegen.md quotes both figures; each is held within 10×.
    assert!(worst < 1.4e-12, "ABA vs LᵀDL: {worst:.2e}");
    assert!(worst_id < 3.9e-13, "ID∘ABA: {worst_id:.2e}");
}

#[test]
fn symbolic_aba_evaluates_to_the_numeric_one() {
    let mut rng = Rng::new(7);
    let chain = random_tree(&mut rng, 6);
    let mut graph = Graph::new();
    let q: Vec<Expr> = (0..6).map(|i| graph.variable(&format!("q{i}"))).collect();
    let dq: Vec<Expr> = (0..6).map(|i| graph.variable(&format!("dq{i}"))).collect();
    let tau: Vec<Expr> = (0..6).map(|i| graph.variable(&format!("tau{i}"))).collect();
    let gravity = [0.0, 0.0, -9.81];
    let symbolic = with_graph(&mut graph, || {
        let model = ChainModel::<Expr>::new(&chain);
        let config = Configuration::new(&model, &q).expect("lengths");
        articulated_body_forward_dynamics(&config, &dq, &tau, gravity).expect("lengths")
    });
    let (qv, dqv, tauv) = (
        rng.vec(6, -3.0, 3.0),
        rng.vec(6, -2.0, 2.0),
        rng.vec(6, -9.0, 9.0),
    );
    let values: Vec<(Expr, f64)> = q
        .iter()
        .zip(&qv)
        .chain(dq.iter().zip(&dqv))
        .chain(tau.iter().zip(&tauv))
        .map(|(&e, &v)| (e, v))
        .collect();
    let evaluated = graph.eval(&symbolic, &values).expect("bound");
    let model = ChainModel::<f64>::new(&chain);
    let config = Configuration::new(&model, &qv).expect("lengths");
    let numeric =
        articulated_body_forward_dynamics(&config, &dqv, &tauv, gravity).expect("lengths");
    assert!(relative_difference(&evaluated, &numeric) < 1e-12);
}

fn robot_chain(path: &str, tip: Option<&str>, frames: &[&str]) -> Option<Chain> {
    let dir = match std::env::var_os("EXAMPLE_ROBOT_DATA_DIR") {
        Some(dir) => std::path::PathBuf::from(dir),
        None if std::env::var("ALLOW_MISSING_EXAMPLE_ROBOT_DATA").is_ok_and(|v| v == "1") => {
            return None
        }
        None => panic!("EXAMPLE_ROBOT_DATA_DIR is unset (or ALLOW_MISSING_EXAMPLE_ROBOT_DATA=1)"),
    };
    let text = std::fs::read_to_string(dir.join(path)).unwrap_or_else(|e| panic!("{path}: {e}"));
    let options = ChainOptions {
        tip: tip.map(str::to_owned),
        frames: frames
            .iter()
            .map(|f| FrameOption {
                link: (*f).to_owned(),
                tool: None,
            })
            .collect(),
        ..ChainOptions::default()
    };
    let urdf = parse_urdf(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
    Some(
        urdf.tree(&options)
            .unwrap_or_else(|e| panic!("{path}: {e}"))
            .0,
    )
}

#[test]
fn forward_dynamics_takes_the_cheaper_algorithm_on_real_robots() {
    let robots = [
        (
            "panda",
            "panda_description/urdf/panda.urdf",
            Some("panda_link8"),
            "panda_link8",
        ),
        (
            "baxter",
            "baxter_description/urdf/baxter.urdf",
            None,
            "left_gripper",
        ),
        (
            "tiago",
            "tiago_description/robots/tiago_no_hand.urdf",
            None,
            "arm_tool_link",
        ),
        (
            "icub",
            "icub_description/robots/icub_reduced.urdf",
            None,
            "l_hand_dh_frame",
        ),
        (
            "talos_reduced",
            "talos_data/robots/talos_reduced.urdf",
            None,
            "left_sole_link",
        ),
        (
            "talos_full",
            "talos_data/robots/talos_full_v2.urdf",
            None,
            "left_sole_link",
        ),
    ];
    for (name, path, tip, frame) in robots {
        let frames: &[&str] = if tip.is_some() { &[] } else { &[frame] };
        let Some(chain) = robot_chain(path, tip, frames) else {
            return;
        };
        let (choice, ltdl, aba) = forward_dynamics_choice(&chain, [0.0, 0.0, -9.81]);
        println!(
            "{name} ({} DOF): FD by CRBA + LTDL {ltdl} ops, by ABA {aba} ops: {choice}",
            chain.dof()
        );
        assert!(ltdl > 0 && aba > 0);
        assert_eq!(choice, if aba < ltdl { "aba" } else { "crba+ltdl" });
        // The emitted FD is the chosen one: its graph schedules to min(ltdl, aba).
        let (graph, exprs) = derive_symbolic(&chain, [0.0, 0.0, -9.81]);
        let emitted = graph.schedule(&exprs.forward_dynamics).op_count().total;
        assert_eq!(emitted, ltdl.min(aba), "{name}");
    }
}

#[test]
fn long_chains_take_aba() {
    // LᵀDL needs M, O(n²) entries on a serial chain; ABA is O(n): from some length on,
    // ABA is emitted (chain12 is compared with Pinocchio's aba by
    // tests/test_pinocchio_agreement.py).
    for n in [6usize, 12, 20, 30] {
        let urdf = parse_urdf(&urdf_model::spatial_chain_urdf(n)).expect("parses");
        let chain = urdf.tree(&ChainOptions::default()).expect("chain").0;
        let (choice, ltdl, aba) = forward_dynamics_choice(&chain, [0.0, 0.0, -9.81]);
        println!("spatial chain {n} DOF: FD by CRBA + LTDL {ltdl} ops, by ABA {aba} ops: {choice}");
        if n == 30 {
            assert_eq!(choice, "aba", "{ltdl} vs {aba}");
        }
    }
}
