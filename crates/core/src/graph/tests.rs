//! CPU tests of graph compilation: order, culling, exact barriers, errors.

use super::*;
use ash::vk;
use vk::AccessFlags2 as A;
use vk::ImageLayout as L;
use vk::PipelineStageFlags2 as S;

fn color(graph: &mut RenderGraph<'_>, name: &str) -> ImageHandle {
    graph.create_image(
        name,
        TransientImage {
            format: vk::Format::R8G8B8A8_UNORM,
            width: 8,
            height: 8,
        },
    )
}

fn clear() -> LoadOp {
    LoadOp::Clear(ClearValue::Color([0.0; 4]))
}

fn names(graph: &RenderGraph<'_>, compiled: &CompiledGraph) -> Vec<String> {
    compiled
        .passes
        .iter()
        .map(|p| graph.pass_name(p.index).to_string())
        .collect()
}

#[test]
fn unused_passes_are_culled_and_order_is_kept() {
    let mut g = RenderGraph::new();
    let mut a = color(&mut g, "a");
    let mut unused = color(&mut g, "unused");
    let mut b = color(&mut g, "b");
    g.add_pass("write a", PassKind::Raster)
        .color(&mut a, clear());
    g.add_pass("write unused", PassKind::Raster)
        .color(&mut unused, clear());
    let mut p = g.add_pass("a to b", PassKind::Compute);
    p.bind_sampled(0, &a).bind_storage_write(1, &mut b);
    g.readback(&b);
    let c = compile(&g).unwrap();
    assert_eq!(names(&g, &c), ["write a", "a to b", "readback b"]);
    assert_eq!(c.culled, vec![1]);
    assert!(!c.used[unused.id().0 as usize]);
    assert_eq!(
        c.image_usage[a.id().0 as usize],
        vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED
    );
    assert_eq!(
        c.image_usage[b.id().0 as usize],
        vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC
    );
}

#[test]
fn exact_barriers_of_raster_compute_readback_chain() {
    let mut g = RenderGraph::new();
    let mut a = color(&mut g, "a");
    let mut b = color(&mut g, "b");
    let (ia, ib) = (a.id(), b.id());
    g.add_pass("raster", PassKind::Raster)
        .color(&mut a, clear());
    let mut p = g.add_pass("compute", PassKind::Compute);
    p.bind_sampled(0, &a).bind_storage_write(1, &mut b);
    g.readback(&b);
    let c = compile(&g).unwrap();
    let barrier =
        |resource, src_stage, src_access, dst_stage, dst_access, old_layout, new_layout| Barrier {
            resource,
            image: true,
            src_stage,
            src_access,
            dst_stage,
            dst_access,
            old_layout,
            new_layout,
        };
    assert_eq!(
        c.passes[0].barriers,
        vec![barrier(
            ia,
            S::NONE,
            A::NONE,
            S::COLOR_ATTACHMENT_OUTPUT,
            A::COLOR_ATTACHMENT_WRITE,
            L::UNDEFINED,
            L::ATTACHMENT_OPTIMAL
        )]
    );
    assert_eq!(
        c.passes[1].barriers,
        vec![
            barrier(
                ia,
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_WRITE,
                S::COMPUTE_SHADER,
                A::SHADER_SAMPLED_READ,
                L::ATTACHMENT_OPTIMAL,
                L::READ_ONLY_OPTIMAL
            ),
            barrier(
                ib,
                S::NONE,
                A::NONE,
                S::COMPUTE_SHADER,
                A::SHADER_STORAGE_WRITE,
                L::UNDEFINED,
                L::GENERAL
            ),
        ]
    );
    assert_eq!(
        c.passes[2].barriers,
        vec![barrier(
            ib,
            S::COMPUTE_SHADER,
            A::SHADER_STORAGE_WRITE,
            S::ALL_TRANSFER,
            A::TRANSFER_READ,
            L::GENERAL,
            L::TRANSFER_SRC_OPTIMAL
        )]
    );
    assert!(c.final_barriers.is_empty());
}

#[test]
fn second_reader_in_same_layout_needs_no_barrier_but_a_new_stage_does() {
    let mut g = RenderGraph::new();
    let mut a = color(&mut g, "a");
    let mut out1 = color(&mut g, "out1");
    let mut out2 = color(&mut g, "out2");
    let mut out3 = color(&mut g, "out3");
    g.add_pass("write", PassKind::Raster).color(&mut a, clear());
    let mut p = g.add_pass("read 1", PassKind::Raster);
    p.bind_sampled(0, &a).color(&mut out1, clear());
    let mut p = g.add_pass("read 2", PassKind::Raster);
    p.bind_sampled(0, &a).color(&mut out2, clear());
    let mut p = g.add_pass("read 3 compute", PassKind::Compute);
    p.bind_sampled(0, &a).bind_storage_write(1, &mut out3);
    for h in [&out1, &out2, &out3] {
        g.readback(h);
    }
    let c = compile(&g).unwrap();
    let on_a = |pass: usize| {
        c.passes[pass]
            .barriers
            .iter()
            .filter(|b| b.resource == a.id())
            .count()
    };
    assert_eq!(on_a(1), 1);
    assert_eq!(on_a(2), 0, "same stage, same layout: already visible");
    let third: Vec<_> = c.passes[3]
        .barriers
        .iter()
        .filter(|b| b.resource == a.id())
        .collect();
    assert_eq!(third.len(), 1);
    assert_eq!(third[0].old_layout, third[0].new_layout);
    assert_eq!(third[0].src_access, A::COLOR_ATTACHMENT_WRITE);
    assert!(third[0].src_stage.contains(S::COLOR_ATTACHMENT_OUTPUT));
    assert_eq!(third[0].dst_stage, S::COMPUTE_SHADER);
}

#[test]
fn write_after_read_waits_for_the_readers() {
    let mut g = RenderGraph::new();
    let mut a = color(&mut g, "a");
    let mut b = color(&mut g, "b");
    g.add_pass("write a", PassKind::Compute)
        .bind_storage_write(0, &mut a);
    let mut p = g.add_pass("read a", PassKind::Compute);
    p.bind_storage_read(0, &a).bind_storage_write(1, &mut b);
    g.add_pass("rewrite a", PassKind::Compute)
        .bind_storage_write(0, &mut a);
    g.readback(&a);
    g.readback(&b);
    let c = compile(&g).unwrap();
    let war = c.passes[2]
        .barriers
        .iter()
        .find(|x| x.resource == a.id())
        .unwrap();
    assert_eq!(war.src_stage, S::COMPUTE_SHADER);
    assert_eq!(war.dst_access, A::SHADER_STORAGE_WRITE);
    assert_eq!((war.old_layout, war.new_layout), (L::GENERAL, L::GENERAL));
}

#[test]
fn imported_image_starts_in_its_state_and_is_exported() {
    let mut g = RenderGraph::new();
    let desc = crate::image::ImageDesc::new(
        vk::Format::R8G8B8A8_UNORM,
        8,
        8,
        vk::ImageUsageFlags::COLOR_ATTACHMENT,
    );
    let initial = ExternalState {
        stage: S::FRAGMENT_SHADER,
        access: A::SHADER_SAMPLED_READ,
        layout: L::SHADER_READ_ONLY_OPTIMAL,
    };
    let mut host = g.import_image(
        "host",
        ImportedImage {
            raw: vk::Image::null(),
            view: vk::ImageView::null(),
            desc,
            initial,
        },
    );
    g.add_pass("draw", PassKind::Raster)
        .color(&mut host, LoadOp::Load);
    g.export_image(&host, initial);
    let c = compile(&g).unwrap();
    assert_eq!(c.passes.len(), 1, "an export is a root");
    let b = c.passes[0].barriers[0];
    assert_eq!(
        (b.old_layout, b.new_layout),
        (L::SHADER_READ_ONLY_OPTIMAL, L::ATTACHMENT_OPTIMAL)
    );
    assert_eq!(b.src_stage, S::FRAGMENT_SHADER);
    assert_eq!(
        b.dst_access,
        A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE
    );
    let f = c.final_barriers[0];
    assert_eq!(
        (f.old_layout, f.new_layout),
        (L::ATTACHMENT_OPTIMAL, L::SHADER_READ_ONLY_OPTIMAL)
    );
    assert_eq!(
        (f.src_access, f.dst_stage),
        (
            A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
            S::FRAGMENT_SHADER
        )
    );
}

#[test]
fn read_of_unwritten_transient_is_an_error() {
    let mut g = RenderGraph::new();
    let a = color(&mut g, "never written");
    let mut b = color(&mut g, "b");
    let mut p = g.add_pass("reader", PassKind::Compute);
    p.bind_sampled(0, &a).bind_storage_write(1, &mut b);
    g.readback(&b);
    assert_eq!(
        compile(&g).unwrap_err(),
        GraphError::ReadBeforeWrite {
            pass: "reader".into(),
            resource: "never written".into()
        }
    );
}

#[test]
fn conflicting_layouts_and_foreign_handles_are_errors() {
    let mut g = RenderGraph::new();
    let mut a = color(&mut g, "a");
    g.add_pass("write", PassKind::Compute)
        .bind_storage_write(0, &mut a);
    let mut p = g.add_pass("both", PassKind::Compute);
    p.bind_sampled(0, &a).bind_storage_read(1, &a).side_effect();
    assert!(matches!(
        compile(&g),
        Err(GraphError::ConflictingUses { .. })
    ));

    let mut other = RenderGraph::new();
    let foreign = color(&mut other, "other graph");
    let mut g = RenderGraph::new();
    g.add_pass("x", PassKind::Compute)
        .bind_sampled(0, &foreign)
        .side_effect();
    assert!(matches!(compile(&g), Err(GraphError::ForeignHandle { .. })));
}

#[test]
fn twenty_pass_chain_compiles_with_one_barrier_per_link() {
    let mut g = RenderGraph::new();
    let mut images: Vec<_> = (0..21).map(|i| color(&mut g, &format!("img{i}"))).collect();
    g.add_pass("p0", PassKind::Compute)
        .bind_storage_write(0, &mut images[0]);
    for i in 1..20 {
        let (before, after) = images.split_at_mut(i);
        let mut p = g.add_pass(&format!("p{i}"), PassKind::Compute);
        p.bind_storage_read(0, &before[i - 1])
            .bind_storage_write(1, &mut after[0]);
    }
    g.readback(&images[19]);
    let c = compile(&g).unwrap();
    assert_eq!(c.passes.len(), 21);
    assert!(
        c.passes[1..20].iter().all(|p| p.barriers.len() == 2),
        "read of previous + first write"
    );
    assert!(!c.used[20]);
}
