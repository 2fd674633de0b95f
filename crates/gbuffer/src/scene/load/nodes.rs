//! The node hierarchy (checked for cycles and depth, walked without recursion), world
//! transforms, and what nodes place: mesh instances, cameras and punctual lights.

use super::{label, morph, skin, Ctx};
use crate::scene::{
    Aabb, Camera, Instance, Light, LightKind, Mesh, Node, Primitive, Projection, SceneError, Skin,
    Trs,
};
use glam::{Mat4, Quat, Vec3};
use gltf::json::{self, camera::Type as CameraType, validation::Checked};

/// Deepest node hierarchy accepted.
const MAX_DEPTH: usize = 1024;

/// What the hierarchy places.
pub(crate) struct Placed {
    pub nodes: Vec<Node>,
    pub instances: Vec<Instance>,
    pub cameras: Vec<Camera>,
    pub lights: Vec<Light>,
    pub bounds: Aabb,
}

fn local_matrix(node: &json::Node, what: &str, ctx: &Ctx) -> Result<Mat4, SceneError> {
    let m = match node.matrix {
        Some(m) => Mat4::from_cols_array(&m),
        None => {
            let t = Vec3::from_array(node.translation.unwrap_or([0.0; 3]));
            let r = node.rotation.map_or(Quat::IDENTITY, |r| {
                let q = Quat::from_array(r.0);
                if q.length_squared() > 1e-12 && q.is_finite() {
                    q.normalize()
                } else {
                    Quat::IDENTITY
                }
            });
            let s = Vec3::from_array(node.scale.unwrap_or([1.0; 3]));
            Mat4::from_scale_rotation_translation(s, r, t)
        }
    };
    if !m.is_finite() {
        return Err(ctx.content(format!("{what}: non-finite transform")));
    }
    Ok(m)
}

/// The node's local transform as TRS: the file's values when it gives them (normalised
/// rotation), the decomposition of `matrix` otherwise (glTF forbids animating matrix nodes).
fn rest_trs(node: &json::Node, local: &Mat4) -> Trs {
    if node.matrix.is_some() {
        return Trs::from_matrix(local);
    }
    let (scale, rotation, translation) = local.to_scale_rotation_translation();
    Trs {
        translation: node.translation.map_or(translation, Vec3::from_array),
        rotation: rotation.normalize(),
        scale: node.scale.map_or(scale, Vec3::from_array),
    }
}

/// What the nodes place and deform with.
pub(crate) struct Content<'a> {
    pub meshes: &'a [Mesh],
    pub primitives: &'a [Primitive],
    pub skins: &'a [Skin],
}

/// Resolves the hierarchy and places the default scene's content.
pub(crate) fn place(root: &json::Root, content: &Content, ctx: &Ctx) -> Result<Placed, SceneError> {
    let count = root.nodes.len();
    let what = |i: usize| label("node", i, root.nodes.get(i).and_then(|n| n.name.as_deref()));
    let mut parent: Vec<Option<usize>> = vec![None; count];
    for (i, node) in root.nodes.iter().enumerate() {
        for child in node.children.iter().flatten() {
            let c = child.value();
            if c >= count {
                return Err(ctx.content(format!("{}: child {c} does not exist", what(i))));
            }
            if c == i {
                return Err(ctx.content(format!("{}: node cycle: it is its own child", what(i))));
            }
            if let Some(p) = parent[c] {
                return Err(ctx.content(format!(
                    "{}: has two parents, node {p} and node {i} (node cycle or shared child)",
                    what(c)
                )));
            }
            parent[c] = Some(i);
        }
    }
    let locals = root
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| local_matrix(n, &what(i), ctx))
        .collect::<Result<Vec<_>, _>>()?;

    // World transforms, parents first, walking down from the roots with an explicit stack.
    let mut world: Vec<Option<Mat4>> = vec![None; count];
    let mut stack: Vec<(usize, usize)> = (0..count)
        .filter(|&i| parent[i].is_none())
        .map(|i| (i, 0))
        .collect();
    while let Some((i, depth)) = stack.pop() {
        if depth > MAX_DEPTH {
            return Err(ctx.content(format!(
                "{}: the hierarchy is deeper than {MAX_DEPTH} levels",
                what(i)
            )));
        }
        let parent_world = parent[i].and_then(|p| world[p]).unwrap_or(Mat4::IDENTITY);
        world[i] = Some(parent_world * locals[i]);
        for child in root.nodes[i].children.iter().flatten() {
            stack.push((child.value(), depth + 1));
        }
    }
    let mut nodes = Vec::with_capacity(count);
    for i in 0..count {
        let mesh = match root.nodes[i].mesh.map(|m| m.value()) {
            Some(m) if m >= content.meshes.len() => {
                return Err(ctx.content(format!("{}: mesh {m} does not exist", what(i))))
            }
            other => other,
        };
        let weights = match mesh {
            Some(m) => morph::node_weights(root, i, &content.meshes[m], ctx)?,
            None => Vec::new(),
        };
        let Some(w) = world[i] else {
            return Err(ctx.content(format!(
                "{}: node cycle: it cannot be reached from a root node",
                what(i)
            )));
        };
        nodes.push(Node {
            name: root.nodes[i]
                .name
                .clone()
                .unwrap_or_else(|| format!("node {i}")),
            parent: parent[i],
            local: locals[i],
            world: w,
            rest: rest_trs(&root.nodes[i], &locals[i]),
            mesh,
            skin: skin::node_skin(root, i, content.skins, ctx)?,
            weights,
            children: root.nodes[i]
                .children
                .iter()
                .flatten()
                .map(|c| c.value())
                .collect(),
        });
    }

    let scene_roots: Vec<usize> =
        match root.scene.map(|s| s.value()).or(if root.scenes.is_empty() {
            None
        } else {
            Some(0)
        }) {
            Some(s) => root
                .scenes
                .get(s)
                .ok_or_else(|| ctx.content(format!("scene {s} does not exist")))?
                .nodes
                .iter()
                .map(|n| n.value())
                .collect(),
            None => (0..count).filter(|&i| parent[i].is_none()).collect(),
        };
    let mut placed = Placed {
        nodes,
        instances: Vec::new(),
        cameras: Vec::new(),
        lights: Vec::new(),
        bounds: Aabb::EMPTY,
    };
    // Depth-first, in document order (the stack holds children reversed).
    let mut visited = vec![false; count];
    let mut stack = scene_roots;
    stack.reverse();
    while let Some(i) = stack.pop() {
        if i >= count {
            return Err(ctx.content(format!("the scene names node {i}, which does not exist")));
        }
        if std::mem::replace(&mut visited[i], true) {
            continue;
        }
        place_node(root, i, content, &mut placed, ctx)?;
        stack.extend(
            root.nodes[i]
                .children
                .iter()
                .flatten()
                .rev()
                .map(|c| c.value()),
        );
    }
    Ok(placed)
}

fn place_node(
    root: &json::Root,
    i: usize,
    content: &Content,
    placed: &mut Placed,
    ctx: &Ctx,
) -> Result<(), SceneError> {
    let node = &root.nodes[i];
    let world = placed.nodes[i].world;
    let what = label("node", i, node.name.as_deref());
    if let Some(mesh) = placed.nodes[i].mesh.and_then(|m| content.meshes.get(m)) {
        let node_skin = placed.nodes[i].skin;
        for &p in &mesh.primitives {
            let Some(primitive) = content.primitives.get(p) else {
                continue;
            };
            placed.bounds = placed.bounds.union(&primitive.bounds.transformed(&world));
            // Skinned only when both the node has a skin and the primitive has weights;
            // otherwise drawn unskinned under the node transform.
            let skin = match (node_skin, primitive.skin.is_some()) {
                (Some(s), true) => Some(s),
                (Some(_), false) => {
                    tracing::warn!(
                        "{}: {what} has a skin, but {} has no JOINTS_0/WEIGHTS_0; drawn \
                         unskinned",
                        ctx.path.display(),
                        primitive.name
                    );
                    None
                }
                (None, true) => {
                    tracing::warn!(
                        "{}: {what} has no skin, but {} has JOINTS_0/WEIGHTS_0; drawn \
                         unskinned",
                        ctx.path.display(),
                        primitive.name
                    );
                    None
                }
                (None, false) => None,
            };
            placed.instances.push(Instance {
                primitive: p,
                node: i,
                world,
                skin,
            });
        }
    }
    if let Some(c) = node.camera {
        let camera = root
            .cameras
            .get(c.value())
            .ok_or_else(|| ctx.content(format!("{what}: camera {} does not exist", c.value())))?;
        let cwhat = label("camera", c.value(), camera.name.as_deref());
        let projection = match (&camera.type_, &camera.perspective, &camera.orthographic) {
            (Checked::Valid(CameraType::Perspective), Some(p), _) => Projection::Perspective {
                yfov: p.yfov,
                aspect: p.aspect_ratio,
                znear: p.znear,
                zfar: p.zfar,
            },
            (Checked::Valid(CameraType::Orthographic), _, Some(o)) => Projection::Orthographic {
                xmag: o.xmag,
                ymag: o.ymag,
                znear: o.znear,
                zfar: o.zfar,
            },
            _ => {
                return Err(ctx.content(format!(
                    "{cwhat}: its type has no matching perspective/orthographic object"
                )))
            }
        };
        placed.cameras.push(Camera {
            name: camera
                .name
                .clone()
                .unwrap_or_else(|| format!("camera {}", c.value())),
            node: i,
            world,
            projection,
        });
    }
    if let Some(l) = node
        .extensions
        .as_ref()
        .and_then(|e| e.khr_lights_punctual.as_ref())
    {
        let l = l.light.value();
        let light = root
            .extensions
            .as_ref()
            .and_then(|e| e.khr_lights_punctual.as_ref())
            .and_then(|k| k.lights.get(l))
            .ok_or_else(|| ctx.content(format!("{what}: light {l} does not exist")))?;
        use json::extensions::scene::khr_lights_punctual::Type as LightType;
        let kind = match (&light.type_, &light.spot) {
            (Checked::Valid(LightType::Directional), _) => LightKind::Directional,
            (Checked::Valid(LightType::Point), _) => LightKind::Point,
            (Checked::Valid(LightType::Spot), Some(spot)) => LightKind::Spot {
                inner_cone: spot.inner_cone_angle,
                outer_cone: spot.outer_cone_angle,
            },
            _ => return Err(ctx.content(format!("{what}: light {l} has an invalid type"))),
        };
        placed.lights.push(Light {
            name: light.name.clone().unwrap_or_else(|| format!("light {l}")),
            kind,
            color: Vec3::from_array(light.color),
            intensity: light.intensity,
            range: light.range,
            position: world.transform_point3(Vec3::ZERO),
            direction: world
                .transform_vector3(Vec3::NEG_Z)
                .normalize_or(Vec3::NEG_Z),
        });
    }
    Ok(())
}
