r"""Cycles reference renders: builds one small scene, exports it to glTF and renders it with Cycles.

Run:

    blender -b --factory-startup --python-exit-code 1 --python tools/blender/reference_scenes.py \
        -- SCENE OUT_DIR [--samples N]

(`scripts/cycles-references.sh` runs them all into src/report/cycles/.)

SCENE is one of `sun_direct`, `sun_bounce`, `room`, `helmet`, `ambient`, `units` (see `SCENES`; each
builder's docstring describes its scene). It writes:

- OUT_DIR/scene.glb: the scene from Blender's glTF exporter (lights, cameras, +Y up, modifiers applied);
- OUT_DIR/reference.exr: Cycles' render, 256x144, linear float RGBA (radiance in Blender's units, see
  below), no view transform;
- OUT_DIR/meta.json: the scene, Blender's version, samples, bounces, seconds, resolution, the camera and
  lights in our axes, the world's radiance, the noise figures and the unit notes (and for `units` and
  `ambient` the measured-against-predicted ratios).

Render settings: Cycles on the CPU, no denoising, no adaptive sampling, no clamping, light threshold 0,
caustics on, glossy blur 0, a box pixel filter of Cycles' smallest width (0.01 px: each sample at its
pixel's centre, as a rasteriser samples), fixed seed, view transform Standard with exposure 0 and gamma 1
(an EXR holds scene-linear values either way). Blender 3.4 has no light tree, so there is none to turn
off. Transparent bounces stay at Cycles' 8 (they are not light bounces: the helmet's lenses blend).
Point and spot lights have radius 0, suns an angle of 0.53 degrees. Materials are Principled BSDFs with
the GGX distribution, subsurface 0 and specular 0.5 (F0 = 0.04), except where a scene says otherwise.

Units. Cycles' pixel values are radiance in Blender's radiometric units: a sun of E W/m^2 gives a
Lambertian surface of albedo a facing it L = a E / pi; a world of colour c and strength s is a radiance
c s. The glTF exporter writes watts as lumens at 683 lm/W (sun: 683 E lux; point and spot of P W:
683 P / (4 pi) cd), so a pixel value times 683 is nits in the glTF scene's photometric units. `units`
measures Cycles against these (meta.json `unit_check`): its sun gives a E / pi and its point light of
P W an intensity of P / (4 pi) W/sr, the exporter's candela / 683, both to 1e-4 (no factor of pi).

Noise. Each scene renders a second time with another seed; `noise_rel_mean` is the mean of
|a - b| / ((a + b) / 2) over the lit pixels (luminance above 5% of the image's 99th percentile), the
difference of two independent renders, so about sqrt(2) times one render's own error;
`noise_rel_median` is their median, far lower where a few fireflies (caustics) make most of the mean.
"""

import json
import math
import os
import sys
import tempfile
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import export_unity  # noqa: E402  (found beside this file)
from mathutils import Matrix, Vector

WIDTH, HEIGHT = 256, 144
SEED, NOISE_SEED = 1, 2
WATTS_TO_LUMENS = 683.0
# Pixels count as lit above this fraction of the image's bright luminance: its 99th percentile, so that
# a few pixels of a sharp highlight (the gold sphere's reflection of the sun reaches 56) do not set it.
LIT_FRACTION = 0.05
BRIGHT_PERCENTILE = 99.0
# Rec. 709 luminance weights.
LUMINANCE = np.array([0.2126, 0.7152, 0.0722])
# A: Blender's axes (Z up) to ours and glTF's (Y up).
OURS_FROM_BLENDER = Matrix(((1, 0, 0), (0, 0, 1), (0, -1, 0)))
HELMET = "/work/shared/testdata/gltf/bevy/assets/models/FlightHelmet/FlightHelmet.gltf"
# Largest side of the helmet's textures, pixels, for both the glb and the render.
HELMET_TEXTURE_SIZE = 256
# The helmet's triangles kept by a Decimate modifier (applied in the glb and the render alike): its
# geometry alone is 2.4 MB of glb, 1.5 MB at 0.6; at 256x144 the render differs from the full mesh's by
# 0.9% (mean, lit pixels, 64 samples: mostly noise) with no visible change.
HELMET_DECIMATE_RATIO = 0.6

UNIT_NOTES = [
    "reference.exr holds Cycles' radiance in Blender units (W / (m^2 sr) as Blender counts them); "
    "times 683 it is nits in the glb's photometric units (the glTF exporter's 683 lm/W).",
    "sun: E W/m^2 in Blender, 683 E lux in the glb; a Lambertian surface of albedo a facing it has "
    "L = a E / pi.",
    "point / spot: P W in Blender, 683 P / (4 pi) cd in the glb (spot cone: outer half-angle "
    "spot_size / 2, inner spot_size / 2 * (1 - blend)); see the units scene for Cycles' own intensity.",
    "world: colour c, strength s is a uniform radiance c s in Blender units, 683 c s nits.",
    "measured (units scene, one light at a time, albedo-1 planes): Cycles' sun gives L = E / pi and its "
    "point light of P W an intensity P / (4 pi) W/sr, the exporter's candela / 683, both within 1e-4.",
    "bounces: Cycles' max_bounces 0 is direct light only (camera ray, then light sampling); 1 adds one "
    "indirect bounce.",
    "Principled BSDF (Blender 3.4): diffuse is Disney's (Burley) lobe, not Lambert's; they differ at "
    "grazing light or view angles only; the specular lobe (F0 0.04) grows towards grazing views "
    "(Fresnel), e.g. the ambient scene's distant floor.",
]


# The dielectrics' roughness. Blender 3.4's Principled diffuse is Burley's, whose grazing factor
# F_D90 = 0.5 + 2 roughness cos^2(theta_d) is 1 (Lambert, glTF's diffuse) for light from the viewer's
# side at roughness 0.25; at 0.5 the far floors of the sun scenes came out up to 7% brighter than
# Lambert's (sun_direct 3.9%, helmet 8.7% against our frame), a difference of BRDF definitions, not of
# rendering.
DIFFUSE_ROUGHNESS = 0.25


def principled(name, colour, metallic=0.0, roughness=DIFFUSE_ROUGHNESS, specular=0.5):
    """A Principled BSDF material (GGX, subsurface 0) with these factors."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    bsdf = material.node_tree.nodes["Principled BSDF"]
    bsdf.distribution = "GGX"
    bsdf.inputs["Base Color"].default_value = (*colour, 1.0)
    bsdf.inputs["Subsurface"].default_value = 0.0
    bsdf.inputs["Metallic"].default_value = metallic
    bsdf.inputs["Specular"].default_value = specular
    bsdf.inputs["Roughness"].default_value = roughness
    return material


def add_mesh(operator, name, material, smooth=False, **kwargs):
    """Adds a primitive with `operator` (e.g. bpy.ops.mesh.primitive_cube_add), names it and gives it
    `material`; `smooth` shades it smooth."""
    operator(**kwargs)
    obj = bpy.context.active_object
    obj.name = name
    obj.data.name = name
    obj.data.materials.append(material)
    if smooth:
        for polygon in obj.data.polygons:
            polygon.use_smooth = True
    return obj


def aim(obj, target):
    """Turns `obj` so that its -Z points at `target`, +Y up (lights and cameras look down their -Z)."""
    direction = Vector(target) - obj.location
    obj.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()


def add_camera(location, target, fov_y_deg=45.0):
    """Adds the scene's camera at `location` looking at `target` with this vertical field of view."""
    data = bpy.data.cameras.new("Camera")
    data.sensor_fit = "VERTICAL"
    data.angle = math.radians(fov_y_deg)
    camera = bpy.data.objects.new("Camera", data)
    bpy.context.scene.collection.objects.link(camera)
    camera.location = location
    aim(camera, target)
    bpy.context.scene.camera = camera
    return camera


def add_light(name, kind, energy, location, target):
    """Adds a light (`kind` 'SUN', 'POINT' or 'SPOT'; `energy` W/m^2 for a sun, else W) at `location`
    pointing at `target`; a sun 0.53 degrees across, the others of radius 0."""
    light = bpy.data.lights.new(name, kind)
    light.energy = energy
    if kind == "SUN":
        light.angle = math.radians(0.53)
    else:
        light.shadow_soft_size = 0.0
    obj = bpy.data.objects.new(name, light)
    bpy.context.scene.collection.objects.link(obj)
    obj.location = location
    aim(obj, target)
    return obj


def add_sun(elevation_deg, azimuth_deg, energy=5.0):
    """Adds a sun of `energy` W/m^2 standing `elevation_deg` above the horizon, seen from the origin
    towards `azimuth_deg` (from +X towards +Y, Blender axes)."""
    e, a = math.radians(elevation_deg), math.radians(azimuth_deg)
    towards_sun = Vector((math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)))
    return add_light("Sun", "SUN", energy, towards_sun * 10.0, (0.0, 0.0, 0.0))


def set_world(radiance):
    """A uniform world of this radiance (Blender units; 0 for black)."""
    world = bpy.data.worlds.new("World") if bpy.context.scene.world is None else bpy.context.scene.world
    bpy.context.scene.world = world
    world.use_nodes = True
    background = world.node_tree.nodes["Background"]
    background.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    background.inputs["Strength"].default_value = radiance


def sun_floor_objects():
    """The sun scenes' floor (albedo 0.8), red cube and gold sphere."""
    floor = principled("Floor", (0.8, 0.8, 0.8))
    red = principled("Red", (0.8, 0.05, 0.05))
    gold = principled("Gold", (1.0, 0.766, 0.336), metallic=1.0, roughness=0.3)
    add_mesh(bpy.ops.mesh.primitive_plane_add, "Floor", floor, size=40.0)
    cube = add_mesh(bpy.ops.mesh.primitive_cube_add, "Cube", red, size=1.0, location=(-0.8, 0.2, 0.5))
    cube.rotation_euler = (0.0, 0.0, math.radians(25.0))
    add_mesh(
        bpy.ops.mesh.primitive_uv_sphere_add, "Sphere", gold, smooth=True,
        segments=64, ring_count=32, radius=0.6, location=(0.9, -0.2, 0.6),
    )
    add_sun(elevation_deg=40.0, azimuth_deg=-130.0)
    add_camera((0.9, -3.2, 2.3), (0.05, 0.0, 0.45))


def build_sun_direct():
    """A sun (5 W/m^2, 40 degrees up) on a white floor, a red cube and a gold sphere; direct light only."""
    sun_floor_objects()
    return {"bounces": 0, "world_radiance": 0.0}


def build_sun_bounce():
    """`sun_direct`'s scene with one diffuse or glossy bounce."""
    sun_floor_objects()
    return {"bounces": 1, "world_radiance": 0.0}


def build_room():
    """A closed 6 x 6 x 3 m room (albedo 0.7, faces turned inwards) with a point light (200 W) and a
    spot light (500 W, 50 degrees, blend 0.3) aimed at the floor, a box and a sphere; camera inside;
    direct light only."""
    wall = principled("Wall", (0.7, 0.7, 0.7))
    box = principled("Box", (0.7, 0.5, 0.3))
    ball = principled("Ball", (0.3, 0.5, 0.7), roughness=0.3)
    room = add_mesh(bpy.ops.mesh.primitive_cube_add, "Room", wall, size=1.0, location=(0.0, 0.0, 1.5))
    room.scale = (6.0, 6.0, 3.0)
    room.data.flip_normals()
    cube = add_mesh(bpy.ops.mesh.primitive_cube_add, "Box", box, size=0.8, location=(1.0, 0.9, 0.4))
    cube.rotation_euler = (0.0, 0.0, math.radians(30.0))
    add_mesh(
        bpy.ops.mesh.primitive_uv_sphere_add, "Ball", ball, smooth=True,
        segments=64, ring_count=32, radius=0.5, location=(-1.0, -0.4, 0.5),
    )
    add_light("Lamp", "POINT", 200.0, (1.2, 1.5, 2.4), (1.2, 1.5, 0.0))
    spot = add_light("Spot", "SPOT", 500.0, (-1.8, -1.5, 2.9), (-1.0, -0.4, 0.0))
    spot.data.spot_size = math.radians(50.0)
    spot.data.spot_blend = 0.3
    add_camera((2.6, -2.7, 1.7), (-0.6, 0.6, 0.7))
    return {"bounces": 0, "world_radiance": 0.0}


def downscale_images(folder):
    """Scales every image to at most HELMET_TEXTURE_SIZE a side, saves it into `folder` (JPEG, or PNG
    where it has alpha) and puts the saved file in its place, so that the render and the glb's
    embedded copies hold the same pixels (the glTF importer packs the originals, which a reload or the
    exporter would otherwise read)."""
    for image in list(bpy.data.images):
        if image.source != "FILE":
            continue
        width, height = image.size
        factor = min(1.0, HELMET_TEXTURE_SIZE / max(width, height))
        image.scale(max(1, round(width * factor)), max(1, round(height * factor)))
        alpha = image.depth == 32
        name = os.path.splitext(os.path.basename(image.filepath))[0] or image.name
        image.filepath_raw = os.path.join(folder, name + (".png" if alpha else ".jpg"))
        image.file_format = "PNG" if alpha else "JPEG"
        image.save()
        scaled = bpy.data.images.load(image.filepath_raw)
        scaled.colorspace_settings.name = image.colorspace_settings.name
        scaled.alpha_mode = image.alpha_mode
        image.user_remap(scaled)
        bpy.data.images.remove(image)


def build_helmet(work_dir):
    """The Khronos FlightHelmet (CC0) on a white floor under the sun (5 W/m^2, 40 degrees up), its
    textures downscaled to 256 px and its meshes decimated to 0.6 (a glb under 2 MB); direct light
    only."""
    if "bool" not in vars(np):
        # Blender 3.4's glTF importer asks for np.bool, which NumPy 1.24 removed.
        np.bool = bool
    bpy.ops.import_scene.gltf(filepath=HELMET)
    helmet = [o for o in bpy.context.scene.objects if o.type == "MESH"]
    for obj in helmet:
        obj.modifiers.new("Decimate", "DECIMATE").ratio = HELMET_DECIMATE_RATIO
    downscale_images(work_dir)
    for material in bpy.data.materials:
        for node in material.node_tree.nodes if material.use_nodes else ():
            if node.type == "BSDF_PRINCIPLED":
                node.distribution = "GGX"
                node.inputs["Subsurface"].default_value = 0.0
    low = min((o.matrix_world @ Vector(c)).z for o in helmet for c in o.bound_box)
    floor = principled("Floor", (0.8, 0.8, 0.8))
    add_mesh(bpy.ops.mesh.primitive_plane_add, "Floor", floor, size=20.0, location=(0.0, 0.0, low))
    add_sun(elevation_deg=40.0, azimuth_deg=-60.0)
    # The helmet stands 0.72 m tall, its middle at (0, -0.04, 0.41).
    add_camera((0.5, -1.0, 0.65), (0.0, -0.04, 0.4))
    return {
        "bounces": 0,
        "world_radiance": 0.0,
        "texture_size": HELMET_TEXTURE_SIZE,
        "decimate_ratio": HELMET_DECIMATE_RATIO,
    }


def build_ambient():
    """Spheres of albedo 0.5 and 1.0 on a floor of albedo 0.5 (all dielectric), lit only
    by a uniform white world of radiance 1 (Blender units); no lights; direct light only (the world
    lights each surface once)."""
    half = principled("Half", (0.5, 0.5, 0.5))
    white = principled("White", (1.0, 1.0, 1.0))
    add_mesh(bpy.ops.mesh.primitive_plane_add, "Floor", half, size=20.0)
    for name, material, x in (("SphereHalf", half, -0.8), ("SphereWhite", white, 0.8)):
        add_mesh(
            bpy.ops.mesh.primitive_uv_sphere_add, name, material, smooth=True,
            segments=64, ring_count=32, radius=0.6, location=(x, 0.0, 0.6),
        )
    add_camera((0.0, -4.0, 1.6), (0.0, 0.0, 0.45))
    return {"bounces": 0, "world_radiance": 1.0}


def build_units():
    """Two white planes (base colour 1, specular 0, roughness 1, dielectric), 2 x 2 m: one under a sun of
    5 W/m^2 straight down, the other 1 m under a 100 W point light; seen from above; direct only."""
    white = principled("White", (1.0, 1.0, 1.0), roughness=1.0, specular=0.0)
    add_mesh(bpy.ops.mesh.primitive_plane_add, "SunPlane", white, size=2.0, location=(-1.5, 0.0, 0.0))
    add_mesh(bpy.ops.mesh.primitive_plane_add, "PointPlane", white, size=2.0, location=(1.5, 0.0, 0.0))
    add_light("Sun", "SUN", 5.0, (-1.5, 0.0, 5.0), (-1.5, 0.0, 0.0))
    add_light("Lamp", "POINT", 100.0, (1.5, 0.0, 1.0), (1.5, 0.0, 0.0))
    add_camera((0.0, -0.8, 5.0), (0.0, 0.0, 0.0))
    return {"bounces": 0, "world_radiance": 0.0}


# Each scene's builder and committed sample count (see the noise figures in its meta.json).
SCENES = {
    "sun_direct": (build_sun_direct, 512),
    "sun_bounce": (build_sun_bounce, 3072),
    "room": (build_room, 1024),
    "helmet": (build_helmet, 512),
    "ambient": (build_ambient, 4096),
    "units": (build_units, 1024),
}


def configure_render(samples, bounces, seed):
    """Cycles' settings for a reference (see the module notes) with `bounces` light bounces."""
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    cycles = scene.cycles
    cycles.device = "CPU"
    cycles.samples = samples
    cycles.use_adaptive_sampling = False
    cycles.use_denoising = False
    cycles.seed = seed
    cycles.use_animated_seed = False
    cycles.pixel_filter_type = "BOX"
    cycles.filter_width = cycles.bl_rna.properties["filter_width"].hard_min
    cycles.sample_clamp_direct = 0.0
    cycles.sample_clamp_indirect = 0.0
    cycles.light_sampling_threshold = 0.0
    cycles.use_guiding = False
    cycles.caustics_reflective = True
    cycles.caustics_refractive = True
    cycles.blur_glossy = 0.0
    cycles.max_bounces = bounces
    cycles.diffuse_bounces = bounces
    cycles.glossy_bounces = bounces
    cycles.transmission_bounces = 0
    cycles.volume_bounces = 0
    render = scene.render
    render.resolution_x, render.resolution_y = WIDTH, HEIGHT
    render.resolution_percentage = 100
    render.film_transparent = False
    render.use_compositing = False
    render.use_sequencer = False
    view = scene.view_settings
    view.view_transform = "Standard"
    view.look = "None"
    view.exposure = 0.0
    view.gamma = 1.0
    image = render.image_settings
    image.file_format = "OPEN_EXR"
    image.color_mode = "RGBA"
    image.color_depth = "32"
    image.exr_codec = "ZIP"


def render_to(path, seed):
    """Renders the scene with `seed` to the EXR `path`; returns the seconds it took."""
    bpy.context.scene.cycles.seed = seed
    bpy.context.scene.render.filepath = path
    start = time.perf_counter()
    bpy.ops.render.render(write_still=True)
    return time.perf_counter() - start


def read_exr(path):
    """An EXR's pixels as float32 (HEIGHT, WIDTH, 4), row 0 at the bottom (Blender's order)."""
    image = bpy.data.images.load(path, check_existing=False)
    width, height = image.size
    pixels = np.empty(width * height * 4, dtype=np.float32)
    image.pixels.foreach_get(pixels)
    bpy.data.images.remove(image)
    return pixels.reshape(height, width, 4)


def relative_noise(a, b):
    """Mean and median relative difference of two renders over the lit pixels of `a` (see the module
    notes); the mean is the figure, the median shows how much of it a few fireflies make."""
    la, lb = a[..., :3] @ LUMINANCE, b[..., :3] @ LUMINANCE
    lit = la > LIT_FRACTION * np.percentile(la, BRIGHT_PERCENTILE)
    difference = np.abs(la[lit] - lb[lit]) / (0.5 * (la[lit] + lb[lit]))
    return float(difference.mean()), float(np.median(difference))


def pixel_rays(camera):
    """Origins and unit directions (HEIGHT, WIDTH, 3), Blender world axes, of the rays through the pixel
    centres (row 0 at the bottom)."""
    scene = bpy.context.scene
    top_right, bottom_right, bottom_left, top_left = camera.data.view_frame(scene=scene)
    u = (np.arange(WIDTH) + 0.5) / WIDTH
    v = (np.arange(HEIGHT) + 0.5) / HEIGHT
    bl, br, tl = (np.array(c) for c in (bottom_left, bottom_right, top_left))
    local = bl + u[None, :, None] * (br - bl) + v[:, None, None] * (tl - bl)
    world = np.array(camera.matrix_world)
    points = local @ world[:3, :3].T + world[:3, 3]
    origin = world[:3, 3]
    directions = points - origin
    directions /= np.linalg.norm(directions, axis=-1, keepdims=True)
    return np.broadcast_to(origin, directions.shape), directions


def floor_hits(camera):
    """Where each pixel's centre ray meets the plane z = 0 (HEIGHT, WIDTH, 3), and whether it does."""
    origins, directions = pixel_rays(camera)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -origins[..., 2] / directions[..., 2]
    hits = origins + t[..., None] * directions
    return hits, t > 0.0


def ratio(measured, predicted, mask):
    """Mean, min and max of measured / predicted luminance over `mask`, with the pixel count."""
    r = (measured[..., :3] @ LUMINANCE)[mask] / predicted[mask]
    return {"mean": float(r.mean()), "min": float(r.min()), "max": float(r.max()), "pixels": int(r.size)}


def units_check(out_dir, samples):
    """Renders `units` with one light at a time and compares its planes with the predictions: sun,
    L = E / pi with E = 5 W/m^2; point, L = E / pi with E = I cos(theta) / d^2 and I the exporter's
    candela / 683 = P / (4 pi) W/sr. Pixels are those whose centre ray meets a plane at least 0.2 m
    inside its edge (and, for the point light, within 0.6 m of the spot under it)."""
    scene = bpy.context.scene
    sun, lamp = scene.objects["Sun"], scene.objects["Lamp"]
    hits, ahead = floor_hits(scene.camera)
    results = {}
    for light, other, centre in ((sun, lamp, (-1.5, 0.0)), (lamp, sun, (1.5, 0.0))):
        other.hide_render = True
        path = os.path.join(out_dir, f"{light.name}.exr")
        render_to(path, SEED)
        pixels = read_exr(path)
        other.hide_render = False
        dx, dy = hits[..., 0] - centre[0], hits[..., 1] - centre[1]
        mask = ahead & (np.abs(dx) < 0.8) & (np.abs(dy) < 0.8)
        if light is sun:
            predicted = np.full(dx.shape, sun.data.energy / math.pi)
            key = "sun"
        else:
            mask &= np.hypot(dx, dy) < 0.6
            height = lamp.location.z
            distance_sq = dx * dx + dy * dy + height * height
            intensity = lamp.data.energy / (4.0 * math.pi)
            predicted = intensity * height / distance_sq ** 1.5 / math.pi
            key = "point"
        results[key] = ratio(pixels, predicted, mask)
    results["note"] = (
        "measured / predicted pixel values on albedo-1 planes, one light at a time: sun L = E / pi "
        "(E = 5 W/m^2); point L = I cos(theta) / (pi d^2) with I = P / (4 pi) W/sr, the glTF "
        "exporter's candela / 683"
    )
    return results


def ambient_check(pixels, camera):
    """`ambient`'s sky pixels (rays going up, clear of the spheres) against the world's radiance, 1.

    The floor is no unit check: at the grazing angles it is seen at, its specular lobe (Fresnel) adds
    a good part of its value."""
    origins, directions = pixel_rays(camera)
    mask = directions[..., 2] > 0.0
    for x in (-0.8, 0.8):
        centre = np.array([x, 0.0, 0.6])
        mask &= np.linalg.norm(np.cross(centre - origins, directions), axis=-1) > 0.7
    result = ratio(pixels, np.full(mask.shape, 1.0), mask)
    result["note"] = "pixels seeing the world against its radiance c s = 1 (Blender units)"
    return result


def ours(v):
    """A Blender-axes vector in our (glTF) axes, as a list."""
    return list(OURS_FROM_BLENDER @ Vector(v))


def scene_facts():
    """The camera and lights in our axes (metres; directions are where they point or light travels)."""
    scene = bpy.context.scene
    camera = scene.camera
    facts = {
        "camera": {
            "position": ours(camera.matrix_world.translation),
            "forward": ours(camera.matrix_world.to_3x3() @ Vector((0.0, 0.0, -1.0))),
            "up": ours(camera.matrix_world.to_3x3() @ Vector((0.0, 1.0, 0.0))),
            "fov_y_deg": math.degrees(camera.data.angle),
        },
        "lights": [],
    }
    for obj in scene.objects:
        if obj.type != "LIGHT":
            continue
        light = obj.data
        entry = {
            "name": obj.name,
            "type": light.type.lower(),
            "position": ours(obj.matrix_world.translation),
            "direction": ours(obj.matrix_world.to_3x3() @ Vector((0.0, 0.0, -1.0))),
            "colour": list(light.color),
        }
        if light.type == "SUN":
            entry.update(irradiance_w_m2=light.energy, gltf_lux=light.energy * WATTS_TO_LUMENS,
                         angle_deg=math.degrees(light.angle))
        else:
            entry.update(power_w=light.energy,
                         gltf_candela=light.energy / (4.0 * math.pi) * WATTS_TO_LUMENS,
                         radius_m=light.shadow_soft_size)
        if light.type == "SPOT":
            entry.update(spot_size_deg=math.degrees(light.spot_size), spot_blend=light.spot_blend)
        facts["lights"].append(entry)
    return facts


def parse_args(argv):
    """(scene, out_dir, samples or None) from the arguments after `--`."""
    args = argv[argv.index("--") + 1 :] if "--" in argv else []
    samples = None
    if "--samples" in args:
        i = args.index("--samples")
        samples = int(args[i + 1])
        del args[i : i + 2]
    if len(args) != 2 or args[0] not in SCENES:
        print(
            "usage: blender -b --factory-startup --python reference_scenes.py -- SCENE OUT_DIR "
            f"[--samples N]\nscenes: {', '.join(SCENES)}",
            file=sys.stderr,
        )
        sys.exit(2)
    return args[0], os.path.abspath(args[1]), samples


def main():
    """Builds, exports, renders (twice, for the noise figure) and describes one scene."""
    name, out_dir, samples = parse_args(sys.argv)
    build, default_samples = SCENES[name]
    samples = samples or default_samples
    os.makedirs(out_dir, exist_ok=True)
    with tempfile.TemporaryDirectory() as work_dir:
        export_unity.clear_scene()
        facts = build(work_dir) if name == "helmet" else build()
        set_world(facts["world_radiance"])
        configure_render(samples, facts.pop("bounces"), SEED)
        bpy.context.view_layer.update()
        glb = os.path.join(out_dir, "scene.glb")
        export_unity.export_glb(glb, export_lights=True, export_cameras=True)
        reference = os.path.join(out_dir, "reference.exr")
        seconds = render_to(reference, SEED)
        second = os.path.join(work_dir, "second.exr")
        render_to(second, NOISE_SEED)
        pixels = read_exr(reference)
        noise = relative_noise(pixels, read_exr(second))
        meta = {
            "scene": name,
            "description": " ".join(build.__doc__.split()),
            "blender_version": bpy.app.version_string,
            "samples": samples,
            "seed": SEED,
            "max_bounces": bpy.context.scene.cycles.max_bounces,
            "diffuse_bounces": bpy.context.scene.cycles.diffuse_bounces,
            "glossy_bounces": bpy.context.scene.cycles.glossy_bounces,
            "transparent_max_bounces": bpy.context.scene.cycles.transparent_max_bounces,
            "seconds": round(seconds, 2),
            "threads": bpy.context.scene.render.threads,
            "resolution": [WIDTH, HEIGHT],
            "pixel_filter": f"BOX {bpy.context.scene.cycles.filter_width:.2f} px",
            "noise_rel_mean": noise[0],
            "noise_rel_median": noise[1],
            "noise_seed": NOISE_SEED,
            "glb_bytes": os.path.getsize(glb),
            "world_radiance": facts.pop("world_radiance"),
            **facts,
            **scene_facts(),
            "unit_notes": UNIT_NOTES,
        }
        meta["world_radiance_nits"] = meta["world_radiance"] * WATTS_TO_LUMENS
        if name == "units":
            meta["unit_check"] = units_check(work_dir, samples)
        if name == "ambient":
            meta["ambient_check"] = ambient_check(pixels, bpy.context.scene.camera)
    with open(os.path.join(out_dir, "meta.json"), "w") as f:
        json.dump(meta, f, indent=2)
        f.write("\n")
    print(
        f"reference_scenes: {name}: {samples} samples, {seconds:.1f} s, "
        f"noise {meta['noise_rel_mean']:.2e}, glb {meta['glb_bytes']} bytes"
    )
    for check in ("unit_check", "ambient_check"):
        if check in meta:
            print(f"reference_scenes: {check}: {json.dumps(meta[check])}")


if __name__ == "__main__":
    main()
