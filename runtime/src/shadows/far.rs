//! The terrain's shadow past the cascades (`shaders/shadows/far.wgsl`): a map over the whole
//! terrain of the height below which a point is in the terrain's shadow, marched from the height map
//! toward the sun in compute, rebuilt only when the sun moves. The lighting reads it past the last
//! cascade and blends into it over the last cascade's blend band (`shaders/shadows/sample.wgsl`),
//! so the hills' shadows go on to the horizon instead of stopping where the cascades end.
//!
//! Made only for a pack with a terrain whose sun casts; other packs bind a 1x1 stand-in the shader
//! never reads (`far_enabled` 0).

use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Vec3};

use crate::frame_data::gpu_struct;
use crate::shaders::{GroupLayout, Program, Resource, ShaderFile, binding, shader_file};

const FAR_WGSL: ShaderFile = shader_file("shadows/far.wgsl");

/// The far map's bake: its parameters, the terrain's heights, the map it writes.
pub const FAR_SHADOW: GroupLayout = GroupLayout {
    label: "shadows.far",
    bindings: &[
        binding("far", Resource::Uniform("FarShadowBake")),
        binding("terrain_heights", Resource::UintTexture),
        binding("far_shadow_out", Resource::LutStorage),
    ],
};

gpu_struct! {
    #[repr(C)]
    #[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
    pub struct FarShadowBake {
        pub to_sun_xz: [f32; 2],
        pub tan_elevation: f32,
        pub texel_m: f32,
        pub size: [u32; 2],
        pub heights_size: [u32; 2],
        pub spacing_m: f32,
        pub height_scale_m: f32,
        pub height_offset_m: f32,
        pub max_height_m: f32,
        pub near_m: f32,
        pub step_fraction: f32,
        pub steps: u32,
        pub _pad: u32,
    }
}
const _: () = assert!(std::mem::size_of::<FarShadowBake>() == 64);

impl Program {
    pub fn far_shadow() -> Self {
        Program {
            label: "shadows.far",
            files: vec![FAR_WGSL],
            groups: vec![FAR_SHADOW],
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FarShadowSettings {
    /// False: no shadow past the cascades.
    pub enabled: bool,
    /// Texels across the map's longer side (the whole terrain).
    pub resolution: u32,
    /// Height samples toward the sun the lighting marches at each receiver (the near terrain, whose
    /// shadows are finer than the map); the map holds what farther terrain casts.
    pub near_samples: u32,
    /// The map's march: steps at most, each `step_fraction` of the distance so far, at least one
    /// height sample apart.
    pub steps: u32,
    pub step_fraction: f32,
    /// Metres a receiver may stand below the shadow's top and still be lit (the map's interpolation
    /// between texels), plus this many texels' rise at the sun's elevation.
    pub bias_m: f32,
    pub bias_texels: f32,
}

impl Default for FarShadowSettings {
    fn default() -> Self {
        FarShadowSettings {
            enabled: true,
            resolution: 256,
            near_samples: 16,
            steps: 320,
            step_fraction: 0.02,
            bias_m: 0.0,
            bias_texels: 0.0,
        }
    }
}

/// Where the terrain lies and what its heights are, as the far map needs them (from
/// `crate::terrain::Placement`, which this module does not import).
pub struct FarTerrain<'a> {
    pub heights: &'a wgpu::TextureView,
    pub size: (u32, u32),
    pub spacing_m: f64,
    pub height_scale_m: f32,
    pub height_offset_m: f32,
    /// The highest the surface reaches, metres (the march stops once the ray is above it).
    pub highest_m: f32,
    /// World x, z of the first height sample.
    pub origin_m: (f64, f64),
}

/// The cosine of the angle the sun moves before the map is baked again: 0.05 degrees, a 0.9 m shift of
/// the shadow a hill casts 1 km away, well inside a texel. (An f32 dot product of a unit vector with
/// itself may round below 1, so "unchanged" needs a margin of this kind: one of 1e-9 re-baked the map
/// every frame.)
const REBAKE_COS: f32 = 0.999_999_6;

/// Whether a map baked for `baked` (none yet) needs baking for the sun at `to_sun` (both unit).
fn sun_moved(baked: Option<Vec3>, to_sun: Vec3) -> bool {
    baked.is_none_or(|baked| baked.dot(to_sun) < REBAKE_COS)
}

pub struct FarShadow {
    pub settings: FarShadowSettings,
    /// The terrain's heights (the lighting's near march reads them).
    pub heights: wgpu::TextureView,
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    uniform: wgpu::Buffer,
    pipeline: wgpu::ComputePipeline,
    group: wgpu::BindGroup,
    bake: FarShadowBake,
    origin_m: (f64, f64),
    /// The sun the map holds (none yet).
    baked_for: Option<Vec3>,
    /// The map needs baking this frame.
    pending: bool,
}

impl FarShadow {
    pub fn new(
        device: &wgpu::Device,
        terrain: &FarTerrain<'_>,
        settings: FarShadowSettings,
    ) -> Self {
        let extent = (
            f64::from(terrain.size.0.saturating_sub(1)) * terrain.spacing_m,
            f64::from(terrain.size.1.saturating_sub(1)) * terrain.spacing_m,
        );
        let texel_m = extent.0.max(extent.1) / f64::from(settings.resolution.max(1));
        let size = (
            ((extent.0 / texel_m).ceil() as u32).max(1),
            ((extent.1 / texel_m).ceil() as u32).max(1),
        );
        let texture = crate::gpu::texture_2d(
            device,
            "shadows.far",
            size,
            wgpu::TextureFormat::Rgba32Float,
            wgpu::TextureUsages::STORAGE_BINDING
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
        );
        let view = texture.create_view(&Default::default());
        let uniform = crate::gpu::buffer(
            device,
            "shadows.far.uniform",
            std::mem::size_of::<FarShadowBake>() as u64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        let (pipeline, group) = Program::far_shadow().compute_stage(
            device,
            "cs_far_shadow",
            &[
                uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(terrain.heights),
                wgpu::BindingResource::TextureView(&view),
            ],
        );
        let bake = FarShadowBake {
            texel_m: texel_m as f32,
            size: [size.0, size.1],
            heights_size: [terrain.size.0, terrain.size.1],
            spacing_m: terrain.spacing_m as f32,
            height_scale_m: terrain.height_scale_m,
            height_offset_m: terrain.height_offset_m,
            max_height_m: terrain.highest_m,
            near_m: settings.near_samples as f32 * terrain.spacing_m as f32,
            step_fraction: settings.step_fraction.max(1e-4),
            steps: settings.steps,
            ..Default::default()
        };
        FarShadow {
            settings,
            heights: terrain.heights.clone(),
            texture,
            view,
            uniform,
            pipeline,
            group,
            bake,
            origin_m: terrain.origin_m,
            baked_for: None,
            pending: false,
        }
    }

    /// Bytes of the map.
    pub fn bytes(&self) -> u64 {
        u64::from(self.bake.size[0]) * u64::from(self.bake.size[1]) * 16
    }

    /// Writes the bake's parameters when the sun (unit, toward it) has moved since the map was
    /// made; [`FarShadow::record`] then bakes it.
    pub fn prepare(&mut self, queue: &wgpu::Queue, to_sun: Vec3) {
        if !sun_moved(self.baked_for, to_sun) {
            return;
        }
        let horizontal = glam::Vec2::new(to_sun.x, to_sun.z);
        let length = horizontal.length().max(1e-6);
        self.bake.to_sun_xz = (horizontal / length).to_array();
        self.bake.tan_elevation = to_sun.y / length;
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&self.bake));
        self.baked_for = Some(to_sun);
        self.pending = true;
    }

    /// Bakes the map if the sun moved.
    pub fn record(&mut self, encoder: &mut wgpu::CommandEncoder) {
        if !std::mem::take(&mut self.pending) {
            return;
        }
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("shadows.far"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.dispatch_workgroups(
            self.bake.size[0].div_ceil(8),
            self.bake.size[1].div_ceil(8),
            1,
        );
    }

    /// What the lighting reads of the map for a camera at `camera` (world): the camera's offset from
    /// the terrain's first sample (x, z), 1 / texel size, and the camera's height; the bias, metres;
    /// the height samples' spacing, scale and offset and the near march's reach.
    pub fn lookup(&self, camera: DVec3) -> ([f32; 4], [f32; 4], [f32; 4]) {
        let bias = self.settings.bias_m
            + self.settings.bias_texels * self.bake.texel_m * self.bake.tan_elevation.max(0.0);
        (
            [
                (camera.x - self.origin_m.0) as f32,
                (camera.z - self.origin_m.1) as f32,
                1.0 / self.bake.texel_m,
                camera.y as f32,
            ],
            [bias, self.bake.texel_m, 1.0, 0.0],
            [
                self.bake.spacing_m,
                self.bake.height_scale_m,
                self.bake.height_offset_m,
                self.bake.near_m,
            ],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_is_baked_again_only_when_the_sun_moves() {
        let sun = Vec3::new(0.3, 0.25, -0.9).normalize();
        assert!(sun_moved(None, sun), "a map never baked is baked");
        assert!(!sun_moved(Some(sun), sun), "the same sun");
        // The same direction computed again from its angles (rounding differs in the last bits).
        let (elevation, azimuth) = (sun.y.asin(), sun.x.atan2(sun.z));
        let again = Vec3::new(
            elevation.cos() * azimuth.sin(),
            elevation.sin(),
            elevation.cos() * azimuth.cos(),
        );
        assert!(!sun_moved(Some(sun), again), "the same sun, rounded apart");
        for (degrees, moved) in [(0.01_f32, false), (0.1, true), (5.0, true)] {
            let turned = glam::Quat::from_rotation_y(degrees.to_radians()) * sun;
            assert_eq!(sun_moved(Some(sun), turned), moved, "{degrees} degrees");
        }
    }
}
