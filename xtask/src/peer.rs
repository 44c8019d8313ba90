//! `cargo xtask peer`: side-by-side timings with the Python peer.

use std::path::Path;

/// Arguments of `cargo xtask peer`.
#[derive(Debug, clap::Args)]
pub(crate) struct PeerArgs {
    /// Folder of scenes (default: the peer's generated scaling scenes).
    #[arg(long)]
    pub(crate) scenes: Option<std::path::PathBuf>,
}

pub(crate) fn run(_root: &Path, _args: &PeerArgs) -> anyhow::Result<bool> {
    anyhow::bail!("the peer comparison is being written")
}
