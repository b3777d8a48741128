//! The light counts a lit shader is compiled for. Loops with bounds known when the shader is
//! compiled and light data in uniform arrays cost a fraction of a loop over a storage buffer to a
//! count read at run time (measured with the floor probe's variants on lavapipe: 1.6× against
//! 3.9× the cost of lights as constants), so the counts are part of the pipeline, not uniforms.

use std::fmt;

use glint_scene::RenderScene;

use super::clusters::ClusterGrid;
use crate::frame_lights::{FrameLights, ShadowShader};

/// Light slots past which counts round up to a multiple of [`SLOT_STEP`] (padding slots are
/// dark and out of range), so a scene whose light count changes now and then does not compile a
/// pipeline per count.
const EXACT_SLOTS: u32 = 16;
const SLOT_STEP: u32 = 8;
/// The most lights of one kind kept in a uniform array (32 bytes each: 32 KiB, half of the
/// smallest uniform block WebGPU guarantees). More go to a storage array, still with a constant
/// loop bound.
pub const MAX_UNIFORM_LIGHTS: u32 = 1024;

/// The light slots of one lit pipeline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LightSlots {
    /// Directional light slots: the scene's count, past 16 rounded up to a multiple of 8.
    pub directional: u32,
    /// Point light slots, rounded like `directional`.
    pub point: u32,
    /// Spot light slots, rounded like `directional`.
    pub spot: u32,
    /// Shadows: the casting directional light is slot 0 and the casting point lights the first
    /// point slots, looked up like this.
    pub shadow: Option<ShadowShader>,
    /// Light from the scene's environment (irradiance and the prefiltered cube), and whether its
    /// map is drawn behind the geometry.
    pub environment: Option<EnvironmentShader>,
    /// Point and spot lights culled per cluster of the view ([`super::clusters`]): each
    /// fragment loops over its cluster's lists, the light data sits in storage arrays, and
    /// `point` and `spot` say only whether the scene has lights of the kind (1), so that a
    /// changing number of lights compiles nothing.
    pub clusters: Option<ClusterGrid>,
    /// The camera's ambient occlusion darkens the light from around (`AMBIENT_OCCLUSION`): the
    /// shader reads its target.
    pub ambient_occlusion: bool,
}

/// How a lit shader reads the scene's environment.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct EnvironmentShader {
    /// The map is drawn where no geometry covers the background.
    pub skybox: bool,
}

fn slots(count: usize) -> u32 {
    let n = u32::try_from(count).unwrap_or(u32::MAX / 2);
    if n <= EXACT_SLOTS {
        n
    } else {
        n.div_ceil(SLOT_STEP) * SLOT_STEP
    }
}

impl LightSlots {
    /// The slots of `scene`'s lights and shadows (`lights`: its light table), its point and spot
    /// lights in clusters of `grid` where given and the scene has any.
    pub fn of(scene: &RenderScene, lights: &FrameLights, grid: Option<ClusterGrid>) -> Self {
        let local = !scene.point_lights.is_empty() || !scene.spot_lights.is_empty();
        let clusters = grid.filter(|_| local);
        let count = |n: usize| {
            if clusters.is_some() {
                u32::from(n > 0)
            } else {
                slots(n)
            }
        };
        Self {
            directional: slots(scene.directional_lights.len()),
            point: count(scene.point_lights.len()),
            spot: count(scene.spot_lights.len()),
            clusters,
            shadow: lights.shadow_shader(),
            environment: scene
                .environment
                .as_ref()
                .map(|e| EnvironmentShader { skybox: e.skybox }),
            ambient_occlusion: false,
        }
    }

    /// Light data in uniform arrays (otherwise storage arrays, as always with clusters).
    pub fn uniform(&self) -> bool {
        self.clusters.is_none()
            && self.directional.max(self.point).max(self.spot) <= MAX_UNIFORM_LIGHTS
    }

    /// The WGSL constants the lit shader is compiled with. An array needs at least one element,
    /// so an empty kind keeps one (unread) slot.
    pub fn wgsl_constants(&self) -> String {
        let shadow = self.shadow.map_or(String::new(), |s| s.wgsl_constants());
        // Only a scene with spot lights has their loop (and names their count).
        let spots = if self.spot > 0 {
            format!(
                "const SPOT_COUNT: u32 = {}u;\nconst SPOT_SLOTS: u32 = {}u;\n",
                self.spot, self.spot
            )
        } else {
            String::new()
        };
        // With clusters the point and spot loops run over a cluster's lists, after the
        // shadow-casting slots, which the lists leave out.
        let clusters = self.clusters.map_or(String::new(), |_| {
            let casters = self.shadow.map_or((0, 0), |s| (s.points, s.spots));
            format!(
                "const CLUSTER_POINT_BASE: u32 = {}u;\nconst CLUSTER_SPOT_BASE: u32 = {}u;\n",
                casters.0, casters.1
            )
        });
        format!(
            "const DIRECTIONAL_COUNT: u32 = {}u;\nconst DIRECTIONAL_SLOTS: u32 = {}u;\n\
             const POINT_COUNT: u32 = {}u;\nconst POINT_SLOTS: u32 = {}u;\n{spots}{shadow}{clusters}",
            self.directional,
            self.directional.max(1),
            self.point,
            self.point.max(1),
        )
    }
}

impl fmt::Display for LightSlots {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.clusters.is_some() {
            let kinds = match (self.point > 0, self.spot > 0) {
                (true, true) => "point and spot",
                (true, false) => "point",
                _ => "spot",
            };
            write!(
                f,
                "{} directional light slots; {kinds} lights culled per cluster",
                self.directional
            )?;
        } else {
            write!(
                f,
                "{} directional + {} point{} light slots ({})",
                self.directional,
                self.point,
                if self.spot > 0 {
                    format!(" + {} spot", self.spot)
                } else {
                    String::new()
                },
                if self.uniform() { "uniform" } else { "storage" }
            )?;
        }
        if let Some(s) = self.shadow {
            write!(f, "; shadows: {s}")?;
        }
        match self.environment {
            Some(e) if e.skybox => write!(f, "; environment with a skybox")?,
            Some(_) => write!(f, "; environment")?,
            None => {}
        }
        if self.ambient_occlusion {
            write!(f, "; ambient occlusion")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_are_exact_when_few_and_stepped_when_many() {
        assert_eq!(slots(0), 0);
        assert_eq!(slots(9), 9);
        assert_eq!(slots(16), 16);
        assert_eq!(slots(17), 24);
        assert_eq!(slots(300), 304);
        let many = LightSlots {
            directional: 1,
            point: slots(5000),
            spot: 0,
            shadow: None,
            environment: None,
            clusters: None,
            ambient_occlusion: false,
        };
        assert!(!many.uniform());
        assert!(LightSlots::default().uniform());
    }
}
