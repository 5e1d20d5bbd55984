# Renders one mesh with Blender from the cameras edgebench wrote (NNNNN.json), for the side-by-side
# timing in bench/bench_render_blender.sh. Run: blender -b --factory-startup -P blender_views.py --
#   MESH CAMERA_FOLDER OUT_FOLDER WORKBENCH|CYCLES|CYCLES_DIRECT|STUDIO SAMPLES
# CYCLES keeps Blender's factory light paths (12 bounces); CYCLES_DIRECT traces direct light
# only, the work edgebench's flat shading does. STUDIO sets up the scene of `render --shading
# studio` in Cycles, from the lights that CAMERA_FOLDER/../index.json records (docs/RENDER.md,
# "Studio shading"): two suns of zero angle (the key casting shadows, the fill not), a uniform
# world (transparent to the camera), direct light only, each
# material as Diffuse (colour x (1 - metallic)) + Glossy GGX (mix(0.04, colour, metallic),
# roughness) with the importer's base colour and texture, the file's normals where it has them
# (else flat faces), a one-pixel box filter; it writes linear RGBA EXRs (no tone curve: the
# comparison, bench/render_psnr.py, applies edgebench's).
# The mesh is put in edgebench's render frame (render/src/render_frame.cpp: centred on its box,
# longest side 1, glTF/OBJ +Y up as Blender's +Z); each view is a multilayer EXR with colour,
# depth and normal (and, in Cycles, the albedo pass), at the camera's resolution and field of view.
import glob
import json
import os
import sys

import bpy
from mathutils import Matrix, Vector

mesh_path, camera_folder, out_folder, engine, samples = sys.argv[sys.argv.index("--") + 1:]
samples = int(samples)
bpy.ops.wm.read_factory_settings(use_empty=True)
ext = os.path.splitext(mesh_path)[1].lower()
if ext == ".obj":
    bpy.ops.wm.obj_import(filepath=mesh_path)  # forward -Z, up +Y: (x, y, z) -> (x, -z, y), as edgebench
elif ext in (".glb", ".gltf"):
    bpy.ops.import_scene.gltf(filepath=mesh_path)
elif ext == ".ply":
    bpy.ops.import_mesh.ply(filepath=mesh_path)
elif ext == ".stl":
    bpy.ops.import_mesh.stl(filepath=mesh_path)
else:
    sys.exit(f"blender_views.py: {mesh_path}: only OBJ, glTF, PLY and STL are imported here")

meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
corners = [o.matrix_world @ v.co for o in meshes for v in o.data.vertices]  # the vertices' box, as edgebench's
lo = Vector([min(c[i] for c in corners) for i in range(3)])
hi = Vector([max(c[i] for c in corners) for i in range(3)])
scale = 1.0 / max(hi - lo)
to_frame = Matrix.Diagonal((scale, scale, scale, 1.0)) @ Matrix.Translation(-(lo + hi) / 2)
for o in meshes:
    o.matrix_world = to_frame @ o.matrix_world

scene = bpy.context.scene
camera_data = bpy.data.cameras.new("camera")
camera = bpy.data.objects.new("camera", camera_data)
scene.collection.objects.link(camera)
scene.camera = camera
camera_data.sensor_fit = "HORIZONTAL"
camera_data.clip_start, camera_data.clip_end = 0.01, 100.0
scene.render.film_transparent = True
scene.render.threads_mode = "AUTO"
scene.render.image_settings.file_format = "OPEN_EXR_MULTILAYER"
scene.render.image_settings.color_depth = "32"
scene.render.image_settings.exr_codec = "ZIP"
layer = scene.view_layers[0]
layer.use_pass_z = True
def studio_scene(lights, normals):
    """The scene of edgebench's studio shading (see the header)."""
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = 0  # direct light only: suns and the world, with shadows
    scene.cycles.light_sampling_threshold = 0.0
    scene.cycles.pixel_filter_type = "BOX"
    scene.cycles.filter_width = 1.0
    scene.cycles.sample_clamp_direct = 0.0
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_mode = "RGBA"
    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    background = world.node_tree.nodes["Background"]
    background.inputs["Color"].default_value = (lights["environment"],) * 3 + (1.0,)
    background.inputs["Strength"].default_value = 1.0
    scene.world = world
    for name, shadow in (("key", True), ("fill", False)):
        data = bpy.data.lights.new(name, "SUN")
        data.energy = lights[name + "_irradiance"]
        data.angle = 0.0
        data.cycles.cast_shadow = shadow
        sun = bpy.data.objects.new(name, data)
        sun.rotation_euler = Vector(lights[name + "_direction"]).to_track_quat("Z", "Y").to_euler()  # it shines along its -Z
        scene.collection.objects.link(sun)
    gltf = ext in (".glb", ".gltf")
    default = bpy.data.materials.new("edgebench default")
    default.diffuse_color = (0.8, 0.8, 0.8, 1.0)
    default.use_nodes = True
    for o in meshes:
        o.cycles.shadow_terminator_geometry_offset = 0.0
        if not o.data.materials:
            o.data.materials.append(default)
        if normals == "flat" or not o.data.has_custom_normals:
            for polygon in o.data.polygons:
                polygon.use_smooth = False
    for material in {m for o in meshes for m in o.data.materials if m}:
        material.use_nodes = True
        nodes, links = material.node_tree.nodes, material.node_tree.links
        principled = next((n for n in nodes if n.type == "BSDF_PRINCIPLED"), None)
        colour_link = None
        colour = (0.8, 0.8, 0.8, 1.0)
        metallic, roughness = 0.0, 0.5  # edgebench's rule for formats without metallic-roughness
        if principled is not None:
            socket = principled.inputs["Base Color"]
            colour = tuple(socket.default_value)
            colour_link = socket.links[0].from_socket if socket.links else None
            if gltf:
                metallic = principled.inputs["Metallic"].default_value
                roughness = principled.inputs["Roughness"].default_value
        output = next(n for n in nodes if n.type == "OUTPUT_MATERIAL")
        diffuse_colour = nodes.new("ShaderNodeMixRGB")
        diffuse_colour.blend_type = "MULTIPLY"
        diffuse_colour.inputs["Fac"].default_value = 1.0
        diffuse_colour.inputs["Color2"].default_value = (1 - metallic,) * 3 + (1.0,)
        glossy_colour = nodes.new("ShaderNodeMixRGB")
        glossy_colour.blend_type = "MIX"
        glossy_colour.inputs["Fac"].default_value = metallic
        glossy_colour.inputs["Color1"].default_value = (0.04, 0.04, 0.04, 1.0)
        for target in (diffuse_colour.inputs["Color1"], glossy_colour.inputs["Color2"]):
            if colour_link is not None:
                links.new(colour_link, target)
            else:
                target.default_value = colour
        diffuse = nodes.new("ShaderNodeBsdfDiffuse")
        diffuse.inputs["Roughness"].default_value = 0.0
        glossy = nodes.new("ShaderNodeBsdfGlossy")
        glossy.distribution = "GGX"
        glossy.inputs["Roughness"].default_value = roughness
        links.new(diffuse_colour.outputs["Color"], diffuse.inputs["Color"])
        links.new(glossy_colour.outputs["Color"], glossy.inputs["Color"])
        add = nodes.new("ShaderNodeAddShader")
        links.new(diffuse.outputs["BSDF"], add.inputs[0])
        links.new(glossy.outputs["BSDF"], add.inputs[1])
        links.new(add.outputs["Shader"], output.inputs["Surface"])


if engine == "STUDIO":
    options = json.load(open(os.path.join(camera_folder, os.pardir, "index.json")))["options"]
    studio_scene(options["lights"], options.get("normals", "file"))
elif engine.startswith("CYCLES"):
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False
    if engine == "CYCLES_DIRECT":
        scene.cycles.max_bounces = 0
    layer.use_pass_normal = True
    layer.use_pass_diffuse_color = True
    world = bpy.data.worlds.new("world")
    world.color = (0.2, 0.2, 0.2)  # edgebench's ambient term
    scene.world = world
else:
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.render_aa = str(samples)
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "MATERIAL"
    layer.use_pass_normal = True  # ignored where the engine has no such pass

os.makedirs(out_folder, exist_ok=True)
for path in sorted(glob.glob(os.path.join(camera_folder, "[0-9]" * 5 + ".json"))):
    c = json.load(open(path))
    scene.render.resolution_x, scene.render.resolution_y = c["width"], c["height"]
    scene.render.resolution_percentage = 100
    camera_data.angle = c["x_fov"]
    # edgebench's camera axes: x right, y down, z forward; Blender's camera looks down its -Z with +Y up.
    x, y, z, o = (Vector(c[k]) for k in ("x", "y", "z", "origin"))
    camera.matrix_world = Matrix(((x[0], -y[0], -z[0], o[0]), (x[1], -y[1], -z[1], o[1]), (x[2], -y[2], -z[2], o[2]), (0, 0, 0, 1)))
    scene.render.filepath = os.path.join(out_folder, os.path.basename(path)[:-5] + ".exr")
    bpy.ops.render.render(write_still=True)
