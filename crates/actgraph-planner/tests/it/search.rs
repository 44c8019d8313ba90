//! `SearchGraph::dijkstra` against petgraph's own Dijkstra on random graphs.

use actgraph_builder::{ActionGraph, Edge, EdgeKind, Node, NodeKind};
use actgraph_geometry::Point;
use actgraph_planner::SearchGraph;
use petgraph::graph::UnGraph;
use proptest::prelude::*;

fn random_graph(n: usize, edges: &[(usize, usize, f64)]) -> ActionGraph {
    let mut g = ActionGraph::default();
    for i in 0..n {
        g.nodes.push(Node {
            position: Point::new(i as f64, 0.0),
            layer: 0,
            kind: NodeKind::Gvd,
            collides: false,
        });
    }
    for &(a, b, c) in edges {
        g.edges.push(Edge {
            from: (a % n) as u32,
            to: (b % n) as u32,
            cost: c,
            kind: EdgeKind::Shortcut,
            action: "movement".into(),
            target: None,
            undirected: true,
            reliability: None,
            objects: None,
        });
    }
    g
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn dijkstra_matches_petgraph(n in 2usize..60, edges in prop::collection::vec((0usize..60, 0usize..60, 0.01f64..10.0), 0..200)) {
        let g = random_graph(n, &edges);
        let ours = SearchGraph::new(&g).dijkstra(0);
        let mut pg = UnGraph::<(), f64>::new_undirected();
        let idx: Vec<_> = (0..n).map(|_| pg.add_node(())).collect();
        for e in &g.edges {
            pg.add_edge(idx[e.from as usize], idx[e.to as usize], e.cost);
        }
        let theirs = petgraph::algo::dijkstra(&pg, idx[0], None, |e| *e.weight());
        for (i, node) in idx.iter().enumerate() {
            match theirs.get(node) {
                Some(&d) => prop_assert!((ours.cost(i as u32) - d).abs() < 1e-9, "node {i}: {} vs {d}", ours.cost(i as u32)),
                None => prop_assert!(ours.cost(i as u32).is_infinite()),
            }
            // the reconstructed path sums to the cost
            if let Some(path) = ours.edges_to(&g, i as u32) {
                let sum: f64 = path.iter().map(|(e, _, _)| g.edges[*e as usize].cost).sum();
                prop_assert!((sum - ours.cost(i as u32)).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn directed_edges_are_one_way() {
    let mut g = random_graph(3, &[(0, 1, 1.0)]);
    g.edges.push(Edge {
        from: 2,
        to: 1,
        cost: 0.5,
        kind: EdgeKind::Action,
        action: "speech1".into(),
        target: Some("person1".into()),
        undirected: false,
        reliability: None,
        objects: None,
    });
    let sp = SearchGraph::new(&g).dijkstra(0);
    assert_eq!(sp.cost(1), 1.0);
    assert!(sp.cost(2).is_infinite(), "the action edge must not be walked backwards");
}
