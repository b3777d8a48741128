//! `extract`: the world → [`RenderScene`] step. The snapshot is plain data; the renderer and the
//! CPU ground truth both consume it and never query the world themselves.

use std::num::NonZeroU64;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::{DMat4, DQuat, DVec2, DVec3, Vec3};
use hecs::{Entity, World};

use crate::camera::Camera;
use crate::environment::Environment;
use crate::hierarchy::{GlobalTransform, Parent};
use crate::light::{
    AmbientLight, DirectionalLight, NotShadowCaster, NotShadowReceiver, PointLight, SpotLight,
};
use crate::material::Material;
use crate::mesh::Mesh;
use crate::morph::{MORPH_WEIGHT_LIMIT, MorphWeights, usable_weights};
use crate::skin::Skin;
use crate::time::Time;
use crate::transform::{PreviousTransform, Teleported, Transform};

/// One mesh to draw with its material and its world matrices (this frame and last).
#[derive(Clone, Debug)]
pub struct DrawItem {
    /// The entity drawn.
    pub entity: Entity,
    /// The mesh to draw.
    pub mesh: Mesh,
    /// The material it is drawn with.
    pub material: Material,
    /// This frame's world matrix (model → world).
    pub model: DMat4,
    /// Last frame's world matrix; equal to `model` on a first frame and on a cut.
    pub prev_model: DMat4,
    /// Casts shadows (no [`crate::NotShadowCaster`]).
    pub casts_shadows: bool,
    /// Shadows fall on it (no [`crate::NotShadowReceiver`]).
    pub receives_shadows: bool,
    /// The joint matrices of a skinned mesh (its `previous` as long as its `joints`, equal to
    /// them on a cut); `None` where the mesh has no joints or the entity no [`Skin`].
    pub skin: Option<Skin>,
    /// The morph weights of a morphed mesh, one per target (missing ones 0), this frame's and
    /// last frame's (equal on a cut); `None` where the mesh has no targets. An entity without
    /// [`MorphWeights`] draws its base mesh (all weights 0); one whose weights are NaN or past
    /// ±[`MORPH_WEIGHT_LIMIT`] is skipped.
    pub morph: Option<MorphWeights>,
}

impl DrawItem {
    /// Whether its model has a negative determinant (it mirrors, so its winding flips).
    pub fn is_mirrored(&self) -> bool {
        mirrors(&self.model)
    }
}

/// Whether `m` has a negative determinant.
fn mirrors(m: &DMat4) -> bool {
    // An affine model (the usual case) has the sign of its 3×3 part's determinant.
    if m.row(3) == glam::DVec4::W {
        glam::DMat3::from_mat4(*m).determinant() < 0.0
    } else {
        m.determinant() < 0.0
    }
}

/// A point light with its world position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLightItem {
    /// The light's entity.
    pub entity: Entity,
    /// World position (its `Transform`'s translation, or its global one in a tree).
    pub position: DVec3,
    /// The light's settings.
    pub light: PointLight,
}

/// A spot light with its world position and unit direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotLightItem {
    /// The light's entity.
    pub entity: Entity,
    /// World position (its `Transform`'s translation, or its global one in a tree).
    pub position: DVec3,
    /// Unit world direction the light shines along (its rotation's −Z).
    pub direction: DVec3,
    /// The light's settings.
    pub light: SpotLight,
}

/// A camera with its rigid world placement (scale is ignored), this frame and last.
#[derive(Clone, Debug)]
pub struct CameraView {
    /// The camera's entity.
    pub entity: Entity,
    /// The camera's settings.
    pub camera: Camera,
    /// World position this frame.
    pub position: DVec3,
    /// World orientation this frame (unit quaternion).
    pub rotation: DQuat,
    /// World position last frame (this frame's on a first frame or a cut).
    pub prev_position: DVec3,
    /// World orientation last frame (this frame's on a first frame or a cut).
    pub prev_rotation: DQuat,
    /// Shift of the image in NDC, added after projection (an off-axis frustum): zero for normal
    /// rendering, TAA's sub-pixel jitter where the stack has one ([`jitter_shift`]), and in
    /// thin-lens references each aperture sample's shift, so the focus plane stays put. This
    /// and last frame's projections share it, so velocity leaves it out.
    pub lens_shift: DVec2,
    /// The camera was teleported this frame (a cut): no velocity from its motion, and history
    /// effects restart.
    pub cut: bool,
}

/// `camera`'s jitter on frame `frame` ([`crate::PostStack::jitter`]) as a shift in NDC (y up).
pub fn jitter_shift(camera: &Camera, frame: u64) -> DVec2 {
    let pixels = camera.post.jitter(frame);
    let size = camera.size.as_dvec2().max(DVec2::ONE);
    DVec2::new(2.0 * pixels.x / size.x, -2.0 * pixels.y / size.y)
}

impl CameraView {
    /// The projection with the lens shift applied: x_ndc += shift.x, y_ndc += shift.y.
    pub fn projection(&self) -> DMat4 {
        let mut shift = DMat4::IDENTITY;
        shift.w_axis.x = self.lens_shift.x;
        shift.w_axis.y = self.lens_shift.y;
        shift * self.camera.projection()
    }

    /// World → view matrix.
    pub fn view(&self) -> DMat4 {
        DMat4::from_rotation_translation(self.rotation, self.position).inverse()
    }

    /// World → clip, reverse-Z.
    pub fn view_projection(&self) -> DMat4 {
        self.projection() * self.view()
    }

    /// Camera-relative world → clip: the view's rotation only. The GPU works in world space
    /// shifted so the camera sits at the origin, which keeps f32 precise at huge coordinates.
    pub fn relative_view_projection(&self) -> DMat4 {
        self.projection() * DMat4::from_quat(self.rotation.inverse())
    }

    /// Last frame's camera-relative view-projection, relative to *this* frame's camera position,
    /// so previous clip positions of camera-relative vertices stay consistent.
    pub fn prev_relative_view_projection(&self) -> DMat4 {
        let shift = DMat4::from_translation(self.position - self.prev_position);
        self.projection() * DMat4::from_quat(self.prev_rotation.inverse()) * shift
    }

    /// World-space ray through pixel `(x, y)` (fractional; 0.5 is a pixel centre), top-left origin.
    pub fn ray(&self, x: f64, y: f64) -> (DVec3, DVec3) {
        let size = self.camera.size.as_dvec2().max(glam::DVec2::ONE);
        let ndc_x = 2.0 * x / size.x - 1.0;
        let ndc_y = 1.0 - 2.0 * y / size.y;
        let tan = (self.camera.fov_y as f64 * 0.5).tan();
        let dir_view = DVec3::new(ndc_x * tan * self.camera.aspect(), ndc_y * tan, -1.0);
        (self.position, (self.rotation * dir_view).normalize())
    }
}

/// Why `extract` left an entity out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Skipped {
    /// The entity left out.
    pub entity: Entity,
    /// Why, as a short phrase for the log.
    pub reason: &'static str,
}

/// Everything one frame renders, as plain data.
#[derive(Clone, Debug, Default)]
pub struct RenderScene {
    /// The clock at this frame.
    pub time: Time,
    /// Every entity with a finite `Transform`, a `Mesh` and a `Material`, in query order.
    pub draws: Draws,
    /// The directional lights with a usable direction, colour and intensity.
    pub directional_lights: Vec<DirectionalLight>,
    /// The point lights with a finite position, colour and intensity and a positive range.
    pub point_lights: Vec<PointLightItem>,
    /// The spot lights with a finite placement, colour and intensity and a positive range.
    pub spot_lights: Vec<SpotLightItem>,
    /// Sum of all `AmbientLight`s (colour × intensity).
    pub ambient: Vec3,
    /// The world's first usable [`Environment`] (light from the sky, and the skybox).
    pub environment: Option<Environment>,
    /// Cameras in ascending `order`.
    pub cameras: Vec<CameraView>,
    /// Entities left out of this frame, with the reason; the renderer logs each once.
    pub skipped: Vec<Skipped>,
}

/// The source of [`Draws::revision`]: unique in the process, so two snapshots share one only
/// when one is a copy of the other.
static NEXT_REVISION: AtomicU64 = AtomicU64::new(1);

/// A snapshot's draws: a `Vec<DrawItem>` (it derefs to one) that also carries what
/// [`extract_into`] vouches for about them, its [`Draws::revision`]. Any mutable access forgets
/// the revision, so draws edited by hand are never trusted to be unchanged.
#[derive(Clone, Default)]
pub struct Draws {
    items: Vec<DrawItem>,
    /// Whether each draw's model mirrors, as [`extract_into`] last wrote it.
    mirrored: Vec<bool>,
    /// 0: unknown.
    revision: u64,
}

impl Draws {
    /// Two snapshots whose draws have the same revision hold the same entities, meshes,
    /// materials, mirroring and skin and morph presence, in the same order (their matrices,
    /// joints, weights and shadow flags may differ): a renderer that derived its batches from
    /// one may reuse them for the other without a look. `None` where it is unknown: draws made
    /// or edited other than by [`extract_into`].
    pub fn revision(&self) -> Option<NonZeroU64> {
        NonZeroU64::new(self.revision)
    }
}

/// As the list of draws (the revision is bookkeeping).
impl std::fmt::Debug for Draws {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(&self.items).finish()
    }
}

impl std::ops::Deref for Draws {
    type Target = Vec<DrawItem>;
    fn deref(&self) -> &Vec<DrawItem> {
        &self.items
    }
}

impl std::ops::DerefMut for Draws {
    /// Edits forget the revision.
    fn deref_mut(&mut self) -> &mut Vec<DrawItem> {
        self.revision = 0;
        &mut self.items
    }
}

impl From<Vec<DrawItem>> for Draws {
    fn from(items: Vec<DrawItem>) -> Self {
        Self {
            items,
            ..Default::default()
        }
    }
}

impl<'a> IntoIterator for &'a Draws {
    type Item = &'a DrawItem;
    type IntoIter = std::slice::Iter<'a, DrawItem>;
    fn into_iter(self) -> Self::IntoIter {
        self.items.iter()
    }
}

impl<'a> IntoIterator for &'a mut Draws {
    type Item = &'a mut DrawItem;
    type IntoIter = std::slice::IterMut<'a, DrawItem>;
    fn into_iter(self) -> Self::IntoIter {
        self.revision = 0;
        self.items.iter_mut()
    }
}

fn new_skin((joints, previous): (&Vec<glam::Mat4>, &[glam::Mat4])) -> Skin {
    Skin {
        joints: joints.clone(),
        previous: previous.to_vec(),
    }
}

fn rigid(transform: &Transform) -> (DVec3, DQuat) {
    (
        transform.translation.as_dvec3(),
        transform.rotation.as_dquat().normalize(),
    )
}

/// The rigid part (position, unit rotation) of a world matrix; scale and shear are dropped.
fn rigid_of(matrix: &DMat4) -> (DVec3, DQuat) {
    let (_, rotation, translation) = matrix.to_scale_rotation_translation();
    (translation, rotation.normalize())
}

/// A drawable's world matrix this frame and last: its tree's [`GlobalTransform`] where it is
/// in one, else its own `Transform` (and `PreviousTransform`). `None` where it cannot be drawn.
fn placement(
    transform: &Transform,
    prev: Option<&PreviousTransform>,
    teleported: Option<&Teleported>,
    global: Option<&GlobalTransform>,
) -> Option<(DMat4, DMat4)> {
    match global {
        Some(g) if g.is_visible() => Some((
            g.matrix(),
            match teleported {
                None => g.previous(),
                Some(_) => g.matrix(),
            },
        )),
        Some(_) => None,
        None if transform.is_finite() => {
            let model = transform.matrix_f64();
            let prev_model = match (prev, teleported) {
                (Some(prev), None) if prev.0.is_finite() => prev.0.as_dmat4(),
                _ => model,
            };
            Some((model, prev_model))
        }
        None => None,
    }
}

fn unplaced_reason(global: Option<&GlobalTransform>, has_parent: bool) -> &'static str {
    match (global, has_parent) {
        (Some(_), _) => "non-finite transform, or below a parent with a zero or non-finite scale",
        // Its Transform is relative to a parent that no propagation has placed it under yet.
        (None, true) => "a child not propagated yet (it appears after the next step)",
        (None, false) => "non-finite transform",
    }
}

/// Takes the per-frame snapshot of `world` at `time`.
pub fn extract(world: &World, time: &Time) -> RenderScene {
    let mut scene = RenderScene::default();
    extract_into(world, time, &mut scene);
    scene
}

/// [`extract`] into an existing snapshot, reusing it: a loop that keeps one `RenderScene`
/// allocates nothing per entity from one frame to the next. Its draws are a table kept in
/// query order and updated in place: a slot that holds the same entity as last frame gets only
/// what changed (the mesh handle and the material are cloned only when they differ, the joint
/// matrices copied into last frame's storage); a slot whose entity changed (one was spawned or
/// despawned before it) is written anew.
pub fn extract_into(world: &World, time: &Time, scene: &mut RenderScene) {
    scene.time = *time;
    scene.directional_lights.clear();
    scene.point_lights.clear();
    scene.spot_lights.clear();
    scene.ambient = Vec3::ZERO;
    scene.cameras.clear();
    scene.environment = None;
    scene.skipped.clear();

    let mut draws = world.query::<(
        Entity,
        &Transform,
        &Mesh,
        &Material,
        Option<&PreviousTransform>,
        Option<&Teleported>,
        Option<&NotShadowCaster>,
        Option<&NotShadowReceiver>,
        Option<&Skin>,
        Option<&MorphWeights>,
        Option<&GlobalTransform>,
        hecs::Satisfies<&Parent>,
    )>();
    // Whether any draw's shape (entity, mesh, material, mirroring, skin or morph presence)
    // differs from the revision's; an unknown revision counts as a change.
    let Draws {
        items,
        mirrored: mirrors_of,
        revision,
    } = &mut scene.draws;
    let mut reshaped = *revision == 0 || mirrors_of.len() != items.len();
    // Unknown while the slots are rewritten (a panic half way leaves nothing vouched for).
    let kept_revision = std::mem::take(revision);
    let mut slot = 0;
    for (
        entity,
        transform,
        mesh,
        material,
        prev,
        teleported,
        not_caster,
        not_receiver,
        skin,
        morph,
        global,
        has_parent,
    ) in draws.iter()
    {
        let placed = match has_parent && global.is_none() {
            true => None,
            false => placement(transform, prev, teleported, global),
        };
        let Some((model, prev_model)) = placed else {
            scene.skipped.push(Skipped {
                entity,
                reason: unplaced_reason(global, has_parent),
            });
            continue;
        };
        let skinned = match skin {
            Some(skin) if mesh.data().is_skinned() => {
                if skin.joints.len() < mesh.joints_needed() || !skin.is_finite() {
                    scene.skipped.push(Skipped {
                        entity,
                        reason: "skin with fewer joint matrices than its mesh's joints, or non-finite ones",
                    });
                    continue;
                }
                // A cut (its own, or an ancestor's in a tree) zeroes the joints' motion too.
                let cut = teleported.is_some() || global.is_some_and(|g| g.is_teleported());
                let previous = match cut {
                    false => skin.previous_or_current(),
                    true => &skin.joints,
                };
                Some((&skin.joints, previous))
            }
            _ => None,
        };
        let (casts_shadows, receives_shadows) = (not_caster.is_none(), not_receiver.is_none());
        let targets = mesh.data().morph_targets.len();
        let morph_cut = teleported.is_some() || global.is_some_and(|g| g.is_teleported());
        let morphed = (targets > 0).then(|| {
            let (weights, previous) = match morph {
                Some(m) if morph_cut => (&m.weights[..], &m.weights[..]),
                Some(m) => (&m.weights[..], m.previous_or_current()),
                None => (&[][..], &[][..]),
            };
            (weights, previous)
        });
        // Only the weights the draw uses count: its targets' of this frame and of the one
        // it blurs from.
        let usable = |w: &[f32]| {
            w.iter()
                .take(targets)
                .all(|w| w.abs() <= MORPH_WEIGHT_LIMIT)
        };
        if morphed.is_some_and(|(now, before)| !usable(now) || !usable(before)) {
            scene.skipped.push(Skipped {
                entity,
                reason: "morph weights NaN or past ±16",
            });
            continue;
        }
        let set_morph = |kept: &mut Option<MorphWeights>| match morphed {
            Some((weights, previous)) => {
                let m = kept.get_or_insert_with(MorphWeights::default);
                usable_weights(weights, targets, &mut m.weights);
                usable_weights(previous, targets, &mut m.previous);
            }
            None => *kept = None,
        };
        let mirrored = mirrors(&model);
        match mirrors_of.get_mut(slot) {
            Some(m) => {
                reshaped |= *m != mirrored;
                *m = mirrored;
            }
            None => {
                mirrors_of.push(mirrored);
                reshaped = true;
            }
        }
        match items.get_mut(slot) {
            Some(draw) if draw.entity == entity => {
                if draw.mesh.id() != mesh.id() {
                    draw.mesh = mesh.clone();
                    reshaped = true;
                }
                if draw.material != *material {
                    draw.material.clone_from(material);
                    reshaped = true;
                }
                reshaped |= draw.skin.is_some() != skinned.is_some();
                reshaped |= draw.morph.is_some() != morphed.is_some();
                draw.model = model;
                draw.prev_model = prev_model;
                draw.casts_shadows = casts_shadows;
                draw.receives_shadows = receives_shadows;
                match (&mut draw.skin, skinned) {
                    (Some(kept), Some((joints, previous))) => {
                        kept.joints.clone_from(joints);
                        kept.previous.clear();
                        kept.previous.extend_from_slice(previous);
                    }
                    (kept, skinned) => *kept = skinned.map(new_skin),
                }
                set_morph(&mut draw.morph);
            }
            kept => {
                reshaped = true;
                let draw = DrawItem {
                    entity,
                    mesh: mesh.clone(),
                    material: material.clone(),
                    model,
                    prev_model,
                    casts_shadows,
                    receives_shadows,
                    skin: skinned.map(new_skin),
                    morph: None,
                };
                let mut draw = draw;
                set_morph(&mut draw.morph);
                match kept {
                    Some(kept) => *kept = draw,
                    None => items.push(draw),
                }
            }
        }
        slot += 1;
    }
    reshaped |= slot != items.len();
    items.truncate(slot);
    mirrors_of.truncate(slot);
    *revision = match reshaped {
        true => NEXT_REVISION.fetch_add(1, Ordering::Relaxed),
        false => kept_revision,
    };

    for (entity, light) in world.query::<(Entity, &DirectionalLight)>().iter() {
        let ok = light.direction.is_finite()
            && light.direction.length_squared() > 0.0
            && light.color.is_finite()
            && light.intensity.is_finite();
        if ok {
            scene.directional_lights.push(*light);
        } else {
            scene.skipped.push(Skipped {
                entity,
                reason: "directional light with a zero or non-finite direction, colour or intensity",
            });
        }
    }

    let mut point_lights =
        world.query::<(Entity, &PointLight, &Transform, Option<&GlobalTransform>)>();
    for (entity, light, transform, global) in point_lights.iter() {
        let position = match global {
            Some(g) if g.is_visible() => g.matrix().w_axis.truncate(),
            Some(_) => glam::DVec3::NAN,
            None => transform.translation.as_dvec3(),
        };
        let ok = position.is_finite()
            && light.color.is_finite()
            && light.intensity.is_finite()
            && !light.range.is_nan()
            && light.range > 0.0;
        if ok {
            scene.point_lights.push(PointLightItem {
                entity,
                position,
                light: *light,
            });
        } else {
            scene.skipped.push(Skipped {
                entity,
                reason: "point light with a non-finite position, colour or intensity, or a range ≤ 0",
            });
        }
    }

    let mut spot_lights =
        world.query::<(Entity, &SpotLight, &Transform, Option<&GlobalTransform>)>();
    for (entity, light, transform, global) in spot_lights.iter() {
        let (position, forward) = match global {
            Some(g) if g.is_visible() => {
                let m = g.matrix();
                (m.w_axis.truncate(), -m.z_axis.truncate())
            }
            Some(_) => (DVec3::NAN, DVec3::NAN),
            None => (
                transform.translation.as_dvec3(),
                transform.rotation.as_dquat() * DVec3::NEG_Z,
            ),
        };
        let direction = forward.try_normalize().unwrap_or(DVec3::NAN);
        let ok = position.is_finite()
            && direction.is_finite()
            && light.color.is_finite()
            && light.intensity.is_finite()
            && !light.range.is_nan()
            && light.range > 0.0;
        if ok {
            scene.spot_lights.push(SpotLightItem {
                entity,
                position,
                direction,
                light: *light,
            });
        } else {
            scene.skipped.push(Skipped {
                entity,
                reason: "spot light with a non-finite placement, colour or intensity, or a range ≤ 0",
            });
        }
    }

    for ambient in world.query::<&AmbientLight>().iter() {
        if (ambient.color * ambient.intensity).is_finite() {
            scene.ambient += ambient.color * ambient.intensity;
        }
    }

    for (entity, environment) in world.query::<(Entity, &Environment)>().iter() {
        let reason = if !environment.is_usable() {
            "environment with a non-finite or negative intensity, or a non-finite rotation"
        } else if scene.environment.is_some() {
            "a second Environment (a world has one; the first is used)"
        } else {
            // Cloning shares the map's texels.
            scene.environment = Some(environment.clone());
            continue;
        };
        scene.skipped.push(Skipped { entity, reason });
    }

    let mut cameras = world.query::<(
        Entity,
        &Camera,
        &Transform,
        Option<&PreviousTransform>,
        Option<&Teleported>,
        Option<&GlobalTransform>,
    )>();
    for (entity, camera, transform, prev, teleported, global) in cameras.iter() {
        let placed = match global {
            Some(g) if g.is_visible() => {
                let now = rigid_of(&g.matrix());
                let before = match teleported {
                    None => rigid_of(&g.previous()),
                    Some(_) => now,
                };
                // A zero scale or a degenerate matrix has no rotation to take.
                let ok = |(p, r): (DVec3, DQuat)| p.is_finite() && r.is_finite();
                (ok(now) && ok(before)).then_some((now, before))
            }
            Some(_) => None,
            None if transform.is_finite() && transform.rotation.length_squared() >= 1e-12 => {
                let now = rigid(transform);
                let before = match (prev, teleported) {
                    (Some(prev), None) if prev.0.is_finite() => {
                        let (_, r, t) = prev.0.to_scale_rotation_translation();
                        (t.as_dvec3(), r.as_dquat().normalize())
                    }
                    _ => now,
                };
                Some((now, before))
            }
            None => None,
        };
        let Some(((position, rotation), (prev_position, prev_rotation))) = placed else {
            scene.skipped.push(Skipped {
                entity,
                reason: match global {
                    Some(_) => "camera with a zero or non-finite scale or transform, or below one",
                    None => "camera with a non-finite transform",
                },
            });
            continue;
        };
        scene.cameras.push(CameraView {
            entity,
            camera: camera.clone(),
            position,
            rotation,
            prev_position,
            prev_rotation,
            lens_shift: jitter_shift(camera, time.frame),
            cut: teleported.is_some() || global.is_some_and(|g| g.is_teleported()),
        });
    }
    scene
        .cameras
        .sort_by_key(|c| (c.camera.order, c.entity.id()));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::MeshData;

    #[test]
    fn extract_snapshots_and_skips_bad_entities() {
        let mut world = World::new();
        let mesh = Mesh::new(MeshData::cube());
        let good = world.spawn((Transform::default(), mesh.clone(), Material::default()));
        let bad = world.spawn((
            Transform::from_translation(Vec3::new(f32::NAN, 0.0, 0.0)),
            mesh,
            Material::default(),
        ));
        world.spawn((DirectionalLight::default(),));
        world.spawn((DirectionalLight {
            direction: Vec3::ZERO,
            ..Default::default()
        },));
        world.spawn((PointLight::default(), Transform::from_translation(Vec3::Y)));
        world.spawn((AmbientLight::default(),));
        world.spawn((AmbientLight::default(),));
        world.spawn((
            Camera {
                order: 1,
                ..Default::default()
            },
            Transform::looking_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y),
        ));
        world.spawn((Camera::default(), Transform::default()));

        let scene = extract(&world, &Time::default());
        assert_eq!(scene.draws.len(), 1);
        assert_eq!(scene.draws[0].entity, good);
        assert_eq!(scene.draws[0].prev_model, scene.draws[0].model);
        assert!(scene.skipped.iter().any(|s| s.entity == bad));
        assert_eq!(scene.directional_lights.len(), 1);
        assert_eq!(scene.point_lights.len(), 1);
        assert_eq!(scene.ambient, Vec3::splat(2.0));
        assert_eq!(scene.cameras.len(), 2);
        assert_eq!(scene.cameras[0].camera.order, 0);
        assert_eq!(scene.skipped.len(), 2);
    }

    /// A snapshot updated in place, frame after frame, is the snapshot taken afresh: through
    /// motion, a material or mesh swap, a skin gained and lost, and spawns and despawns that
    /// shift the table's slots.
    #[test]
    fn extract_into_a_kept_snapshot_equals_a_fresh_one() {
        let mut world = World::new();
        let cube = Mesh::new(MeshData::cube());
        let plane = Mesh::new(MeshData::plane(2.0, 1));
        let mut spawned: Vec<Entity> = (0..6)
            .map(|i| {
                world.spawn((
                    Transform::from_translation(Vec3::X * i as f32),
                    cube.clone(),
                    Material::color(Vec3::splat(0.1 * i as f32)),
                ))
            })
            .collect();
        let mut time = Time::default();
        let mut kept = RenderScene::default();
        let check = |world: &World, time: &Time, kept: &mut RenderScene, what: &str| {
            extract_into(world, time, kept);
            let fresh = extract(world, time);
            assert_eq!(format!("{kept:?}"), format!("{fresh:?}"), "after {what}");
            assert_eq!(kept.draws.mirrored, fresh.draws.mirrored, "after {what}");
        };
        check(&world, &time, &mut kept, "the first frame");
        crate::step(&mut world, &mut time, |world, _| {
            for transform in world.query_mut::<&mut Transform>() {
                transform.translation.y += 1.0;
            }
        });
        check(&world, &time, &mut kept, "a move");
        *world.get::<&mut Material>(spawned[2]).unwrap() = Material::color(Vec3::X);
        *world.get::<&mut Mesh>(spawned[3]).unwrap() = plane.clone();
        let _ = world.insert_one(spawned[4], NotShadowCaster);
        check(
            &world,
            &time,
            &mut kept,
            "a material, a mesh and a flag changed",
        );
        world.despawn(spawned.remove(0)).unwrap();
        check(&world, &time, &mut kept, "the first draw despawned");
        spawned.push(world.spawn((Transform::default(), cube.clone(), Material::default())));
        check(&world, &time, &mut kept, "a draw spawned");
        let skinned = world.spawn((
            Transform::default(),
            Mesh::new(MeshData::two_joint_cube()),
            Material::default(),
            Skin::new(vec![glam::Mat4::IDENTITY; 2]),
        ));
        check(&world, &time, &mut kept, "a skinned draw spawned");
        world.get::<&mut Skin>(skinned).unwrap().joints[1] = glam::Mat4::from_translation(Vec3::Y);
        check(&world, &time, &mut kept, "a joint moved");
        let _ = world.remove_one::<Skin>(skinned);
        check(&world, &time, &mut kept, "the skin removed");
        for e in spawned {
            world.despawn(e).unwrap();
        }
        check(&world, &time, &mut kept, "all but one despawned");
    }

    /// The draws' revision stays while things only move and changes with anything that shapes
    /// the renderer's batches; an edit by hand forgets it.
    #[test]
    fn the_draws_revision_changes_exactly_with_their_shapes() {
        let mut world = World::new();
        let cube = Mesh::new(MeshData::cube());
        let spawned: Vec<Entity> = (0..4)
            .map(|i| {
                world.spawn((
                    Transform::from_translation(Vec3::X * i as f32),
                    cube.clone(),
                    Material::color(Vec3::splat(0.2)),
                ))
            })
            .collect();
        let time = Time::default();
        let mut kept = RenderScene::default();
        assert_eq!(
            kept.draws.revision(),
            None,
            "a new snapshot vouches for nothing"
        );
        extract_into(&world, &time, &mut kept);
        let mut last = kept
            .draws
            .revision()
            .expect("extract vouches for its draws");
        let mut next = |world: &World, kept: &mut RenderScene, changes: bool, what: &str| {
            extract_into(world, &time, kept);
            let now = kept
                .draws
                .revision()
                .expect("extract vouches for its draws");
            assert_eq!(now != last, changes, "{what}");
            last = now;
        };
        let moved = |world: &mut World, by: Vec3| {
            for t in world.query_mut::<&mut Transform>() {
                t.translation += by;
                t.rotation *= glam::Quat::from_rotation_y(0.3);
            }
        };
        moved(&mut world, Vec3::Y);
        next(&world, &mut kept, false, "a move");
        world.get::<&mut Transform>(spawned[1]).unwrap().scale.x = -1.0;
        next(&world, &mut kept, true, "a draw mirrored");
        next(&world, &mut kept, false, "nothing");
        *world.get::<&mut Material>(spawned[2]).unwrap() = Material::color(Vec3::X);
        next(&world, &mut kept, true, "a material");
        *world.get::<&mut Mesh>(spawned[2]).unwrap() = Mesh::new(MeshData::cube());
        next(
            &world,
            &mut kept,
            true,
            "a mesh (same data, another handle)",
        );
        // The flag moves the last entity to an archetype of its own, iterated last: the order
        // stays, so only the flag, which is read every frame, changed.
        let _ = world.insert_one(spawned[3], NotShadowCaster);
        next(&world, &mut kept, false, "a shadow flag (read every frame)");
        world.despawn(spawned[3]).unwrap();
        next(&world, &mut kept, true, "the last draw despawned");
        world.despawn(spawned[0]).unwrap();
        next(&world, &mut kept, true, "the first draw despawned");
        world.spawn((Transform::default(), cube.clone(), Material::default()));
        next(&world, &mut kept, true, "a draw spawned");
        let skinned = world.spawn((
            Transform::default(),
            Mesh::new(MeshData::two_joint_cube()),
            Material::default(),
            Skin::new(vec![glam::Mat4::IDENTITY; 2]),
        ));
        next(&world, &mut kept, true, "a skinned draw spawned");
        world.get::<&mut Skin>(skinned).unwrap().joints[1] = glam::Mat4::from_translation(Vec3::Y);
        next(&world, &mut kept, false, "a joint moved");
        let _ = world.remove_one::<Skin>(skinned);
        next(&world, &mut kept, true, "the skin removed");

        // A copy shares the revision; an edit through the draws forgets it.
        let mut copy = kept.clone();
        assert_eq!(copy.draws.revision(), kept.draws.revision());
        copy.draws[0].material = Material::color(Vec3::Z);
        assert_eq!(copy.draws.revision(), None, "an edited copy is vouched for");
        for d in &mut kept.draws {
            d.casts_shadows = false;
        }
        assert_eq!(kept.draws.revision(), None, "edited draws are vouched for");
        next(&world, &mut kept, true, "extracting over edited draws");
    }

    #[test]
    fn camera_ray_through_centre_looks_forward() {
        let view = CameraView {
            entity: World::new().spawn(()),
            camera: Camera::default().with_size(100, 50),
            position: DVec3::new(1.0, 2.0, 3.0),
            rotation: DQuat::IDENTITY,
            prev_position: DVec3::ZERO,
            prev_rotation: DQuat::IDENTITY,
            lens_shift: DVec2::ZERO,
            cut: false,
        };
        let (o, d) = view.ray(50.0, 25.0);
        assert_eq!(o, view.position);
        assert!((d - DVec3::NEG_Z).length() < 1e-12);
        // The ray through a pixel projects back to that pixel.
        let (_, d) = view.ray(10.0, 40.0);
        let clip = view.view_projection() * (view.position + d * 7.0).extend(1.0);
        let ndc = clip.truncate() / clip.w;
        let px = ((ndc.x + 1.0) * 50.0, (1.0 - ndc.y) * 25.0);
        assert!((px.0 - 10.0).abs() < 1e-9 && (px.1 - 40.0).abs() < 1e-9);
        assert!(ndc.z > 0.0 && ndc.z < 1.0);
    }
}
