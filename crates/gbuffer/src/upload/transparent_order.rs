//! The order of the transparent draws: by render queue (UniVRM's MToon queues, lowest
//! first), then back to front by the view depth of each draw's posed bounds centre, as a
//! sorted-transparency renderer does. Recomputed when the view or the pose changes.

use super::Draw;
use crate::camera::View;
use crate::scene::Aabb;
use glam::Vec3;

/// How a transparent (BLEND) draw is drawn by the forward pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TransparentDraw {
    /// Render queue ([`crate::scene::Material::render_queue`]).
    pub queue: i32,
    /// Writes depth (`transparentWithZWrite`).
    pub z_write: bool,
}

/// Writes into `order` the indices of the transparent draws of `draws`, in drawing order:
/// queue ascending, then view depth of the centre of `bounds[i]` (draw `i`'s world-space
/// posed bounds; the origin when empty) descending; ties keep draw order, so the order is
/// deterministic.
pub fn sort_transparent(draws: &[Draw], bounds: &[Aabb], view: &View, order: &mut Vec<usize>) {
    order.clear();
    order.extend(
        draws
            .iter()
            .enumerate()
            .filter(|(_, d)| d.transparent.is_some())
            .map(|(i, _)| i),
    );
    let depth = |i: usize| {
        let c = bounds
            .get(i)
            .filter(|b| !b.is_empty())
            .map_or(Vec3::ZERO, Aabb::center);
        -(view.view.transform_point3(c)).z
    };
    order.sort_by(|&a, &b| {
        let qa = draws[a].transparent.map_or(0, |t| t.queue);
        let qb = draws[b].transparent.map_or(0, |t| t.queue);
        qa.cmp(&qb)
            .then(depth(b).total_cmp(&depth(a)))
            .then(a.cmp(&b))
    });
}
