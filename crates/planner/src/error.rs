//! Why a plan could not be made.

use geometry::GeometryError;
use mechanics::MechanicsError;

/// Why a plan could not be made (bad input: exit 2). A plan that finds no grip is not an error:
/// it is a [`Plan`](crate::Plan) with status `no_grasp`.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// The hand lacks, or has a bad, dimension.
    #[error("hand {hand}: `{slot}` {message}")]
    Hand {
        /// The hand's name.
        hand: String,
        /// The slot that is missing or bad.
        slot: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// The object's geometry could not answer a query.
    #[error("geometry: {0}")]
    Geometry(#[from] GeometryError),
    /// A mechanics computation was given parameters it refuses.
    #[error("mechanics: {0}")]
    Mechanics(#[from] MechanicsError),
}

/// Why [`plan_file`](crate::plan_file) failed: the problem did not load (with diagnostics rendered as text), the
/// engine failed, or the plan did.
#[derive(Debug, thiserror::Error)]
pub enum PlanFileError {
    /// The problem file did not load: its diagnostics, rendered like a compiler's.
    #[error("{}", .0.render().trim_end())]
    Load(Box<problem::LoadFailure>),
    /// Inference failed.
    #[error("inference: {0}")]
    Engine(#[from] engine::EngineError),
    /// Planning failed.
    #[error(transparent)]
    Plan(#[from] PlanError),
}
