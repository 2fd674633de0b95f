//! Pipelines created the first time a frame records them.
//!
//! A renderer carries variants most frames never bind (the lighting's unified and compute
//! forms, line passes with other search reaches, edge passes for features a model lacks).
//! Creating them all up front cost about half of the pipeline time at startup on lavapipe;
//! a [`LazyPipeline`] is created by the pass that first binds it, while its frame is
//! recorded (the queue is idle then), and kept for the frames after.

use super::Pipeline;
use crate::device::Device;
use crate::error::Result;
use std::sync::OnceLock;

/// How a [`LazyPipeline`] is made.
type Create = Box<dyn Fn(&Device) -> Result<Pipeline> + Send + Sync>;

/// A pipeline made on first use by `create`, then kept (destroyed with its owner).
pub struct LazyPipeline {
    name: String,
    cell: OnceLock<Pipeline>,
    create: Create,
}

impl LazyPipeline {
    /// A pipeline called `name` that `create` makes when [`LazyPipeline::get`] first needs it.
    pub fn new(
        name: impl Into<String>,
        create: impl Fn(&Device) -> Result<Pipeline> + Send + Sync + 'static,
    ) -> LazyPipeline {
        LazyPipeline {
            name: name.into(),
            cell: OnceLock::new(),
            create: Box::new(create),
        }
    }

    /// The pipeline, made now on `device` if it was not yet.
    pub fn get(&self, device: &Device) -> Result<&Pipeline> {
        if let Some(pipeline) = self.cell.get() {
            return Ok(pipeline);
        }
        let pipeline = (self.create)(device)?;
        Ok(self.cell.get_or_init(|| pipeline))
    }

    /// Whether the pipeline has been made.
    pub fn is_created(&self) -> bool {
        self.cell.get().is_some()
    }
}

impl std::fmt::Debug for LazyPipeline {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LazyPipeline")
            .field("name", &self.name)
            .field("created", &self.is_created())
            .finish()
    }
}
