"""Builds the Unity exporter's test scene and writes it both ways, with Blender's own world matrices.

Run:

    blender -b --factory-startup --python-exit-code 1 --python tools/blender/test_scene.py -- OUT_DIR

It clears the startup scene and builds: a scaled floor; a cube turned about all three axes (10, 20, 30
degrees) and scaled non-uniformly; a cone parented to the cube (unrotated and uniformly scaled in the
cube's space, so its world matrix stays translation * rotation * scale); a UV sphere with an image
texture (so the Unity export names the texture in its MeshRenderer); two pillars sharing one mesh; a
sun (5 W/m^2, angle 0.53 degrees), a point light (100 W) and a spot light (200 W, 60 degrees, blend 0.2),
both of radius 0; and a camera. It writes:

- OUT_DIR/unity/: the Unity-style scene (`export_unity.export`), scene file OUT_DIR/unity/scene.json;
- OUT_DIR/scene.glb: the whole scene from Blender's glTF exporter (lights, cameras, +Y up, modifiers
  applied);
- OUT_DIR/expected.json: per object (meshes, lights, camera), its Blender name, its key in the Unity
  scene, its kind and its world matrix in our (glTF) axes as 16 column-major floats, computed here from
  Blender's matrix_world (A W A^-1, with A = (x, y, z) -> (x, z, -y), times the glTF exporter's -90
  degree turn about X for lights and the camera, whose -Z is where they point); lights also carry
  their glTF colour, intensity (lux or candela) and spot half-angles, the camera its vertical field of
  view.
"""

import json
import math
import os
import sys

import bpy
from mathutils import Matrix, Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import export_unity  # noqa: E402  (found beside this file)

# A: Blender's axes (Z up) to glTF's (Y up).
GLTF_FROM_BLENDER = Matrix(((1, 0, 0, 0), (0, 0, 1, 0), (0, -1, 0, 0), (0, 0, 0, 1)))
# The glTF exporter's turn of light and camera nodes: -90 degrees about their Blender X.
LOOK_CORRECTION = Matrix.Rotation(math.radians(-90.0), 4, "X")
WATTS_TO_LUMENS = 683.0


def principled(name, colour, metallic=0.0, roughness=0.5):
    """A material whose Principled BSDF has these factors."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    bsdf = material.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*colour, 1.0)
    bsdf.inputs["Metallic"].default_value = metallic
    bsdf.inputs["Roughness"].default_value = roughness
    return material


def checker_material(name):
    """A material (metallic 0, roughness 0.5) whose base colour is a packed 8x8 checker image."""
    image = bpy.data.images.new(f"{name}_albedo", 8, 8)
    image.pixels = [
        channel
        for y in range(8)
        for x in range(8)
        for channel in ((0.9, 0.9, 0.9, 1.0) if (x + y) % 2 else (0.1, 0.3, 0.8, 1.0))
    ]
    image.pack()
    material = principled(name, (1.0, 1.0, 1.0))
    texture = material.node_tree.nodes.new("ShaderNodeTexImage")
    texture.image = image
    bsdf = material.node_tree.nodes["Principled BSDF"]
    material.node_tree.links.new(texture.outputs["Color"], bsdf.inputs["Base Color"])
    return material


def add_mesh(operator, name, material, **kwargs):
    """Adds a primitive with `operator` (e.g. bpy.ops.mesh.primitive_cube_add), names it and its mesh
    `name` and gives it `material`."""
    operator(**kwargs)
    obj = bpy.context.active_object
    obj.name = name
    obj.data.name = name
    obj.data.materials.append(material)
    return obj


def aim(obj, target):
    """Turns `obj` so that its -Z points at `target` with its +Y up (lights and cameras)."""
    direction = Vector(target) - obj.location
    obj.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()


def add_light(name, kind, energy, location, target=None, rotation_deg=None):
    """Adds a light of `kind` ('POINT', 'SPOT', 'SUN') with `energy` (W, or W/m^2 for a sun)."""
    light = bpy.data.lights.new(name, kind)
    light.energy = energy
    obj = bpy.data.objects.new(name, light)
    bpy.context.scene.collection.objects.link(obj)
    obj.location = location
    if target is not None:
        aim(obj, target)
    if rotation_deg is not None:
        obj.rotation_euler = [math.radians(a) for a in rotation_deg]
    return obj


def build():
    """Builds the test scene (see the module notes)."""
    scene = bpy.context.scene
    grey = principled("Floor", (0.8, 0.8, 0.8))
    red = principled("Red", (0.8, 0.05, 0.05), roughness=0.4)
    gold = principled("Gold", (1.0, 0.766, 0.336), metallic=1.0, roughness=0.3)
    floor = add_mesh(bpy.ops.mesh.primitive_plane_add, "Floor", grey, size=2.0)
    floor.scale = (5.0, 4.0, 1.0)
    cube = add_mesh(bpy.ops.mesh.primitive_cube_add, "Cube", red, size=1.0, location=(0.0, 0.0, 1.0))
    cube.rotation_euler = [math.radians(a) for a in (10.0, 20.0, 30.0)]
    cube.scale = (1.2, 0.6, 0.8)
    child = add_mesh(bpy.ops.mesh.primitive_cone_add, "Child", gold, radius1=0.3, depth=0.6)
    child.parent = cube
    child.location = (0.0, 0.0, 1.0)
    child.scale = (0.5, 0.5, 0.5)
    add_mesh(
        bpy.ops.mesh.primitive_uv_sphere_add,
        "Sphere",
        checker_material("Checker"),
        radius=0.7,
        location=(2.5, 0.5, 0.7),
    )
    pillar_a = add_mesh(
        bpy.ops.mesh.primitive_cylinder_add, "PillarA", grey, radius=0.25, depth=1.5,
        location=(-2.5, 1.5, 0.75),
    )
    pillar_a.data.name = "Pillar"
    pillar_b = bpy.data.objects.new("PillarB", pillar_a.data)
    scene.collection.objects.link(pillar_b)
    pillar_b.location = (-2.0, -1.5, 0.5)
    pillar_b.rotation_euler = (0.0, 0.0, math.radians(45.0))
    pillar_b.scale = (1.0, 1.0, 0.6)

    sun = add_light("Sun", "SUN", 5.0, (0.0, 0.0, 6.0), rotation_deg=(40.0, 10.0, 30.0))
    sun.data.angle = math.radians(0.53)
    point = add_light("Lamp", "POINT", 100.0, (1.0, -2.0, 2.5))
    point.data.shadow_soft_size = 0.0
    spot = add_light("Spot", "SPOT", 200.0, (-1.0, 2.5, 3.0), target=(0.0, 0.0, 0.0))
    spot.data.shadow_soft_size = 0.0
    spot.data.spot_size = math.radians(60.0)
    spot.data.spot_blend = 0.2

    camera_data = bpy.data.cameras.new("Camera")
    camera_data.sensor_fit = "VERTICAL"
    camera_data.angle = math.radians(45.0)
    camera = bpy.data.objects.new("Camera", camera_data)
    scene.collection.objects.link(camera)
    camera.location = (7.0, -7.0, 5.0)
    aim(camera, (0.0, 0.0, 0.5))
    scene.camera = camera
    scene.render.resolution_x, scene.render.resolution_y = 256, 144
    bpy.context.view_layer.update()


def gltf_world(obj):
    """`obj`'s world matrix in glTF axes, as the glTF exporter writes its node (turned for lights and
    cameras)."""
    world = obj.matrix_world.copy()
    if obj.type in ("LIGHT", "CAMERA"):
        world = world @ LOOK_CORRECTION
    return GLTF_FROM_BLENDER @ world @ GLTF_FROM_BLENDER.inverted()


def light_facts(light):
    """A light's kind and what the glTF exporter writes for it (KHR_lights_punctual, 'Standard' units)."""
    kinds = {"SUN": "directional", "POINT": "point", "SPOT": "spot"}
    facts = {"kind": kinds[light.type], "color": list(light.color)}
    if light.type == "SUN":
        facts["intensity_lux"] = light.energy * WATTS_TO_LUMENS
    else:
        facts["intensity_cd"] = light.energy / (4.0 * math.pi) * WATTS_TO_LUMENS
    if light.type == "SPOT":
        outer = light.spot_size * 0.5
        facts["inner_cone_angle_rad"] = outer - outer * light.spot_blend
        facts["outer_cone_angle_rad"] = outer
    return facts


def expected_objects(unity_dir):
    """expected.json's list: each mesh, light and camera with its key in the Unity scene (read back
    from the object files written) and its glTF world matrix."""
    keys = {}
    with open(os.path.join(unity_dir, "scene.json")) as f:
        scene_file = json.load(f)
    paths = list(scene_file["objects"].items()) + [("main_camera", scene_file["main_camera"])]
    for key, path in paths:
        with open(os.path.join(unity_dir, path)) as f:
            obj = json.load(f)
        keys[obj["name"]] = os.path.splitext(os.path.basename(path))[0]
    objects = []
    for obj in sorted(bpy.context.scene.objects, key=lambda o: o.name):
        matrix = gltf_world(obj)
        entry = {
            "name": obj.name,
            "unity_key": keys[obj.name],
            # Column-major, as glTF and glam store matrices.
            "world_from_object": [matrix[row][col] for col in range(4) for row in range(4)],
        }
        if obj.type == "MESH":
            entry["kind"] = "mesh"
            entry["mesh"] = obj.data.name
        elif obj.type == "LIGHT":
            entry.update(light_facts(obj.data))
        else:
            entry["kind"] = "camera"
            entry["yfov_deg"] = math.degrees(obj.data.angle)
        objects.append(entry)
    return objects


def main():
    """Command line: the arguments after `--` are OUT_DIR."""
    args = sys.argv[sys.argv.index("--") + 1 :]
    if len(args) != 1:
        print("usage: blender -b --factory-startup --python test_scene.py -- OUT_DIR", file=sys.stderr)
        sys.exit(2)
    out_dir = os.path.abspath(args[0])
    export_unity.clear_scene()
    build()
    unity_dir = os.path.join(out_dir, "unity")
    try:
        export_unity.export(unity_dir)
    except export_unity.ExportError as e:
        print(f"test_scene: error: {e}", file=sys.stderr)
        sys.exit(1)
    export_unity.export_glb(
        os.path.join(out_dir, "scene.glb"), export_lights=True, export_cameras=True
    )
    with open(os.path.join(out_dir, "expected.json"), "w") as f:
        json.dump({"objects": expected_objects(unity_dir)}, f, indent=2)
        f.write("\n")
    print(f"test_scene: wrote {out_dir}/unity/scene.json, scene.glb and expected.json")


if __name__ == "__main__":
    main()
