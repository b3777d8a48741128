use glint::prelude::*;
fn main() {
    let mut world = World::new();
    let cam = glint::scenes::showcase(&mut world, 320, 180);
    world.get::<&mut Camera>(cam).unwrap().post = PostStack::new([
        Bloom { threshold: 0.8, ..Default::default() }.into(),
        DepthOfField { focus_distance: 9.0, aperture: 0.3, ..Default::default() }.into(),
        GaussianBlur { sigma: 0.5, ..Default::default() }.into(),
        BoxBlur { radius: 0, ..Default::default() }.into(),
        EdgeDetect { use_depth: true, ..Default::default() }.into(),
        Exposure { stops: 0.5, ..Default::default() }.into(),
        Tonemap::default().into(),
        ColorCorrection::default().into(),
        ColorGrade::new(Lut3d::identity(8)).into(),
        Vignette::default().into(),
        FilmGrain::default().into(),
    ]);
    let mut app = Headless::new(world).unwrap();
    let img = app.render_frame(10, animate).unwrap();
    img.save("/tmp/post_smoke.png").unwrap();
    println!("{}", app.render().unwrap()[0].plan);
}
