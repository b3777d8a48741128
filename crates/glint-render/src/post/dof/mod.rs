//! Depth of field: a CoC pass (colour + signed circle of confusion from linear depth, thin-lens
//! model) and a scatter-as-gather pass over a disc of samples with separate near/far handling.

use glam::Vec4;
use glint_scene::post::DepthOfField;

use super::{Composer, ParamContext, Params, PostPass, Program, StaticModule};
use crate::plan::TargetRole;

pub(crate) fn plan(index: usize, c: &mut Composer) {
    let depth = c.depth();
    let size = c.size;
    let coc = c.target(TargetRole::Coc, "dof colour+coc", size);
    let input = c.current;
    c.push(
        "dof coc",
        PostPass {
            program: Program::Static {
                module: StaticModule::Dof,
                entry: "fs_coc",
            },
            effect: Some(index),
            params: Params::DofCoc,
            inputs: vec![input, depth],
            output: coc,
            luts: Vec::new(),
        },
    );
    c.current = coc;
    c.step("dof gather", index, StaticModule::Dof, "fs_gather", Params::DofGather, vec![]);
}

/// Circle-of-confusion radius in pixels per unit of `(d − focus) / d`: half the thin-lens blur
/// diameter `aperture × |d − focus| / (focus × d)` mapped to pixels at the focus plane.
pub fn coc_scale(d: &DepthOfField, fov_y: f32, height: u32) -> f32 {
    let focus = d.focus_distance.max(1e-4);
    let tan = (fov_y * 0.5).tan().max(1e-6);
    0.5 * d.aperture.max(0.0) * height as f32 / (2.0 * focus * tan)
}

pub fn params(d: &DepthOfField, params: Params, cx: &ParamContext) -> Vec<Vec4> {
    let max_radius = d.max_radius.clamp(0.0, 64.0);
    match params {
        Params::DofCoc => vec![
            Vec4::new(
                cx.camera.near,
                cx.camera.far,
                d.focus_distance.max(1e-4),
                coc_scale(d, cx.camera.fov_y, cx.camera.size.y),
            ),
            Vec4::new(max_radius, 0.0, 0.0, 0.0),
        ],
        Params::DofGather => vec![Vec4::new(max_radius, d.samples.clamp(1, 256) as f32, 0.0, 0.0)],
        _ => Vec::new(),
    }
}
