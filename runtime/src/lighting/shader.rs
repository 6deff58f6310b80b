//! What the lighting's shaders see: the bind-group layouts and programs of its passes and their
//! variants.

use crate::ao::shader::LIGHTING_AO;
use crate::gbuffer::shader::GBUFFER;
use crate::rsm::shader::LIGHTING_INDIRECT;
use crate::shaders::{
    FRAME, FRAME_WITH_LOCAL_LIGHTS, GroupLayout, MATERIAL, Program, ShaderFile, shader_file,
};

const OBJECT_WGSL: ShaderFile = shader_file("common/object.wgsl");
const OCTAHEDRAL: ShaderFile = shader_file("common/octahedral.wgsl");
const FULLSCREEN: ShaderFile = shader_file("common/fullscreen.wgsl");
const INDIRECT: ShaderFile = shader_file("lighting/indirect.wgsl");
const NO_INDIRECT: ShaderFile = shader_file("lighting/no_indirect.wgsl");
const AO: ShaderFile = shader_file("lighting/ao.wgsl");
const NO_AO: ShaderFile = shader_file("lighting/no_ao.wgsl");
const LOCAL_LIGHTS: ShaderFile = shader_file("lighting/local_lights.wgsl");
const NO_LOCAL_LIGHTS: ShaderFile = shader_file("lighting/no_local_lights.wgsl");
const DEFERRED: ShaderFile = shader_file("lighting/deferred.wgsl");
const FORWARD: ShaderFile = shader_file("lighting/forward.wgsl");

impl Program {
    fn frame_group(local_lights: bool) -> (GroupLayout, (&'static str, &'static str)) {
        match local_lights {
            true => (FRAME_WITH_LOCAL_LIGHTS, LOCAL_LIGHTS),
            false => (FRAME, NO_LOCAL_LIGHTS),
        }
    }

    /// The deferred lighting; its groups are frame, G-buffer and, with `shadows`, the shadows, then
    /// with `indirect` (which needs `shadows`: only a sun that casts has a reflective shadow map) the
    /// bounce light, then with `ibl` the sky's radiance cube, then with `ao` the ambient occlusion.
    pub fn deferred(
        local_lights: bool,
        shadows: bool,
        indirect: bool,
        ibl: bool,
        ao: bool,
    ) -> Self {
        assert!(
            shadows || !indirect,
            "bounce light without the sun's shadows"
        );
        let (frame, lights) = Self::frame_group(local_lights);
        let (shadow_file, shadow_group) = Self::shadow_files(shadows);
        let (ibl_file, ibl_group) = Self::ibl_files(ibl);
        Program {
            label: "lighting.deferred",
            files: vec![
                OBJECT_WGSL,
                FULLSCREEN,
                shadow_file,
                lights,
                ibl_file,
                if indirect { INDIRECT } else { NO_INDIRECT },
                if ao { AO } else { NO_AO },
                DEFERRED,
            ],
            groups: [frame, GBUFFER]
                .into_iter()
                .chain(shadow_group)
                .chain(indirect.then_some(LIGHTING_INDIRECT))
                .chain(ibl_group)
                .chain(ao.then_some(LIGHTING_AO))
                .collect(),
        }
    }

    /// The forward lighting; its groups are frame, material and, with `shadows`, the shadows, then
    /// with `ibl` the sky's radiance cube, then with `ao` the ambient occlusion (the forward objects'
    /// depth and normals are in the G-buffer when it runs: `gbuffer::GBuffer`'s prepass).
    pub fn forward(local_lights: bool, shadows: bool, ibl: bool, ao: bool) -> Self {
        let (frame, lights) = Self::frame_group(local_lights);
        let (shadow_file, shadow_group) = Self::shadow_files(shadows);
        let (ibl_file, ibl_group) = Self::ibl_files(ibl);
        Program {
            label: "lighting.forward",
            files: vec![
                OBJECT_WGSL,
                OCTAHEDRAL,
                shadow_file,
                lights,
                ibl_file,
                if ao { AO } else { NO_AO },
                FORWARD,
            ],
            groups: [frame, MATERIAL]
                .into_iter()
                .chain(shadow_group)
                .chain(ibl_group)
                .chain(ao.then_some(LIGHTING_AO))
                .collect(),
        }
    }
}

/// Every variant of the lighting's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    let mut out = Vec::new();
    for ibl in [false, true] {
        for local in [false, true] {
            for (shadows, indirect) in [(false, false), (true, false), (true, true)] {
                for ao in [false, true] {
                    out.push(Program::deferred(local, shadows, indirect, ibl, ao));
                }
            }
            for shadows in [false, true] {
                for ao in [false, true] {
                    out.push(Program::forward(local, shadows, ibl, ao));
                }
            }
        }
    }
    out
}
