"""A small scripted Blender scene for `odibr blender`: a closed room around the origin (where
odibr's rigs are centred) with a textured cube, a slanted plane and a sphere.

    blender -b --factory-startup --python example_scene.py -- SCENE.blend [--animate] [--unit M]

Writes SCENE.blend, and beside it SCENE.planes.json: the exact planes of the scene (object index,
a point and the unit normal in world coordinates in metres, MPEG axes: X forward, Y left, Z up),
which the tests compare depth maps with. --animate moves the sphere over frames 1-10; --unit M
builds the same scene in Blender units of M metres (0.01: centimetres).

Lighting is two point lamps with sharp shadows and no bounce light, so that few samples give a
clean image (the pixel filter's anti-aliasing is all that is left to sample). The sky outside
lights nothing; a camera outside the room sees it, as the world background without depth.
"""

import json
import math
import os
import sys

import bpy
from mathutils import Vector


def material(name, build, moving=False):
    """A diffuse material whose colour is a solid texture of the world position, or of the
    object's own coordinates for an object that moves (its texture moves with it)."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = nodes["Principled BSDF"]
    bsdf.inputs["Specular"].default_value = 0.0
    bsdf.inputs["Roughness"].default_value = 1.0
    if moving:
        vector = nodes.new("ShaderNodeTexCoord").outputs["Object"]
    else:
        # The world position in metres, whatever the scene's unit.
        metres = nodes.new("ShaderNodeVectorMath")
        metres.operation = "SCALE"
        metres.inputs["Scale"].default_value = bpy.context.scene.unit_settings.scale_length
        links.new(nodes.new("ShaderNodeNewGeometry").outputs["Position"], metres.inputs[0])
        vector = metres.outputs["Vector"]
    colour = build(nodes, links, vector)
    links.new(colour, bsdf.inputs["Base Color"])
    return mat


def checker(scale, a, b):
    def build(nodes, links, vector):
        tex = nodes.new("ShaderNodeTexChecker")
        tex.inputs["Scale"].default_value = scale
        tex.inputs["Color1"].default_value = (*a, 1)
        tex.inputs["Color2"].default_value = (*b, 1)
        links.new(vector, tex.inputs["Vector"])
        return tex.outputs["Color"]
    return build


def ramped(node_type, scale, a, b, **inputs):
    """A texture's factor mapped from colour a to colour b."""
    def build(nodes, links, vector):
        tex = nodes.new(node_type)
        tex.inputs["Scale"].default_value = scale
        for name, value in inputs.items():
            tex.inputs[name].default_value = value
        ramp = nodes.new("ShaderNodeValToRGB")
        ramp.color_ramp.elements[0].color = (*a, 1)
        ramp.color_ramp.elements[1].color = (*b, 1)
        links.new(vector, tex.inputs["Vector"])
        links.new(tex.outputs["Fac"], ramp.inputs["Fac"])
        return ramp.outputs["Color"]
    return build


def noise(scale, a, b):
    return ramped("ShaderNodeTexNoise", scale, a, b, Detail=4)


def stripes(scale, a, b):
    return ramped("ShaderNodeTexWave", scale, a, b)


def add(obj, mat, index):
    obj.data.materials.append(mat)
    obj.pass_index = index
    return obj


def plane(name, size, location, rotation, mat, index):
    # A grid rather than a single quad: vertices all over it, for projection checks.
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=8, y_subdivisions=8, size=1,
                                    location=location, rotation=rotation)
    obj = bpy.context.object
    obj.name = name
    obj.scale = (size[0], size[1], 1)
    return add(obj, mat, index)


def plane_record(obj):
    """The object's plane: its origin and its local +Z in world coordinates."""
    normal = (obj.matrix_world.to_3x3() @ Vector((0, 0, 1))).normalized()
    return {"index": obj.pass_index, "name": obj.name, "point": list(obj.location),
            "normal": list(normal)}


def in_units(scene, metres_per_unit):
    """The scene built in metres, moved to units of metres_per_unit: the same scene to a camera
    given in metres, as odibr places it."""
    scene.unit_settings.system = "METRIC"
    scene.unit_settings.scale_length = metres_per_unit
    for obj in scene.objects:
        obj.location /= metres_per_unit
        obj.scale /= metres_per_unit
        if obj.type == "LIGHT":  # irradiance falls with the squared distance in units
            obj.data.energy /= metres_per_unit ** 2
        if obj.animation_data and obj.animation_data.action:
            for curve in obj.animation_data.action.fcurves:
                if curve.data_path != "location":
                    continue
                for key in curve.keyframe_points:
                    key.co[1] /= metres_per_unit
                    key.handle_left[1] /= metres_per_unit
                    key.handle_right[1] /= metres_per_unit


def build_scene(animate, metres_per_unit):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.unit_settings.scale_length = metres_per_unit  # read by the materials
    scene.render.engine = "CYCLES"
    scene.cycles.max_bounces = 0
    scene.view_settings.view_transform = "Standard"

    grey = ((0.2, 0.2, 0.22), (0.7, 0.68, 0.6))
    planes = []
    floor = plane("floor", (9, 7), (0, 0, -1.5), (0, 0, 0),
                  material("floor", checker(1, *grey)), 4)
    planes.append(floor)
    walls = material("walls", noise(0.8, (0.15, 0.3, 0.5), (0.8, 0.75, 0.5)))
    half_x, half_y, height = 4.5, 3.5, 3.0
    for name, location, rotation, size in [
            ("wall_front", (half_x, 0, 0), (0, math.radians(90), 0), (height, 2 * half_y)),
            ("wall_back", (-half_x, 0, 0), (0, math.radians(90), 0), (height, 2 * half_y)),
            ("wall_left", (0, half_y, 0), (math.radians(90), 0, 0), (2 * half_x, height)),
            ("wall_right", (0, -half_y, 0), (math.radians(90), 0, 0), (2 * half_x, height))]:
        planes.append(plane(name, size, location, rotation, walls, 5 + len(planes) - 1))
    planes.append(plane("ceiling", (2 * half_x, 2 * half_y), (0, 0, height / 2), (0, 0, 0),
                        material("ceiling", noise(0.6, (0.5, 0.5, 0.45), (0.9, 0.88, 0.8))), 9))

    slanted = plane("slanted", (1.6, 1.2), (2.2, 1.4, -0.2),
                    (math.radians(70), 0, math.radians(-30)),
                    material("slanted", stripes(3, (0.8, 0.2, 0.1), (0.95, 0.9, 0.7))), 2)
    planes.append(slanted)

    bpy.ops.mesh.primitive_cube_add(size=0.8, location=(2.0, -1.2, -0.6),
                                    rotation=(0, 0, math.radians(25)))
    add(bpy.context.object, material("cube", checker(4, (0.1, 0.5, 0.2), (0.9, 0.9, 0.85))), 1)

    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.5, segments=64, ring_count=32,
                                         location=(-1.8, 1.0, 0.0))
    sphere = add(bpy.context.object,
                 material("sphere", noise(6, (0.6, 0.1, 0.4), (1.0, 0.85, 0.3)), moving=True), 3)
    bpy.ops.object.shade_smooth()
    if animate:
        scene.frame_start, scene.frame_end = 1, 10
        sphere.keyframe_insert("location", frame=1)
        sphere.location = (-1.8, -1.0, 0.3)
        sphere.keyframe_insert("location", frame=10)

    for location, power in [((0.6, 0.4, 1.2), 400.0), ((-2.5, -1.8, 0.6), 150.0)]:
        bpy.ops.object.light_add(type="POINT", location=location)
        bpy.context.object.data.energy = power
        bpy.context.object.data.shadow_soft_size = 0.0

    # A sky seen by camera rays only: it lights nothing, so the image is what the suns light.
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    path = nodes.new("ShaderNodeLightPath")
    sky, dark = nodes.new("ShaderNodeBackground"), nodes.new("ShaderNodeBackground")
    sky.inputs["Color"].default_value = (0.45, 0.6, 0.9, 1)
    dark.inputs["Strength"].default_value = 0.0
    mix = nodes.new("ShaderNodeMixShader")
    links.new(path.outputs["Is Camera Ray"], mix.inputs["Fac"])
    links.new(dark.outputs["Background"], mix.inputs[1])
    links.new(sky.outputs["Background"], mix.inputs[2])
    links.new(mix.outputs["Shader"], nodes["World Output"].inputs["Surface"])
    scene.world = world
    records = [plane_record(p) for p in planes]
    if metres_per_unit != 1:
        in_units(scene, metres_per_unit)
    return records


def main():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if not args:
        sys.exit("usage: blender -b --python example_scene.py -- SCENE.blend [--animate] "
                 "[--unit METRES]")
    out = os.path.abspath(args[0])
    unit = float(args[args.index("--unit") + 1]) if "--unit" in args else 1.0
    planes = build_scene("--animate" in args[1:], unit)
    bpy.ops.wm.save_as_mainfile(filepath=out)
    with open(os.path.splitext(out)[0] + ".planes.json", "w") as f:
        json.dump({"planes": planes}, f, indent=1)


if __name__ == "__main__":
    main()
