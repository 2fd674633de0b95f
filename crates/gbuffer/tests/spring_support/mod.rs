//! Helpers of the spring-bone and constraint tests: scenes built in code (a node chain,
//! spring joints on it) and loading the shared files. CPU only.
#![allow(dead_code)]

use glam::{Quat, Vec3};
use std::path::PathBuf;
use sumi_gbuffer::scene::motion::Trs;
use sumi_gbuffer::scene::{self, Limits, Node, Scene, SpringJoint, SpringTail};

/// A node with `rest` under `parent` (no mesh); children and worlds are filled by
/// [`finish`].
pub fn node(name: &str, parent: Option<usize>, translation: Vec3, rotation: Quat) -> Node {
    let rest = Trs {
        translation,
        rotation,
        scale: Vec3::ONE,
    };
    Node::new(name, parent, rest)
}

/// Fills the children lists and rest world transforms of `nodes` (parents listed first).
pub fn finish(mut nodes: Vec<Node>) -> Vec<Node> {
    for i in 0..nodes.len() {
        if let Some(p) = nodes[i].parent {
            nodes[p].children.push(i);
            nodes[i].world = nodes[p].world * nodes[i].local;
        } else {
            nodes[i].world = nodes[i].local;
        }
    }
    nodes
}

/// A joint on `node` with tail node `tail` and the given forces.
pub fn joint(node: usize, tail: usize, stiffness: f32, gravity: f32, hit: f32) -> SpringJoint {
    SpringJoint {
        node,
        tail: SpringTail::Node(tail),
        hit_radius: hit,
        stiffness,
        gravity_power: gravity,
        gravity_dir: Vec3::NEG_Y,
        drag_force: 0.4,
    }
}

/// Loads `rel` from the shared assets folder, or `None` when the folder is absent.
pub fn load_shared(rel: &str) -> Option<Scene> {
    let path: PathBuf = super::scene_support::shared_assets()?.join(rel);
    Some(scene::load(&path, None, &Limits::default()).unwrap_or_else(|e| panic!("{e}")))
}
