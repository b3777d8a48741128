//! A steady frame allocates nothing per draw: a frame of 1,100 moving cubes (100 of them
//! skinned, bending) allocates as often as one of 110 (10 skinned). The snapshot's draw table,
//! the renderer's draw table, culling, batching, the joint matrices and the instance data all
//! reuse last frame's memory. Nor per light: a frame of 8,192 moving lamps allocates about as
//! many bytes as one of 256 (the light arrays, their slot order and cull bounds, and the
//! cluster lists are kept from frame to frame). Counted by a global allocator, per thread: the other tests of the
//! binary allocate on threads of their own, and a frame's CPU work runs on the thread that asks
//! for it.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use glint::prelude::*;
use glint::scene::Skin;

struct Counting;

thread_local! {
    // A const-initialised Cell: reading it never allocates (no lazy init, no destructor).
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
    static BYTES: Cell<u64> = const { Cell::new(0) };
}

fn count_one(bytes: usize) {
    // `try_with`: a thread being torn down frees (and may allocate) after its locals are gone.
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
    let _ = BYTES.try_with(|n| n.set(n.get() + bytes as u64));
}

/// Bytes allocated on this thread so far (a reallocation counts its new size).
fn bytes() -> u64 {
    BYTES.with(Cell::get)
}

/// Allocations made on this thread so far.
fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one(layout.size());
        unsafe { System.alloc(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Moves every cube, and bends every skinned one (its second joint turns with the time).
fn update(world: &mut World, time: &Time) {
    animate(world, time);
    let angle = time.seconds() as f32;
    for skin in world.query_mut::<&mut Skin>() {
        skin.joints[1] = glam::Mat4::from_rotation_y(angle);
    }
}

/// The fewest allocations of one step + render over `frames` steady frames of `cubes` moving
/// cubes, `skinned` of them skinned (two joints).
fn allocations_per_frame(cubes: usize, skinned: usize, frames: usize) -> u64 {
    let mut world = World::new();
    glint::scenes::moving_cubes(&mut world, cubes, 64, 64);
    let mesh = Mesh::new(MeshData {
        joints: vec![[0, 1, 0, 0]; 24],
        weights: vec![glam::Vec4::new(0.5, 0.5, 0.0, 0.0); 24],
        ..MeshData::cube()
    });
    for i in 0..skinned {
        world.spawn((
            Transform::from_translation(Vec3::new(i as f32 % 10.0, 1.5, (i / 10) as f32)),
            mesh.clone(),
            Material::color(Vec3::ONE),
            Skin::new(vec![glam::Mat4::IDENTITY; 2]),
        ));
    }
    let mut app = Headless::new(world).expect("a renderer");
    // Warm up: pipelines, targets, buffers at their size.
    for _ in 0..3 {
        app.step(update);
        app.render().expect("a frame");
        app.renderer.wait_idle();
    }
    (0..frames)
        .map(|_| {
            let before = allocations();
            app.step(update);
            app.render().expect("a frame");
            let n = allocations() - before;
            app.renderer.wait_idle();
            n
        })
        .min()
        .unwrap_or(0)
}

#[test]
fn a_steady_frame_allocates_nothing_per_draw() {
    let few = allocations_per_frame(100, 10, 5);
    let many = allocations_per_frame(1_000, 100, 5);
    // What a frame allocates is the GPU API's own per-frame bookkeeping (command encoders,
    // bind state), the same whatever the draw count; 900 more draws may not add one each.
    assert!(
        many <= few + 16,
        "a frame of 1,100 cubes allocates {many} times, one of 110 {few}: something allocates per draw"
    );
    println!(
        "allocations per steady frame: {few} (110 cubes, 10 skinned), {many} (1,100, 100 skinned)"
    );
}

/// The fewest bytes one step + render allocates over `frames` steady frames of `count` moving
/// lamps over the lamp floor.
fn bytes_per_frame_of_lamps(count: usize, frames: usize) -> u64 {
    let mut world = World::new();
    let lamps = glint::scenes::Lamps {
        count,
        range: 1.5,
        moving: true,
        bulbs: false,
    };
    glint::scenes::lamp_floor(&mut world, lamps, 128, 72);
    let mut app = Headless::new(world).expect("a renderer");
    for _ in 0..3 {
        app.step(animate);
        app.render().expect("a frame");
        app.renderer.wait_idle();
    }
    (0..frames)
        .map(|_| {
            let before = bytes();
            app.step(animate);
            app.render().expect("a frame");
            let n = bytes() - before;
            app.renderer.wait_idle();
            n
        })
        .min()
        .unwrap_or(0)
}

#[test]
fn a_steady_frame_allocates_nothing_per_light() {
    let few = bytes_per_frame_of_lamps(256, 4);
    let many = bytes_per_frame_of_lamps(8_192, 4);
    println!("bytes allocated per steady frame: {few} (256 moving lamps), {many} (8,192)");
    // The lamps' arrays would be over 100 bytes a lamp each frame (about 800 kB more here).
    let per_extra_lamp = many.saturating_sub(few) as f64 / (8_192 - 256) as f64;
    assert!(
        per_extra_lamp < 4.0,
        "a frame allocates {per_extra_lamp:.1} more bytes per extra lamp: something allocates per light"
    );
}
