//! The scene graph: a [`Parent`] link on a child, the [`Children`] the engine keeps on the
//! parent, a [`Name`], and the [`GlobalTransform`] that [`propagate_transforms`] computes down
//! each tree in f64.
//!
//! A child's `Transform` is relative to its parent; an entity without a `Parent` is placed in
//! the world by its `Transform`, as before. Only entities in a tree (with a parent or with
//! children) carry a `GlobalTransform`, so a world without hierarchy pays nothing for it.
//!
//! Rules, each tested:
//! - A link that would close a cycle is refused by [`set_parent`]; a cycle made by inserting
//!   `Parent` components directly is broken at propagation (one link removed, with an error
//!   line), never followed.
//! - Despawning a parent despawns its subtree: at once with [`despawn_tree`], or at the next
//!   propagation for a parent despawned with `World::despawn` (a child never outlives it).
//! - A parent with a zero or non-finite scale, or a non-finite transform, leaves its
//!   descendants unrendered (the snapshot lists each as skipped, which the renderer logs).
//! - Propagation walks trees with an explicit stack: a chain of any depth is fine.
//! - A child moves with its parents: its previous global transform is last frame's, so motion
//!   blur sees the sum of every ancestor's motion; a `Teleported` ancestor teleports it too.
//!
//! Edits to a `Transform` reach the `GlobalTransform`s below it at the next [`crate::step`]
//! (or call [`propagate_transforms`] yourself).

use glam::DMat4;
use hecs::{Entity, World};

use crate::transform::{PreviousTransform, Teleported, Transform};

/// Makes its entity a child of the given entity: its `Transform` is then relative to the
/// parent's global transform. Set with [`set_parent`] to have a cycle refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Parent(pub Entity);

/// The children of an entity, kept by the engine from the children's [`Parent`] links (in
/// entity id order); read it, never write it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Children(Vec<Entity>);

impl Children {
    /// The child entities.
    pub fn as_slice(&self) -> &[Entity] {
        &self.0
    }
}

/// A local transform that `Transform`'s translation, rotation and scale cannot hold (a shear,
/// as a glTF node's `matrix` may have): where an entity has one, propagation uses it in place
/// of its `Transform`, which stays as its nearest decomposition (for the inspector). An entity
/// with one is always given a [`GlobalTransform`], in a tree or not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalMatrix(pub DMat4);

/// A human-readable name (the inspector shows it; glTF node names load into it).
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Name(pub String);

impl Name {
    /// A name from anything string-like.
    pub fn new(name: impl Into<String>) -> Self {
        Self(name.into())
    }
}

/// An entity's world matrix in a tree (f64), this frame and last, written by
/// [`propagate_transforms`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlobalTransform {
    matrix: DMat4,
    previous: DMat4,
    /// The parent this was computed under (`None` for a root).
    parent: Option<Entity>,
    /// The local transform it was computed from: unchanged, and under an unchanged parent,
    /// the matrix is not recomputed.
    local: Transform,
    /// The [`LocalMatrix`] it was computed from, where it has one.
    local_matrix: Option<DMat4>,
    /// False where an ancestor has a zero or non-finite scale or a non-finite transform, or
    /// this entity's own transform is non-finite.
    visible: bool,
    /// Its own local transform and its matrix are finite (worked out when they change).
    finite: bool,
    /// It or an ancestor is `Teleported` this frame.
    teleported: bool,
    /// Not computed yet: the first computation sets `previous` too (no motion on arrival).
    fresh: bool,
    /// Its parent changed: recompute even where the local transform did not change.
    dirty: bool,
}

impl GlobalTransform {
    fn new(parent: Option<Entity>) -> Self {
        Self {
            matrix: DMat4::IDENTITY,
            previous: DMat4::IDENTITY,
            parent,
            local: Transform::IDENTITY,
            local_matrix: None,
            visible: false,
            finite: false,
            teleported: false,
            fresh: true,
            dirty: true,
        }
    }

    /// Model → world, this frame.
    pub fn matrix(&self) -> DMat4 {
        self.matrix
    }

    /// Model → world, last frame (this frame's on arrival in the tree and on a teleport).
    pub fn previous(&self) -> DMat4 {
        self.previous
    }

    /// Whether it can be drawn: false where an ancestor has a zero or non-finite scale or a
    /// non-finite transform, or its own transform is non-finite.
    pub fn is_visible(&self) -> bool {
        self.visible
    }

    /// Whether it or an ancestor was `Teleported` this frame (a cut: no motion, and a camera's
    /// history effects restart).
    pub fn is_teleported(&self) -> bool {
        self.teleported
    }

    /// Keeps this frame's matrix as last frame's; [`crate::step`] calls it before moving things.
    pub(crate) fn roll(&mut self) {
        self.previous = self.matrix;
    }
}

/// Why a hierarchy edit was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum HierarchyError {
    /// The link would make an entity its own ancestor.
    #[error(
        "{child:?} cannot be a child of {parent:?}: {child:?} is {parent:?} or one of its ancestors"
    )]
    Cycle {
        /// The entity that was to become a child.
        child: Entity,
        /// The entity that was to become its parent.
        parent: Entity,
    },
    /// The child or the parent does not exist.
    #[error("{0:?} does not exist")]
    NoSuchEntity(Entity),
}

/// Makes `child` a child of `parent`, refusing a link that would close a cycle.
pub fn set_parent(world: &mut World, child: Entity, parent: Entity) -> Result<(), HierarchyError> {
    for e in [child, parent] {
        if !world.contains(e) {
            return Err(HierarchyError::NoSuchEntity(e));
        }
    }
    // Walk up from the parent; at most one step per entity, so a cycle already in the world
    // (from inserted components) cannot hang this.
    let mut at = Some(parent);
    let mut steps = 0;
    while let Some(e) = at {
        if e == child || steps > world.len() {
            return Err(HierarchyError::Cycle { child, parent });
        }
        at = world.get::<&Parent>(e).ok().map(|p| p.0);
        steps += 1;
    }
    world
        .insert_one(child, Parent(parent))
        .map_err(|_| HierarchyError::NoSuchEntity(child))
}

/// Makes `child` a root again (its `Transform` is then in world space). Nothing happens where
/// it has no parent.
pub fn remove_parent(world: &mut World, child: Entity) {
    let _ = world.remove_one::<Parent>(child);
}

/// Despawns each of `roots` and every entity below them.
pub fn despawn_trees(world: &mut World, roots: &[Entity]) {
    let children = children_map(&parent_links(world));
    let mut doomed: rustc_hash::FxHashSet<Entity> = Default::default();
    let mut stack = roots.to_vec();
    while let Some(e) = stack.pop() {
        // A cycle below a root meets a doomed entity again and stops there.
        if doomed.insert(e)
            && let Some(kids) = children.get(&e)
        {
            stack.extend(kids);
        }
    }
    let mut doomed: Vec<Entity> = doomed.into_iter().collect();
    doomed.sort_by_key(|e| e.id());
    for e in doomed {
        let _ = world.despawn(e);
    }
}

/// Despawns `root` and every entity below it.
pub fn despawn_tree(world: &mut World, root: Entity) {
    despawn_trees(world, &[root]);
}

fn parent_links(world: &World) -> Vec<(Entity, Entity)> {
    world
        .query::<(Entity, &Parent)>()
        .iter()
        .map(|(e, p)| (e, p.0))
        .collect()
}

fn children_map(links: &[(Entity, Entity)]) -> rustc_hash::FxHashMap<Entity, Vec<Entity>> {
    let mut map: rustc_hash::FxHashMap<Entity, Vec<Entity>> = Default::default();
    for &(child, parent) in links {
        map.entry(parent).or_default().push(child);
    }
    for kids in map.values_mut() {
        kids.sort_by_key(|e| e.id());
    }
    map
}

/// How the links changed since the last propagation.
enum Links {
    /// Not at all.
    Unchanged,
    /// Only new children (child, parent) of entities already in a tree: they join without a
    /// rebuild.
    Joined(Vec<(Entity, Entity)>),
    /// Anything else: a changed or removed `Parent`, a new link below a new entity, a new
    /// `LocalMatrix`. (A parent that no longer exists shows as a tree the walk cannot reach.)
    Changed,
}

fn link_changes(world: &World) -> Links {
    let mut joined = Vec::new();
    for (child, parent, global) in world
        .query::<(Entity, &Parent, Option<&GlobalTransform>)>()
        .iter()
    {
        match global {
            Some(g) if g.parent == Some(parent.0) => {}
            Some(_) => return Links::Changed,
            None => joined.push((child, parent.0)),
        }
    }
    let detached = world
        .query::<&GlobalTransform>()
        .without::<&Parent>()
        .iter()
        .any(|g| g.parent.is_some());
    let matrices = world
        .query::<&LocalMatrix>()
        .without::<&GlobalTransform>()
        .iter()
        .next()
        .is_some();
    if detached || matrices {
        return Links::Changed;
    }
    if joined.is_empty() {
        return Links::Unchanged;
    }
    // A new child cannot close a cycle: it is in no tree, so nothing in one is below it. Its
    // parent must already be placed in a tree (not another newcomer, not a lone entity).
    let placed = joined
        .iter()
        .all(|&(_, parent)| world.get::<&GlobalTransform>(parent).is_ok());
    if placed {
        Links::Joined(joined)
    } else {
        Links::Changed
    }
}

/// Adds new leaves to their parents' trees: each gets a fresh global transform, and its
/// parent's `Children` take it in at its place in id order, as a rebuild would.
fn join(world: &mut World, mut joined: Vec<(Entity, Entity)>) {
    joined.sort_by_key(|(child, _)| child.id());
    for (child, parent) in joined {
        let _ = world.insert_one(child, GlobalTransform::new(Some(parent)));
        let listed = match world.get::<&mut Children>(parent) {
            Ok(mut children) => {
                let at = children.0.partition_point(|e| e.id() < child.id());
                children.0.insert(at, child);
                true
            }
            Err(_) => false,
        };
        if !listed {
            let _ = world.insert_one(parent, Children(vec![child]));
        }
    }
}

/// Rebuilds `Children` and the set of entities with a `GlobalTransform` from the `Parent`
/// links: despawns the subtrees of parents that no longer exist and breaks cycles.
fn rebuild(world: &mut World) {
    let mut links = parent_links(world);
    // Orphans: their parent is gone, so they go too (with everything below them).
    let orphans: Vec<Entity> = links
        .iter()
        .filter(|(_, p)| !world.contains(*p))
        .map(|(c, _)| *c)
        .collect();
    if !orphans.is_empty() {
        log::debug!(
            "despawning {} subtrees whose parent was despawned",
            orphans.len()
        );
        despawn_trees(world, &orphans);
        links = parent_links(world);
    }
    // Cycles: every entity reachable from a root is fine; one link of each cycle among the
    // rest is removed (the first entity met twice walking up becomes a root).
    let parent_of: rustc_hash::FxHashMap<Entity, Entity> = links.iter().copied().collect();
    let mut placed: rustc_hash::FxHashSet<Entity> = Default::default();
    let mut broken = Vec::new();
    let mut path: rustc_hash::FxHashSet<Entity> = Default::default();
    for &(child, _) in &links {
        path.clear();
        let mut at = child;
        loop {
            if placed.contains(&at) {
                break;
            }
            if !path.insert(at) {
                broken.push(at);
                break;
            }
            match parent_of.get(&at) {
                Some(&p) => at = p,
                None => break, // a root
            }
        }
        placed.extend(path.iter().copied());
    }
    for e in &broken {
        log::error!("{e:?}: its Parent link closed a cycle; the link was removed (it is a root)");
        let _ = world.remove_one::<Parent>(*e);
    }
    if !broken.is_empty() {
        links = parent_links(world);
    }
    let parent_of: rustc_hash::FxHashMap<Entity, Entity> = links.iter().copied().collect();

    let children = children_map(&links);
    let stale: Vec<Entity> = world
        .query::<(Entity, &Children)>()
        .iter()
        .filter(|(e, _)| !children.contains_key(e))
        .map(|(e, _)| e)
        .collect();
    for e in stale {
        let _ = world.remove_one::<Children>(e);
    }
    let lone_matrices: rustc_hash::FxHashSet<Entity> = world
        .query::<(Entity, &LocalMatrix)>()
        .iter()
        .map(|(e, _)| e)
        .filter(|e| !parent_of.contains_key(e) && !children.contains_key(e))
        .collect();
    let mut in_tree: Vec<(Entity, Option<Entity>)> = links
        .iter()
        .map(|&(c, p)| (c, Some(p)))
        .chain(
            children
                .keys()
                .filter(|p| !parent_of.contains_key(p))
                .map(|&p| (p, None)),
        )
        .chain(lone_matrices.iter().map(|&e| (e, None)))
        .collect();
    in_tree.sort_by_key(|(e, _)| e.id());
    let leaving: Vec<Entity> = world
        .query::<(Entity, &GlobalTransform)>()
        .iter()
        .filter(|(e, _)| !parent_of.contains_key(e) && !children.contains_key(e))
        .filter(|(e, _)| !lone_matrices.contains(e))
        .map(|(e, _)| e)
        .collect();
    for e in leaving {
        leave_tree(world, e);
    }
    for (e, parent) in in_tree {
        let global = match world.get::<&GlobalTransform>(e) {
            // Kept (its motion history too), recomputed below its new parent.
            Ok(g) => GlobalTransform {
                parent,
                dirty: true,
                ..*g
            },
            Err(_) => GlobalTransform::new(parent),
        };
        let _ = world.insert_one(e, global);
    }
    let mut children: Vec<(Entity, Vec<Entity>)> = children.into_iter().collect();
    children.sort_by_key(|(e, _)| e.id());
    for (parent, kids) in children {
        let _ = world.insert_one(parent, Children(kids));
    }
}

/// What a node hands its children.
#[derive(Clone, Copy)]
struct Inherited {
    /// The parent (`Entity::DANGLING` above the roots).
    parent: Entity,
    matrix: DMat4,
    /// The parent's matrix changed this frame.
    changed: bool,
    /// The parent and every ancestor are drawable and have a non-zero scale.
    visible: bool,
    /// The parent or an ancestor is `Teleported` this frame.
    teleported: bool,
}

/// Computes every [`GlobalTransform`] from the local `Transform`s down each tree, in f64.
/// Runs in [`crate::step`] (through [`crate::sync_previous_transforms`]) before extraction; a
/// node whose local transform and parent did not change costs one comparison.
pub fn propagate_transforms(world: &mut World) {
    match link_changes(world) {
        Links::Unchanged => {}
        Links::Joined(joined) => join(world, joined),
        Links::Changed => rebuild(world),
    }
    if !walk_trees(world) {
        // A parent was despawned by itself: its subtree cannot be reached.
        rebuild(world);
        walk_trees(world);
    }
}

/// One pass down every tree; false where some entity of a tree was not reached (a parent is
/// gone). A listed leaf that is gone is let go of by its parent.
fn walk_trees(world: &mut World) -> bool {
    let in_trees = world.query::<&GlobalTransform>().iter().len();
    let roots: Vec<Entity> = world
        .query::<(Entity, &GlobalTransform)>()
        .iter()
        .filter(|(_, g)| g.parent.is_none())
        .map(|(e, _)| e)
        .collect();
    if roots.is_empty() {
        return in_trees == 0;
    }
    let mut reached = 0;
    let root_parent = Inherited {
        parent: Entity::DANGLING,
        matrix: DMat4::IDENTITY,
        changed: false,
        visible: true,
        teleported: false,
    };
    // What each parent hands down is kept once, not once per child: the stack holds the child
    // and the index of its parent's entry.
    let mut handed: Vec<Inherited> = vec![root_parent];
    let mut stack: Vec<(Entity, u32)> = roots.into_iter().map(|r| (r, 0)).collect();
    let mut gone: Vec<(Entity, Entity)> = Vec::new();
    let mut view = world.view_mut::<(
        Option<&Transform>,
        &mut GlobalTransform,
        Option<&Children>,
        Option<&Teleported>,
        Option<&LocalMatrix>,
    )>();
    while let Some((entity, from)) = stack.pop() {
        let from = handed[from as usize];
        // Every node in a tree has a GlobalTransform (rebuild gave it one); one without a
        // Transform sits where its parent is. A listed child that is gone is noted.
        let Some((local, global, children, teleported, matrix)) = view.get_mut(entity) else {
            gone.push((from.parent, entity));
            continue;
        };
        let local = local.unwrap_or(&Transform::IDENTITY);
        reached += 1;
        let matrix = matrix.map(|m| m.0);
        let changed = from.changed
            || global.fresh
            || global.dirty
            || *local != global.local
            || matrix != global.local_matrix;
        if changed {
            global.matrix = from.matrix * matrix.unwrap_or_else(|| local.matrix_f64());
            global.local = *local;
            global.local_matrix = matrix;
            let own_ok = match matrix {
                Some(m) => m.is_finite(),
                None => local.is_finite(),
            };
            global.finite = own_ok && global.matrix.is_finite();
        }
        global.dirty = false;
        global.visible = from.visible && global.finite;
        let teleported = from.teleported || teleported.is_some();
        global.teleported = teleported;
        if global.fresh || teleported {
            global.previous = global.matrix;
        }
        global.fresh = false;
        if let Some(children) = children {
            let degenerate = match matrix {
                Some(m) => m.determinant() == 0.0,
                None => local.scale.cmpeq(glam::Vec3::ZERO).any(),
            };
            let passes = Inherited {
                parent: entity,
                matrix: global.matrix,
                changed,
                visible: global.visible && !degenerate,
                teleported,
            };
            let at = handed.len() as u32;
            handed.push(passes);
            stack.extend(children.0.iter().map(|&c| (c, at)));
        }
    }
    drop(view);
    if reached != in_trees {
        return false; // a subtree lost its parent: a rebuild despawns it
    }
    // Leaves despawned by themselves: their parents let go of them.
    for (parent, child) in gone {
        let emptied = match world.get::<&mut Children>(parent) {
            Ok(mut children) => {
                children.0.retain(|&c| c != child);
                children.0.is_empty()
            }
            Err(_) => false,
        };
        if emptied {
            let _ = world.remove_one::<Children>(parent);
            let alone = world
                .entity(parent)
                .is_ok_and(|e| !e.has::<Parent>() && !e.has::<LocalMatrix>());
            if alone {
                leave_tree(world, parent);
            }
        }
    }
    true
}

/// Takes an entity out of the trees: its `Transform` is world space again, and last frame's
/// placement, in world space, becomes its previous transform (no streak from where its local
/// transform would have put it).
fn leave_tree(world: &mut World, entity: Entity) {
    if let Ok(global) = world.remove_one::<GlobalTransform>(entity)
        && let Ok(mut prev) = world.get::<&mut PreviousTransform>(entity)
    {
        prev.0 = global.previous.as_mat4();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec3, Quat, Vec3};

    fn chain(world: &mut World, n: usize, link: Transform) -> Vec<Entity> {
        let mut chain = vec![world.spawn((link,))];
        for _ in 1..n {
            let e = world.spawn((link,));
            set_parent(world, e, *chain.last().unwrap()).unwrap();
            chain.push(e);
        }
        chain
    }

    #[test]
    fn globals_are_the_f64_product_of_the_chain() {
        let mut world = World::new();
        let links = [
            Transform::from_translation(Vec3::new(1e5, -3.0, 2.5))
                .with_rotation(Quat::from_rotation_y(0.7)),
            Transform::from_translation(Vec3::new(0.001, 2.0, 0.0))
                .with_scale(Vec3::new(2.0, 0.5, 1.0)),
            Transform::from_translation(Vec3::new(-1.0, 0.25, 3.0))
                .with_rotation(Quat::from_rotation_x(-1.1)),
            Transform::from_translation(Vec3::new(0.0, 0.0, 0.003)).with_scale(Vec3::splat(-1.5)),
        ];
        let mut entities = vec![world.spawn((links[0],))];
        for link in &links[1..] {
            let e = world.spawn((*link,));
            set_parent(&mut world, e, *entities.last().unwrap()).unwrap();
            entities.push(e);
        }
        propagate_transforms(&mut world);
        let mut expected = DMat4::IDENTITY;
        for (e, link) in entities.iter().zip(&links) {
            expected *= link.matrix_f64();
            let got = world.get::<&GlobalTransform>(*e).unwrap().matrix();
            let err = (got - expected)
                .to_cols_array()
                .iter()
                .fold(0f64, |m, v| m.max(v.abs()));
            assert!(err < 1e-9, "{e:?}: off by {err}");
            // The far-from-origin parent keeps the child's millimetre offsets (f32 would not).
        }
        let leaf = world.get::<&GlobalTransform>(entities[1]).unwrap().matrix();
        let want = links[0]
            .matrix_f64()
            .transform_point3(DVec3::new(0.001, 2.0, 0.0));
        assert!((leaf.w_axis.truncate() - want).length() < 1e-9);
    }

    #[test]
    fn a_cycle_is_refused_or_broken_never_followed() {
        let mut world = World::new();
        let c = chain(&mut world, 3, Transform::IDENTITY);
        assert_eq!(
            set_parent(&mut world, c[0], c[2]),
            Err(HierarchyError::Cycle {
                child: c[0],
                parent: c[2]
            })
        );
        assert!(set_parent(&mut world, c[1], c[1]).is_err());
        // Inserted behind set_parent's back: broken at propagation.
        world.insert_one(c[0], Parent(c[2])).unwrap();
        let lone = world.spawn((Transform::IDENTITY,));
        world.insert_one(lone, Parent(lone)).unwrap();
        propagate_transforms(&mut world);
        let parents = c
            .iter()
            .filter(|e| world.get::<&Parent>(**e).is_ok())
            .count();
        assert_eq!(parents, 2, "exactly one link of the three-cycle removed");
        assert!(world.get::<&Parent>(lone).is_err());
        for e in c {
            assert!(world.get::<&GlobalTransform>(e).unwrap().is_visible());
        }
    }

    #[test]
    fn deep_chains_and_wide_trees_propagate() {
        let mut world = World::new();
        let c = chain(&mut world, 10_000, Transform::from_translation(Vec3::X));
        propagate_transforms(&mut world);
        let last = world
            .get::<&GlobalTransform>(*c.last().unwrap())
            .unwrap()
            .matrix();
        assert_eq!(last.w_axis.x, 10_000.0);
        let root = world.spawn((Transform::IDENTITY,));
        let kids: Vec<Entity> = (0..100_000)
            .map(|i| {
                world.spawn((
                    Transform::from_translation(Vec3::Y * i as f32),
                    Parent(root),
                ))
            })
            .collect();
        propagate_transforms(&mut world);
        assert_eq!(
            world.get::<&Children>(root).unwrap().as_slice().len(),
            100_000
        );
        let g = world
            .get::<&GlobalTransform>(kids[99_999])
            .unwrap()
            .matrix();
        assert_eq!(g.w_axis.y, 99_999.0);
    }

    #[test]
    fn a_despawned_parent_takes_its_subtree() {
        let mut world = World::new();
        let c = chain(&mut world, 4, Transform::IDENTITY);
        let other = chain(&mut world, 2, Transform::IDENTITY);
        propagate_transforms(&mut world);
        world.despawn(c[1]).unwrap();
        propagate_transforms(&mut world);
        assert!(world.contains(c[0]) && !world.contains(c[2]) && !world.contains(c[3]));
        assert!(world.get::<&Children>(c[0]).is_err(), "no children left");
        assert!(
            world.get::<&GlobalTransform>(c[0]).is_err(),
            "no longer in a tree"
        );
        despawn_tree(&mut world, other[0]);
        assert!(!world.contains(other[0]) && !world.contains(other[1]));
    }

    #[test]
    fn zero_or_nan_scale_hides_the_descendants() {
        for bad in [Vec3::new(1.0, 0.0, 1.0), Vec3::splat(f32::NAN)] {
            let mut world = World::new();
            let c = chain(&mut world, 3, Transform::IDENTITY);
            world.get::<&mut Transform>(c[0]).unwrap().scale = bad;
            propagate_transforms(&mut world);
            let visible = |w: &World, e| w.get::<&GlobalTransform>(e).unwrap().is_visible();
            assert_eq!(
                visible(&world, c[0]),
                bad.is_finite(),
                "a zero scale itself draws"
            );
            assert!(!visible(&world, c[1]) && !visible(&world, c[2]));
            world.get::<&mut Transform>(c[0]).unwrap().scale = Vec3::ONE;
            propagate_transforms(&mut world);
            assert!(
                c.iter().all(|&e| visible(&world, e)),
                "visible again once repaired"
            );
        }
    }

    #[test]
    fn a_detached_child_does_not_streak_and_a_teleported_rig_cuts_its_camera() {
        use crate::{Camera, Material, Mesh, MeshData, Time, extract, step};
        let mut world = World::new();
        let parent = world.spawn((Transform::from_translation(Vec3::X * 1000.0),));
        let child = world.spawn((
            Transform::from_translation(Vec3::Y),
            Mesh::new(MeshData::cube()),
            Material::default(),
        ));
        let camera = world.spawn((Camera::default(), Transform::IDENTITY));
        set_parent(&mut world, child, parent).unwrap();
        set_parent(&mut world, camera, parent).unwrap();
        let mut time = Time::default();
        step(&mut world, &mut time, |_, _| {});
        // Out of the tree, placed where it was in world space: no motion.
        step(&mut world, &mut time, |world, _| {
            remove_parent(world, child);
            world.get::<&mut Transform>(child).unwrap().translation = Vec3::new(1000.0, 1.0, 0.0);
        });
        let scene = extract(&world, &time);
        let draw = scene.draws.iter().find(|d| d.entity == child).unwrap();
        assert_eq!(draw.model, draw.prev_model, "it streaked out of the tree");
        assert!(!scene.cameras[0].cut);
        step(&mut world, &mut time, |world, _| {
            world.insert_one(parent, Teleported).unwrap();
        });
        assert!(
            extract(&world, &time).cameras[0].cut,
            "the rig's cut is the camera's"
        );
    }

    #[test]
    fn a_teleported_parent_zeroes_a_skinned_childs_joint_motion() {
        use crate::{Material, Mesh, MeshData, Skin, Time, extract, step};
        let mut world = World::new();
        let parent = world.spawn((Transform::IDENTITY,));
        let arm = world.spawn((
            Transform::IDENTITY,
            Mesh::new(MeshData::two_joint_cube()),
            Material::default(),
            Skin::new(vec![glam::Mat4::IDENTITY; 2]),
        ));
        set_parent(&mut world, arm, parent).unwrap();
        let mut time = Time::default();
        step(&mut world, &mut time, |_, _| {});
        let bend = |world: &mut World, y: f32| {
            world.get::<&mut Skin>(arm).unwrap().joints[1] =
                glam::Mat4::from_translation(Vec3::Y * y);
        };
        step(&mut world, &mut time, |world, _| bend(world, 1.0));
        let skin = |w: &World| extract(w, &Time::default()).draws[0].skin.clone().unwrap();
        assert_ne!(
            skin(&world).previous,
            skin(&world).joints,
            "the joint moved"
        );
        step(&mut world, &mut time, |world, _| {
            bend(world, 2.0);
            world.insert_one(parent, Teleported).unwrap();
        });
        assert_eq!(skin(&world).previous, skin(&world).joints, "a cut above it");
    }

    #[test]
    fn new_children_join_a_tree_as_a_rebuild_would_place_them() {
        let mut world = World::new();
        let root = world.spawn((Transform::from_translation(Vec3::X),));
        let spare = world.spawn((Transform::from_translation(Vec3::Z * 3.0),));
        let a = world.spawn((Transform::from_translation(Vec3::Y), Parent(root)));
        propagate_transforms(&mut world);
        let late: Vec<Entity> = (0..3)
            .map(|i| world.spawn((Transform::from_translation(Vec3::Z * i as f32), Parent(a))))
            .collect();
        // A lower id than `a`: it must land before it in the root's children.
        world.insert_one(spare, Parent(root)).unwrap();
        assert!(
            matches!(link_changes(&world), Links::Joined(_)),
            "no rebuild for joins"
        );
        propagate_transforms(&mut world);
        let kids = |w: &World, e| w.get::<&Children>(e).unwrap().as_slice().to_vec();
        assert_eq!(kids(&world, root), vec![spare, a]);
        assert_eq!(kids(&world, a), late);
        let at = world
            .get::<&GlobalTransform>(late[2])
            .unwrap()
            .matrix()
            .w_axis;
        assert_eq!((at.x, at.y, at.z), (1.0, 1.0, 2.0));
        let at = world
            .get::<&GlobalTransform>(spare)
            .unwrap()
            .matrix()
            .w_axis;
        assert_eq!((at.x, at.z), (1.0, 3.0));
        // A rebuild from the links alone gives the same lists.
        let before = (kids(&world, root), kids(&world, a));
        rebuild(&mut world);
        assert_eq!((kids(&world, root), kids(&world, a)), before);
        // A child of a newcomer is not a join: the whole is rebuilt (and still right).
        let newcomer = world.spawn((Transform::IDENTITY,));
        world.spawn((Transform::IDENTITY, Parent(newcomer)));
        assert!(matches!(link_changes(&world), Links::Changed));
    }

    #[test]
    fn a_despawned_leaf_is_let_go_of_without_a_rebuild() {
        let mut world = World::new();
        let root = world.spawn((Transform::IDENTITY,));
        let kids: Vec<Entity> = (0..3)
            .map(|_| world.spawn((Transform::IDENTITY, Parent(root))))
            .collect();
        propagate_transforms(&mut world);
        world.despawn(kids[1]).unwrap();
        assert!(walk_trees(&mut world), "a leaf's despawn needs no rebuild");
        let listed = world.get::<&Children>(root).unwrap().as_slice().to_vec();
        assert_eq!(listed, vec![kids[0], kids[2]]);
        world.despawn(kids[0]).unwrap();
        world.despawn(kids[2]).unwrap();
        propagate_transforms(&mut world);
        assert!(world.get::<&Children>(root).is_err());
        assert!(
            world.get::<&GlobalTransform>(root).is_err(),
            "a lone root leaves the trees"
        );
    }

    #[test]
    fn only_what_changed_is_recomputed_and_reparenting_moves_a_child() {
        let mut world = World::new();
        let a = world.spawn((Transform::from_translation(Vec3::X),));
        let b = world.spawn((Transform::from_translation(Vec3::Z * 5.0),));
        let child = world.spawn((Transform::from_translation(Vec3::Y),));
        set_parent(&mut world, child, a).unwrap();
        propagate_transforms(&mut world);
        let at = |w: &World| {
            w.get::<&GlobalTransform>(child)
                .unwrap()
                .matrix()
                .w_axis
                .truncate()
        };
        assert_eq!(at(&world), DVec3::new(1.0, 1.0, 0.0));
        world.get::<&mut Transform>(a).unwrap().translation = Vec3::X * 2.0;
        propagate_transforms(&mut world);
        assert_eq!(
            at(&world),
            DVec3::new(2.0, 1.0, 0.0),
            "the parent's move reaches it"
        );
        set_parent(&mut world, child, b).unwrap();
        propagate_transforms(&mut world);
        assert_eq!(at(&world), DVec3::new(0.0, 1.0, 5.0));
        assert!(world.get::<&Children>(a).is_err());
        remove_parent(&mut world, child);
        propagate_transforms(&mut world);
        assert!(
            world.get::<&GlobalTransform>(child).is_err(),
            "a lone root needs none"
        );
    }
}
