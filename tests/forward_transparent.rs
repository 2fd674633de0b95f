//! The transparent pass on lavapipe with validation: BLEND materials drawn forward after the
//! lighting pass, premultiplied over the lit image (the Rust twin's over operator), by render
//! queue then back to front, `transparentWithZWrite` occluding what is drawn after it, and a
//! half-transparent surface's alpha in the EXR.

mod common;

use common::post_scenes::cube;
use common::scenes::{quad, scene_of};
use glam::{Mat4, Vec3, Vec4};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{AlphaMode, MToonMaterial, Material, Primitive, Scene};
use sumi_toon::twin::forward::{over, premultiplied};

const SIZE: u32 = 160;

fn view_from(z: f32) -> View {
    View::look_at(
        Vec3::new(0.0, 0.0, z),
        Vec3::ZERO,
        40f32.to_radians(),
        SIZE,
        SIZE,
    )
}

fn render(scene: Scene, view: &View) -> Vec<Vec4> {
    common::forward::render_beauty(scene, view)
}

/// The pixel of `view` that sees world point `p`.
fn pixel(view: &View, p: Vec3) -> usize {
    let (x, y, _) = view.project(p).expect("in front of the camera");
    y as usize * view.width as usize + x as usize
}

fn close(got: Vec4, want: Vec4, tolerance: f32, what: &str) {
    let e = (got - want).abs().max_element();
    assert!(e <= tolerance, "{what}: got {got}, want {want} (error {e})");
}

fn lit(name: &str, color: Vec4, alpha_mode: AlphaMode) -> Material {
    Material {
        name: name.into(),
        base_color_factor: color,
        metallic_factor: 0.0,
        roughness_factor: 0.6,
        alpha_mode,
        ..Material::default()
    }
}

fn unlit(name: &str, color: Vec4, double_sided: bool) -> Material {
    Material {
        name: name.into(),
        base_color_factor: color,
        alpha_mode: AlphaMode::Blend,
        unlit: true,
        double_sided,
        ..Material::default()
    }
}

#[test]
fn a_transparent_quad_over_a_lit_cube_is_its_lit_colour_premultiplied_over_the_cube() {
    let view = view_from(4.0);
    let cube_only = || cube("cube", 0.5, Mat4::IDENTITY, 0);
    let glass = |alpha_mode| {
        lit(
            "glass",
            Vec4::new(
                0.9,
                0.35,
                0.1,
                if alpha_mode == AlphaMode::Blend {
                    0.4
                } else {
                    1.0
                },
            ),
            alpha_mode,
        )
    };
    let grey = lit("grey", Vec4::new(0.6, 0.6, 0.6, 1.0), AlphaMode::Opaque);
    let pane = || quad("pane", Vec3::new(0.5, 0.0, 0.8), [0.6, 0.4], 1);
    let scene =
        |prims: Vec<Primitive>, mode| scene_of(prims, vec![grey.clone(), glass(mode)], vec![]);

    let behind = render(scene(vec![cube_only()], AlphaMode::Opaque), &view);
    let opaque = render(scene(vec![cube_only(), pane()], AlphaMode::Opaque), &view);
    let blended = render(scene(vec![cube_only(), pane()], AlphaMode::Blend), &view);

    let over_cube = pixel(&view, Vec3::new(0.2, 0.0, 0.8));
    let over_nothing = pixel(&view, Vec3::new(0.95, 0.0, 0.8));
    assert_eq!(
        behind[over_cube].w, 1.0,
        "the cube is behind the pane there"
    );
    assert_eq!(
        behind[over_nothing],
        Vec4::ZERO,
        "nothing is behind the pane there"
    );
    for at in [over_cube, over_nothing] {
        // The opaque pane is lit by the deferred pass (its twin is checked elsewhere); the
        // blended one by the forward pass with the same functions, then composited.
        let want = over(premultiplied(opaque[at].truncate(), 0.4), behind[at]);
        close(blended[at], want, 0.012, "pane over the lit frame");
    }
    assert!(
        (blended[over_nothing].w - 0.4).abs() < 1e-3,
        "alpha over the background"
    );
}

#[test]
fn overlapping_transparent_quads_composite_back_to_front_from_either_side() {
    let colors = [
        Vec4::new(1.0, 0.1, 0.1, 0.5),
        Vec4::new(0.1, 1.0, 0.1, 0.5),
        Vec4::new(0.1, 0.1, 1.0, 0.6),
    ];
    let depths = [0.0f32, 0.3, -0.3];
    // Declared middle, near, far: the order is wrong from both sides unless sorted.
    let scene = || {
        let prims = depths
            .iter()
            .enumerate()
            .map(|(i, &z)| quad("q", Vec3::new(0.0, 0.0, z), [0.5, 0.5], i))
            .collect();
        let materials = colors.iter().map(|&c| unlit("layer", c, true)).collect();
        scene_of(prims, materials, vec![])
    };
    for eye_z in [4.0f32, -4.0] {
        let view = view_from(eye_z);
        let beauty = render(scene(), &view);
        let mut order: Vec<usize> = (0..3).collect();
        // Far to near along the view.
        order.sort_by(|&a, &b| (depths[a] * eye_z).total_cmp(&(depths[b] * eye_z)));
        let want = order.iter().fold(Vec4::ZERO, |dst, &i| {
            over(premultiplied(colors[i].truncate(), colors[i].w), dst)
        });
        let centre = pixel(&view, Vec3::ZERO);
        close(
            beauty[centre],
            want,
            2e-3,
            &format!("three layers seen from z = {eye_z}"),
        );
    }
}

#[test]
fn transparent_with_z_write_hides_the_transparent_surfaces_behind_it() {
    let view = view_from(4.0);
    let scene = |z_write: bool| {
        let front = Material {
            name: "front".into(),
            base_color_factor: Vec4::new(0.2, 0.5, 0.9, 0.5),
            alpha_mode: AlphaMode::Blend,
            mtoon: Some(MToonMaterial {
                transparent_with_z_write: z_write,
                shade_color: Vec3::new(0.1, 0.25, 0.45),
                ..MToonMaterial::default()
            }),
            ..Material::default()
        };
        let rear = unlit("rear", Vec4::new(1.0, 0.8, 0.1, 0.5), false);
        scene_of(
            vec![
                quad("front", Vec3::new(0.4, 0.0, 0.3), [0.3, 0.3], 0),
                quad("rear", Vec3::new(0.0, 0.0, 0.0), [0.4, 0.4], 1),
            ],
            vec![front, rear],
            vec![],
        )
    };
    let overlap = pixel(&view, Vec3::new(0.2, 0.0, 0.3));
    let front_only = pixel(&view, Vec3::new(0.62, 0.0, 0.3));
    let rear_only = pixel(&view, Vec3::new(-0.3, 0.0, 0.0));

    let written = render(scene(true), &view);
    close(
        written[overlap],
        written[front_only],
        2e-3,
        "z-write: the rear quad is hidden",
    );
    let rear = over(premultiplied(Vec3::new(1.0, 0.8, 0.1), 0.5), Vec4::ZERO);
    close(written[rear_only], rear, 2e-3, "the rear quad alone");

    let plain = render(scene(false), &view);
    let want = over(
        premultiplied(plain[front_only].truncate() / plain[front_only].w, 0.5),
        rear,
    );
    close(
        plain[overlap],
        want,
        4e-3,
        "no z-write: the front quad over the rear one",
    );
    assert!((plain[overlap] - written[overlap]).abs().max_element() > 0.05);
}

#[test]
fn the_exr_alpha_of_a_half_transparent_surface_over_the_background_is_its_alpha() {
    let dir = common::cli::fresh_dir("fwd-alpha");
    let quads = [("Glass", [0.0f32, 0.0, 0.0], 1.0f32, 1.0f32)];
    let material = r#"{"name":"Glass","alphaMode":"BLEND","doubleSided":true,"pbrMetallicRoughness":{"baseColorFactor":[0.8,0.9,1.0,0.5],"metallicFactor":0.0}}"#;
    let glb = common::glb::quads_glb_with_materials(&quads, &[material.to_string()]);
    let model = dir.join("glass.glb");
    std::fs::write(&model, glb).unwrap();
    let out = dir.join("glass.exr");
    common::cli::sumi_ok(&[
        "render",
        model.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--size",
        "64x64",
        "--data-window",
        "full",
    ]);
    let alpha = common::forward::exr_channel(&out, "A");
    let at = |x: usize, y: usize| alpha[y * 64 + x];
    assert!(
        (at(32, 32) - 0.5).abs() < 1e-3,
        "centre alpha {}",
        at(32, 32)
    );
    assert_eq!(at(0, 0), 0.0, "corner alpha");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A quad through the origin tilted about Y: z = slope * x, x and y in -0.5..0.5.
fn tilted_quad(slope: f32, material: usize) -> Primitive {
    let mut p = quad("tilted", Vec3::ZERO, [0.5, 0.5], material);
    let normal = Vec3::new(-slope, 0.0, 1.0).normalize();
    for v in &mut p.vertices {
        v.position[2] = slope * v.position[0];
        v.normal = normal.to_array();
    }
    p.bounds = sumi_gbuffer::scene::Aabb::EMPTY;
    for v in &p.vertices {
        p.bounds.add_point(Vec3::from_array(v.position));
    }
    p
}

/// The known limit of sorted transparency: two transparent quads that intersect are ordered
/// per draw, not per pixel, so where the later-drawn one is behind, the composite is in the
/// wrong order. Measured here: right of the intersection the result is exact, left of it it
/// is the draw order's (docs/forward.md).
#[test]
fn intersecting_transparent_quads_are_ordered_per_draw_not_per_pixel() {
    let view = view_from(4.0);
    let (red, blue) = (Vec4::new(1.0, 0.1, 0.1, 0.5), Vec4::new(0.1, 0.2, 1.0, 0.5));
    let scene = scene_of(
        vec![quad("flat", Vec3::ZERO, [0.5, 0.5], 0), tilted_quad(0.8, 1)],
        vec![unlit("red", red, true), unlit("blue", blue, true)],
        vec![],
    );
    let beauty = render(scene, &view);
    let layer = |c: Vec4| premultiplied(c.truncate(), c.w);
    let blue_over_red = over(layer(blue), over(layer(red), Vec4::ZERO));
    let red_over_blue = over(layer(red), over(layer(blue), Vec4::ZERO));
    // Equal centres: draw order (red, then blue) decides on both sides.
    let front = pixel(&view, Vec3::new(0.3, 0.0, 0.0));
    let behind = pixel(&view, Vec3::new(-0.3, 0.0, 0.0));
    close(beauty[front], blue_over_red, 2e-3, "blue in front: exact");
    close(
        beauty[behind],
        blue_over_red,
        2e-3,
        "blue behind: still drawn over red",
    );
    assert!((beauty[behind] - red_over_blue).abs().max_element() > 0.1);
}
