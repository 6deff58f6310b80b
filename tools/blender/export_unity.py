"""Exports the open Blender scene to the original project's Unity-style scene format.

Run:

    blender -b SCENE.blend --python-exit-code 1 --python tools/blender/export_unity.py -- OUT_DIR

(`--python-exit-code 1` makes an unexpected Python error fail the run; Blender exits 0 otherwise), or, from
a script that built a scene in the same Blender run, `export_unity.export(OUT_DIR)`.

It writes, with every path relative to OUT_DIR (the bake's root when it is given OUT_DIR/scene.json):

- `scene.json`: `{"objects": {KEY: "objects/KEY.json", ...}, "main_camera": "objects/CAMERA.json"}`;
- `objects/KEY.json`: one per mesh object, light and camera, with a `Transform` and a `MeshFilter` /
  `MeshRenderer`, a `PointLight` / `SpotLight` / `DirectionLight` or a `Camera`. KEY is the Blender name
  made safe as a file name and unique ignoring case (the bake may resolve paths in any case); the Blender
  name stays in the file's `name`;
- `meshes/MESH.glb`: each distinct mesh once, in its own space (the object's transform left out,
  modifiers applied, its materials kept), written by Blender's glTF exporter;
- `textures/`: the image files that a `MeshRenderer` names.

Axes and transforms. The glTF exporter maps a Blender point (x, y, z) to (x, z, -y) (`A` below), so a
Blender world matrix W becomes the glTF world matrix N = A W A^-1 (for cameras and lights times the
exporter's own -90 degree turn about X, which keeps them looking down their -Z). Our world is glTF's.
A Unity Transform matrix M (T * Ry * Rx * Rz * S, Euler degrees, Z applied first) lands in our world as
C M C with C = diag(1, 1, -1), and Unity's model importers mirror a model file's X (F = diag(-1, 1, 1)),
so a point q of an object's glb lands at C M F q. Writing M = C N F for meshes (and M = C N C for cameras
and lights, which have no model file) puts everything where the glTF export of the same scene puts it.
Every object's matrix is rebuilt from the numbers written and compared with N before the file is written.

Units. The glTF exporter (Blender 3.4, lighting mode "Standard") writes a sun of E W/m^2 as 683 E lux and a
point or spot light of P W as 683 P / (4 pi) candela. Our runtime turns a Unity colour of 1 into 100 000 lux
for a directional light and 800 / (4 pi) candela for a point or spot light, so the colours written are
rgb * lux / 100 000 and rgb * candela / (800 / (4 pi)). Spot `cutOff` / `outerCutOff` are full angles in
degrees: the outer one is Blender's spot size, the inner one what the glTF exporter derives from the blend,
spot_size * (1 - blend).

Left out, with a warning on stderr: curves, text, area lights, orthographic cameras, instanced
collections and anything else that is neither a mesh, a point / spot / sun light nor a camera. A
transform that is not translation * rotation * scale (a rotation under a non-uniform scale of a
parent: shear) is an error naming the object; the script then exits with status 1 without a scene file.
"""

import json
import math
import os
import re
import shutil
import sys

import bpy
import numpy as np

# A: Blender's world axes (Z up) to glTF's and ours (Y up): (x, y, z) -> (x, z, -y).
GLTF_FROM_BLENDER = np.array(
    [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
)
# C: Unity's left-handed axes to ours; its own inverse.
FLIP_Z = np.diag([1.0, 1.0, -1.0, 1.0])
# F: the X mirror Unity's model importers apply to a model file.
MIRROR_X = np.diag([-1.0, 1.0, 1.0, 1.0])
# The glTF exporter turns camera and light nodes by -90 degrees about their Blender X (Y-up export).
LOOK_CORRECTION = np.array(
    [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
)

# The glTF exporter's watts to lumens (io_scene_gltf2's PBR_WATTS_TO_LUMENS).
WATTS_TO_LUMENS = 683.0
# Our runtime's illuminance of a directional light of colour 1, lux.
DIRECTIONAL_LUX_PER_UNIT = 100_000.0
# Our runtime's intensity of a point or spot light of colour 1, candela (800 lumens over the sphere).
LOCAL_CANDELA_PER_UNIT = 800.0 / (4.0 * math.pi)

# How closely the written Transform must rebuild the glTF world matrix, relative to its largest entry.
TOLERANCE = 1e-6

def export_glb(path, **options):
    """Blender's glTF exporter to a .glb at `path` (+Y up, modifiers applied) with `options`, e.g.
    `export_lights=True`. The scripts beside this one export through it too."""
    bpy.ops.export_scene.gltf(
        filepath=path, export_format="GLB", export_yup=True, export_apply=True, **options
    )


def clear_scene():
    """Removes every object and the data blocks they leave unused (for scripts that build a scene)."""
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    for blocks in (bpy.data.meshes, bpy.data.lights, bpy.data.cameras, bpy.data.materials):
        for block in list(blocks):
            blocks.remove(block)


# Name of the throwaway object that carries a mesh to the glTF exporter.
CARRIER_NAME = "export_unity.carrier"


class ExportError(Exception):
    """A scene the Unity format cannot hold; the message names the object."""


def warn(message):
    """Prints a warning line on stderr."""
    print(f"export_unity: warning: {message}", file=sys.stderr)


def to_array(matrix):
    """A mathutils 4x4 matrix as a float64 numpy array (rows are rows)."""
    return np.array([list(row) for row in matrix], dtype=np.float64)


def gltf_world(obj, turned):
    """The world matrix the glTF exporter gives `obj`, in our (glTF) axes: A W A^-1, times the exporter's
    camera and light turn when `turned`."""
    world = to_array(obj.matrix_world)
    if turned:
        world = world @ LOOK_CORRECTION
    return GLTF_FROM_BLENDER @ world @ np.linalg.inv(GLTF_FROM_BLENDER)


def unity_rotation(euler_deg):
    """Unity's rotation matrix (3x3) for Euler angles in degrees: Ry * Rx * Rz."""
    x, y, z = (math.radians(a) for a in euler_deg)
    rx = np.array([[1, 0, 0], [0, math.cos(x), -math.sin(x)], [0, math.sin(x), math.cos(x)]])
    ry = np.array([[math.cos(y), 0, math.sin(y)], [0, 1, 0], [-math.sin(y), 0, math.cos(y)]])
    rz = np.array([[math.cos(z), -math.sin(z), 0], [math.sin(z), math.cos(z), 0], [0, 0, 1]])
    return ry @ rx @ rz


def unity_euler(rotation):
    """Euler angles in degrees (x, y, z) with Ry(y) * Rx(x) * Rz(z) = `rotation` (3x3, orthonormal).

    From the product: row 1 is (cos x sin z, cos x cos z, -sin x) and column 2 is
    (sin y cos x, -sin x, cos y cos x). At cos x = 0 (gimbal lock) only y - z or y + z is fixed; z is then 0.
    """
    x = math.asin(max(-1.0, min(1.0, -rotation[1, 2])))
    if abs(math.cos(x)) > 1e-9:
        y = math.atan2(rotation[0, 2], rotation[2, 2])
        z = math.atan2(rotation[1, 0], rotation[1, 1])
    else:
        y = math.atan2(-rotation[2, 0], rotation[0, 0])
        z = 0.0
    return [math.degrees(x), math.degrees(y), math.degrees(z)]


def unity_matrix(transform):
    """Unity's T * R * S for a written Transform dict (4x4)."""
    matrix = np.eye(4)
    matrix[:3, :3] = unity_rotation(transform["rotation"]) @ np.diag(transform["scale"])
    matrix[:3, 3] = transform["position"]
    return matrix


def unity_transform(name, world, is_model):
    """The Unity Transform dict placing `name` at glTF world matrix `world` (4x4).

    The Unity matrix is M = C N F for a model (mesh), C N C otherwise; it must be T * R * S. Raises
    ExportError when it is not (shear), and checks that the numbers written rebuild `world`.
    """
    inner = MIRROR_X if is_model else FLIP_Z
    matrix = FLIP_Z @ world @ inner
    linear = matrix[:3, :3]
    scale = np.linalg.norm(linear, axis=0)
    if np.any(scale <= 0.0):
        raise ExportError(f'object "{name}": a zero scale cannot be written as a Unity Transform')
    if np.linalg.det(linear) < 0.0:
        scale[0] = -scale[0]
    rotation = linear / scale
    if np.abs(rotation.T @ rotation - np.eye(3)).max() > 1e-5:
        raise ExportError(
            f'object "{name}": its world matrix is sheared (a rotation under a non-uniform scale of a '
            "parent); a Unity Transform (T * R * S) cannot hold it"
        )
    transform = {
        "position": matrix[:3, 3].tolist(),
        "rotation": unity_euler(rotation),
        "scale": scale.tolist(),
    }
    rebuilt = FLIP_Z @ unity_matrix(transform) @ inner
    error = np.abs(rebuilt - world).max() / max(1.0, np.abs(world).max())
    assert error < TOLERANCE, f'object "{name}": the Transform rebuilds its matrix to {error:.2e} only'
    return transform


def light_component(obj, world, transform):
    """The (component name, dict) of a point, spot or sun light, or None (with a warning) for others."""
    light = obj.data
    if light.type not in ("POINT", "SPOT", "SUN"):
        warn(f'light "{obj.name}" of type {light.type} is skipped (the format has point, spot and sun)')
        return None
    if light.use_nodes:
        warn(f'light "{obj.name}" uses nodes; its colour and power are taken from the light itself')
    rgb = np.array(light.color[:3], dtype=np.float64)
    # The way the light travels: the node's -Z, in our world and then in Unity's.
    travel = world[:3, :3] @ np.array([0.0, 0.0, -1.0])
    direction = FLIP_Z[:3, :3] @ (travel / np.linalg.norm(travel))
    unity_forward = unity_matrix(transform)[:3, :3] @ np.array([0.0, 0.0, 1.0])
    assert np.abs(unity_forward / np.linalg.norm(unity_forward) - direction).max() < TOLERANCE
    if light.type == "SUN":
        lux = light.energy * WATTS_TO_LUMENS
        colour = rgb * lux / DIRECTIONAL_LUX_PER_UNIT
        return "DirectionLight", {
            "color": colour.tolist(),
            "direction": direction.tolist(),
            "castShadows": bool(light.use_shadow),
        }
    candela = light.energy / (4.0 * math.pi) * WATTS_TO_LUMENS
    colour = (rgb * candela / LOCAL_CANDELA_PER_UNIT).tolist()
    if light.type == "POINT":
        return "PointLight", {"color": colour, "castShadows": bool(light.use_shadow)}
    return "SpotLight", {
        "color": colour,
        "direction": direction.tolist(),
        "cutOff": math.degrees(light.spot_size * (1.0 - light.spot_blend)),
        "outerCutOff": math.degrees(light.spot_size),
        "castShadows": bool(light.use_shadow),
    }


def vertical_fov_deg(camera, render):
    """The camera's vertical field of view in degrees, as the glTF exporter derives its yfov."""
    width = render.resolution_x * render.pixel_aspect_x
    height = render.resolution_y * render.pixel_aspect_y
    aspect = width / height
    horizontal_angle = math.atan(math.tan(camera.angle * 0.5) / aspect) * 2.0
    if width >= height:
        yfov = camera.angle if camera.sensor_fit == "VERTICAL" else horizontal_angle
    else:
        yfov = horizontal_angle if camera.sensor_fit == "HORIZONTAL" else camera.angle
    return math.degrees(yfov)


def safe_key(name, taken):
    """`name` as a file name (letters, digits, `_`, `-`, `.`), unique in `taken` ignoring case."""
    base = re.sub(r"[^A-Za-z0-9_.-]+", "_", name).lstrip(".") or "object"
    key, n = base, 1
    while key.lower() in taken:
        n += 1
        key = f"{base}_{n}"
    taken.add(key.lower())
    return key


def principled_images(material):
    """(base colour image, normal image or None) when `material` is a Principled BSDF whose base colour
    is an image texture and whose other inputs the Unity format reproduces (metallic 0, roughness 0.5,
    nothing else linked but a normal map); else None."""
    if material is None or not material.use_nodes:
        return None
    bsdfs = [n for n in material.node_tree.nodes if n.type == "BSDF_PRINCIPLED"]
    if len(bsdfs) != 1:
        return None
    bsdf = bsdfs[0]

    def linked_image(socket):
        """The image of the Image Texture node linked straight into `socket`, or None."""
        node = socket.links[0].from_node if socket.is_linked else None
        return node.image if node is not None and node.type == "TEX_IMAGE" else None

    albedo = linked_image(bsdf.inputs["Base Color"])
    if albedo is None:
        return None
    normal = None
    if bsdf.inputs["Normal"].is_linked:
        node = bsdf.inputs["Normal"].links[0].from_node
        normal = linked_image(node.inputs["Color"]) if node.type == "NORMAL_MAP" else None
        if normal is None:
            return None
    others = [s for s in bsdf.inputs if s.is_linked and s.name not in ("Base Color", "Normal")]
    factors = (bsdf.inputs["Metallic"].default_value, bsdf.inputs["Roughness"].default_value)
    if others or abs(factors[0]) > 1e-6 or abs(factors[1] - 0.5) > 1e-6:
        warn(
            f'material "{material.name}": kept in its glb only; the format\'s textures would reset '
            "its metallic and roughness to 0 and 0.5"
        )
        return None
    return albedo, normal


def copy_image(image, out_dir, taken):
    """Copies `image` to OUT_DIR/textures/ and returns its path relative to OUT_DIR, or None (with a
    warning) when it is neither a file nor packed."""
    source = bpy.path.abspath(image.filepath, library=image.library)
    extension = os.path.splitext(source)[1] or "." + image.file_format.lower()
    key = safe_key(os.path.splitext(os.path.basename(source))[0] or image.name, taken)
    relative = f"textures/{key}{extension}"
    target = os.path.join(out_dir, relative)
    os.makedirs(os.path.dirname(target), exist_ok=True)
    if image.packed_file is not None:
        with open(target, "wb") as f:
            f.write(image.packed_file.data)
    elif os.path.isfile(source):
        shutil.copyfile(source, target)
    else:
        warn(f'image "{image.name}" is neither a file nor packed; its material keeps the glb\'s own')
        return None
    return relative


def renderer_material(obj, out_dir, taken):
    """The MeshRenderer `material` dict for `obj`, or None to keep the glb's own material.

    The format's textures replace every material of the mesh (see bake's `plan_object`), so they are
    written only for an object with a single material that they reproduce (`principled_images`).
    """
    materials = [slot.material for slot in obj.material_slots]
    if len(materials) != 1:
        return None
    images = principled_images(materials[0])
    if images is None:
        return None
    albedo = copy_image(images[0], out_dir, taken)
    if albedo is None:
        return None
    textures = {"material.albedo": albedo}
    if images[1] is not None:
        normal = copy_image(images[1], out_dir, taken)
        if normal is None:
            return None
        textures["material.normal"] = normal
    return {"textures": textures}


def export_mesh(obj, path):
    """Writes `obj`'s evaluated mesh (modifiers applied, object transform left out, materials kept) to
    the glb `path` with Blender's glTF exporter, through a throwaway object at the origin."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = bpy.data.meshes.new_from_object(
        obj.evaluated_get(depsgraph), preserve_all_data_layers=True, depsgraph=depsgraph
    )
    carrier = bpy.data.objects.new(CARRIER_NAME, mesh)
    for source, slot in zip(obj.material_slots, carrier.material_slots):
        slot.link = source.link
        slot.material = source.material
    bpy.context.scene.collection.objects.link(carrier)
    view_layer = bpy.context.view_layer
    selected = [o for o in view_layer.objects if o.select_get()]
    active = view_layer.objects.active
    try:
        for o in selected:
            o.select_set(False)
        carrier.select_set(True)
        view_layer.objects.active = carrier
        export_glb(path, use_selection=True, export_lights=False, export_cameras=False)
    finally:
        bpy.data.objects.remove(carrier)
        bpy.data.meshes.remove(mesh)
        for o in selected:
            o.select_set(True)
        view_layer.objects.active = active


def mesh_source(obj):
    """What decides an object's mesh file: its mesh datablock, or the object itself when modifiers or
    object-linked materials make its mesh its own."""
    own = bool(obj.modifiers) or any(slot.link == "OBJECT" for slot in obj.material_slots)
    return ("object", obj.name) if own else ("mesh", obj.data.name)


def write_json(path, value):
    """Writes `value` as indented JSON, creating the folder."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(value, f, indent=2)
        f.write("\n")


def object_entry(obj, scene, out_dir, meshes, names):
    """The object file's dict for `obj`, exporting its mesh once; None (with a warning) for what the
    format cannot hold."""
    if obj.type == "MESH":
        world = gltf_world(obj, turned=False)
        components = {"Transform": unity_transform(obj.name, world, is_model=True)}
        source = mesh_source(obj)
        if source not in meshes:
            key = safe_key(source[1], names["meshes"])
            meshes[source] = f"meshes/{key}.glb"
            export_mesh(obj, os.path.join(out_dir, meshes[source]))
        components["MeshFilter"] = {"pack": meshes[source]}
        renderer = {"shader": "pbr", "drawmode": "triangles"}
        material = renderer_material(obj, out_dir, names["textures"])
        if material is not None:
            renderer["material"] = material
        components["MeshRenderer"] = renderer
    elif obj.type == "LIGHT":
        world = gltf_world(obj, turned=True)
        components = {"Transform": unity_transform(obj.name, world, is_model=False)}
        light = light_component(obj, world, components["Transform"])
        if light is None:
            return None
        components[light[0]] = light[1]
    elif obj.type == "CAMERA":
        if obj.data.type != "PERSP":
            warn(f'camera "{obj.name}" is {obj.data.type}, not perspective; skipped')
            return None
        world = gltf_world(obj, turned=True)
        components = {"Transform": unity_transform(obj.name, world, is_model=False)}
        components["Camera"] = {"fieldOfView": vertical_fov_deg(obj.data, scene.render)}
    else:
        if obj.type != "EMPTY" or obj.instance_type != "NONE":
            warn(f'object "{obj.name}" of type {obj.type} is skipped (not a mesh, light or camera)')
        return None
    return {"name": obj.name, "components": components, "isDeferred": True}


def export(out_dir):
    """Writes the current scene to OUT_DIR in the Unity-style format (see the module notes).

    Returns {"objects": {key: object file path}, "main_camera": path or None}, paths relative to
    OUT_DIR. Raises ExportError for objects the format cannot hold, before writing the scene file or
    any object file (meshes of the objects before it may already be written).
    """
    scene = bpy.context.scene
    os.makedirs(out_dir, exist_ok=True)
    names = {"objects": set(), "meshes": set(), "textures": set()}
    meshes = {}
    entries = {}
    main_camera = None
    errors = []
    for obj in sorted(scene.objects, key=lambda o: o.name):
        try:
            entry = object_entry(obj, scene, out_dir, meshes, names)
        except ExportError as e:
            errors.append(str(e))
            continue
        if entry is None:
            continue
        key = safe_key(obj.name, names["objects"])
        entries[key] = entry
        if obj == scene.camera:
            main_camera = key
    if errors:
        raise ExportError("\n".join(errors))
    paths = {key: f"objects/{key}.json" for key in entries}
    for key, entry in entries.items():
        write_json(os.path.join(out_dir, paths[key]), entry)
    scene_file = {"objects": {k: p for k, p in paths.items() if k != main_camera}}
    if main_camera is not None:
        scene_file["main_camera"] = paths[main_camera]
    write_json(os.path.join(out_dir, "scene.json"), scene_file)
    return {"objects": scene_file["objects"], "main_camera": scene_file.get("main_camera")}


def main():
    """Command line: the arguments after `--` are OUT_DIR."""
    args = sys.argv[sys.argv.index("--") + 1 :]
    if len(args) != 1:
        print("usage: blender -b SCENE.blend --python export_unity.py -- OUT_DIR", file=sys.stderr)
        sys.exit(2)
    try:
        written = export(os.path.abspath(args[0]))
    except ExportError as e:
        print(f"export_unity: error: {e}", file=sys.stderr)
        sys.exit(1)
    print(f"export_unity: wrote {len(written['objects'])} objects to {args[0]}")


# Blender runs a --python script as __main__; imported from another script, this is a module.
if __name__ == "__main__" and "--" in sys.argv:
    main()
