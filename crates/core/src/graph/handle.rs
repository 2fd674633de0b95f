//! Typed, versioned handles to graph resources.
//!
//! Handles are neither `Copy` nor `Clone`: there is exactly one handle per resource, a read
//! borrows it and a write takes `&mut` and bumps its version. So a pass can never read an
//! older version of a resource than the newest one: a stale read does not compile.

/// Index of a resource in its graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ResourceId(pub u32);

/// A graph image. Version 0 is its content when it enters the graph (undefined for a
/// transient image, the host's content for an imported one); each write adds one.
#[derive(Debug, PartialEq, Eq)]
pub struct ImageHandle {
    pub(crate) id: ResourceId,
    pub(crate) version: u32,
    pub(crate) graph: u32,
}

/// A graph buffer, versioned like [`ImageHandle`].
#[derive(Debug, PartialEq, Eq)]
pub struct BufferHandle {
    pub(crate) id: ResourceId,
    pub(crate) version: u32,
    pub(crate) graph: u32,
}

impl ImageHandle {
    /// The resource this handle names.
    pub fn id(&self) -> ResourceId {
        self.id
    }

    /// How many writes this handle has seen.
    pub fn version(&self) -> u32 {
        self.version
    }
}

impl BufferHandle {
    /// The resource this handle names.
    pub fn id(&self) -> ResourceId {
        self.id
    }

    /// How many writes this handle has seen.
    pub fn version(&self) -> u32 {
        self.version
    }
}

/// Names one host readback of a frame (see `RenderGraph::readback`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ReadbackId(pub(crate) usize);
