//! Command-line arguments.

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Plan what a service robot does, in which order and where.
#[derive(Debug, Parser)]
#[command(name = "actgraph", version, about)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Build the action graph (all layers) and plan; print every strategy and the best.
    Plan {
        /// The scene file (JSON or YAML).
        scene: PathBuf,
        /// Which method (the dissertation's comparison methods).
        #[arg(long, value_enum, default_value_t = MethodArg::Full)]
        method: MethodArg,
        /// Print the contract's JSON report instead of text.
        #[arg(long)]
        json: bool,
        /// Draw one panel per layer, each with its own strategy, action edges and the best strategy marked, as SVG.
        #[arg(long, value_name = "FILE")]
        svg: Option<PathBuf>,
        /// How the SVG arranges its panels.
        #[arg(long, value_enum, value_name = "L", default_value_t = LayoutArg::Grid)]
        layout: LayoutArg,
        /// Do not shorten movement runs by line of sight.
        #[arg(long)]
        no_shorten: bool,
        /// Plan many queries on the map prepared once: a JSON Lines file, one {"start", "goal", "changes"} a line; prints one JSON report a line.
        #[arg(long, value_name = "FILE.jsonl")]
        queries: Option<PathBuf>,
        /// Reuse the movement graph saved by `graph --save` instead of building it (checked against the scene).
        #[arg(long, value_name = "FILE")]
        graph: Option<PathBuf>,
        /// Refine the best strategy's execution positions (Clarabel SCP); report each action step before and after.
        #[arg(long)]
        refine: bool,
        /// Raise (or lower) a resource limit, NAME=VALUE (repeatable; names: max_grid_cells, max_objects, max_map_pixels, max_world_states, max_graph_nodes).
        #[arg(long = "limit", value_name = "NAME=VALUE")]
        limit: Vec<String>,
        #[command(flatten)]
        search: SearchArgs,
    },
    /// Build and describe / draw the action graph only.
    Graph {
        /// The scene file (JSON or YAML).
        scene: PathBuf,
        /// Which method's graph.
        #[arg(long, value_enum, default_value_t = MethodArg::Full)]
        method: MethodArg,
        /// Print the graph as JSON (counts, layers, nodes, edges).
        #[arg(long)]
        json: bool,
        /// Draw the graph (obstacles, objects by label, nodes, edges, path) as SVG.
        #[arg(long, value_name = "FILE")]
        svg: Option<PathBuf>,
        /// Save the movement graph (versioned, with the map's hash) for `plan --graph`.
        #[arg(long, value_name = "FILE")]
        save: Option<PathBuf>,
        /// Raise (or lower) a resource limit, NAME=VALUE (repeatable; names: max_grid_cells, max_objects, max_map_pixels, max_world_states, max_graph_nodes).
        #[arg(long = "limit", value_name = "NAME=VALUE")]
        limit: Vec<String>,
        #[command(flatten)]
        search: SearchArgs,
    },
    /// List the linked plugins.
    Plugins,
    /// Compute the multimodal potential field (eq. 4.11); print its minimum.
    Field {
        /// The scene file (JSON or YAML).
        scene: PathBuf,
        /// Print the contract's JSON report instead of text.
        #[arg(long)]
        json: bool,
        /// Draw the field as a PNG heat map (obstacles, people, minimum).
        #[arg(long, value_name = "FILE")]
        png: Option<PathBuf>,
        /// Instead of the scene's field: the field of this knowledge action's action model around its target, with its candidate execution positions.
        #[arg(long, value_name = "LABEL")]
        action: Option<String>,
        /// With --action: the target object (default: the one person the goal relations name, or the scene's only person).
        #[arg(long, value_name = "ID", requires = "action")]
        target: Option<String>,
        /// Raise (or lower) a resource limit, NAME=VALUE (repeatable; names: max_grid_cells, max_objects, max_map_pixels, max_world_states, max_graph_nodes).
        #[arg(long = "limit", value_name = "NAME=VALUE")]
        limit: Vec<String>,
    },
    /// Run the approaching-people loop in simulation; print the trajectory summary.
    Approach {
        /// The scene file (JSON or YAML).
        scene: PathBuf,
        /// Print the contract's JSON report instead of text.
        #[arg(long)]
        json: bool,
        /// Draw the trajectory and the reliability over time as SVG.
        #[arg(long, value_name = "FILE")]
        svg: Option<PathBuf>,
        /// Draw the trajectory and the reliability over time as PNG.
        #[arg(long, value_name = "FILE")]
        png: Option<PathBuf>,
        /// Record the run as Foxglove MCAP: robot pose at 10 Hz, people, field and held reliabilities at 5 Hz.
        #[arg(long, value_name = "FILE")]
        mcap: Option<PathBuf>,
        /// Seed of the simulated perception noise (default: the HRI knowledge's).
        #[arg(long)]
        seed: Option<u64>,
        /// Raise (or lower) a resource limit, NAME=VALUE (repeatable; names: max_grid_cells, max_objects, max_map_pixels, max_world_states, max_graph_nodes).
        #[arg(long = "limit", value_name = "NAME=VALUE")]
        limit: Vec<String>,
    },
    /// Export the graph, the plan or the knowledge for the robot's stack (Nav2 route graph, Foxglove MCAP, PDDL).
    Export {
        /// The scene file (JSON or YAML).
        scene: PathBuf,
        /// The format: nav2-route (GeoJSON), mcap (Foxglove), pddl (a folder with domain.pddl and problem.pddl).
        #[arg(long, value_enum)]
        format: ExportFormat,
        /// The output file (for pddl: the folder).
        #[arg(short = 'o', long = "output", value_name = "PATH")]
        output: PathBuf,
        /// nav2-route: only the best strategy's route, with its operations.
        #[arg(long)]
        plan: bool,
        /// Which method's graph and plan.
        #[arg(long, value_enum, default_value_t = MethodArg::Full)]
        method: MethodArg,
        /// Raise (or lower) a resource limit, NAME=VALUE (repeatable; names: max_grid_cells, max_objects, max_map_pixels, max_world_states, max_graph_nodes).
        #[arg(long = "limit", value_name = "NAME=VALUE")]
        limit: Vec<String>,
        #[command(flatten)]
        search: SearchArgs,
    },
    /// Fit a reliability model's constants to measured rows d,phi_deg,reliability.
    FitModel {
        /// The measurements (CSV: d, phi in degrees, reliability; a header line is allowed).
        measurements: PathBuf,
        /// The registered model to fit (image, voice, expression).
        #[arg(long)]
        model: String,
        /// The model's starting parameters as a JSON object (the knowledge's `params`).
        #[arg(long, value_name = "JSON")]
        params: Option<String>,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
        /// Plot data and fit as PNG.
        #[arg(long, value_name = "FILE")]
        png: Option<PathBuf>,
    },
}

/// Export formats (`export --format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ExportFormat {
    /// A Nav2 Route Server graph (GeoJSON), action edges with operations.
    Nav2Route,
    /// A Foxglove MCAP recording (objects per layer, graph, plan, field, frames).
    Mcap,
    /// A PDDL domain and problem of Chapter 3 knowledge.
    Pddl,
}

/// Panel layouts of `plan --svg` (`--layout`), mirrored from [`actgraph_render::Layout`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum LayoutArg {
    /// Rows of one to three panels, the figure at most 1200 px wide (default).
    Grid,
    /// Every panel in one row at the full scale.
    Row,
}

impl From<LayoutArg> for actgraph_render::Layout {
    fn from(l: LayoutArg) -> Self {
        match l {
            LayoutArg::Grid => Self::Grid,
            LayoutArg::Row => Self::Row,
        }
    }
}

/// Planning methods (`--method`), mirrored from [`actgraph_builder::Method`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum MethodArg {
    /// Prior and posterior layers (the dissertation's Pro.).
    Full,
    /// Movement only (Com. 1.1).
    Geometric,
    /// Actions without geometric feasibility (Com. 1.2).
    Association,
    /// Remove the obstacle on the shortest path, one state (Com. 2.1).
    Namo,
    /// Actions in the prior graph, no posterior layers (Com. 2.2).
    PriorOnly,
}

impl From<MethodArg> for actgraph_builder::Method {
    fn from(m: MethodArg) -> Self {
        use actgraph_builder::Method as M;
        match m {
            MethodArg::Full => M::Full,
            MethodArg::Geometric => M::Geometric,
            MethodArg::Association => M::Association,
            MethodArg::Namo => M::Namo,
            MethodArg::PriorOnly => M::PriorOnly,
        }
    }
}

/// How the world states of Chapter 3 knowledge are searched (`plan`, `graph`).
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct SearchArgs {
    /// World-state search: goal-directed (A* with a lower bound, layers built lazily) or breadth-first (every reachable state, the dissertation's Algorithm 4).
    #[arg(long, value_enum, default_value_t = SearchArg::GoalDirected)]
    pub(crate) search: SearchArg,
    /// Build at most N world states' layers (the same as --limit max_world_states=N; default 20000).
    #[arg(long, value_name = "N")]
    pub(crate) max_world_states: Option<usize>,
    /// Stop the goal-directed search after MS milliseconds.
    #[arg(long, value_name = "MS")]
    pub(crate) time_budget_ms: Option<u64>,
    /// When a budget stops the goal-directed search, return the best plan found so far with its proven lower bound.
    #[arg(long)]
    pub(crate) anytime: bool,
    /// Weight W >= 1 of the goal-directed search's bound (weighted A*): the plan costs at most W times the optimum.
    #[arg(long, value_name = "W", default_value_t = 1.0)]
    pub(crate) weight: f64,
}

/// World-state searches (`--search`), mirrored from [`actgraph_builder::StateSearch`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum SearchArg {
    /// A* over world states and robot positions, lazily (default).
    GoalDirected,
    /// Every reachable world state, level by level.
    BreadthFirst,
}

impl From<SearchArg> for actgraph_builder::StateSearch {
    fn from(s: SearchArg) -> Self {
        match s {
            SearchArg::GoalDirected => Self::GoalDirected,
            SearchArg::BreadthFirst => Self::BreadthFirst,
        }
    }
}
