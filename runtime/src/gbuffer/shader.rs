//! What the G-buffer's shaders see: the bind-group layouts and programs of its passes and their
//! variants.

use crate::shaders::{
    FRAME, GroupLayout, MATERIAL, Program, Resource, ShaderFile, binding, shader_file,
};

const OBJECT_WGSL: ShaderFile = shader_file("common/object.wgsl");
const GBUFFER_WGSL: ShaderFile = shader_file("gbuffer/gbuffer.wgsl");

pub const GBUFFER: GroupLayout = GroupLayout {
    label: "gbuffer",
    bindings: &[
        binding("gbuffer_base_color", Resource::Texture),
        binding("gbuffer_normal", Resource::Texture),
        binding("gbuffer_material", Resource::Texture),
        binding("gbuffer_emissive", Resource::Texture),
        binding("gbuffer_depth", Resource::DepthTexture),
    ],
};

impl Program {
    pub fn gbuffer() -> Self {
        Program {
            label: "gbuffer",
            files: vec![OBJECT_WGSL, GBUFFER_WGSL],
            groups: vec![FRAME, MATERIAL],
        }
    }
}

/// Every variant of the G-buffer's programs (for the validation tests and the shader cache's key).
pub(crate) fn programs() -> Vec<Program> {
    vec![Program::gbuffer()]
}
