//! Typed errors of the fuzz harness itself (seeds that cannot be read, a worker that died).

use std::path::PathBuf;

/// What can go wrong running a campaign (findings are not errors: see `Finding`).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FuzzError {
    /// A seed file could not be read.
    #[error("cannot read seed {path}: {source}")]
    Seed {
        /// The seed file.
        path: PathBuf,
        /// Operating-system error.
        source: std::io::Error,
    },
    /// A bad campaign parameter.
    #[error("{name}: {message}")]
    Config {
        /// Parameter.
        name: String,
        /// What is wrong and what would be right.
        message: String,
    },
    /// The worker thread could not be started or died outside an input.
    #[error("fuzz worker: {0}")]
    Worker(String),
}
