"""What Blender itself says about odibr's cameras, for the convention tests.

    blender -b --factory-startup --python probe.py -- PROBE.json

PROBE.json: {"module_dir": python/blender, "scene": .blend, "out": folder, "cameras":
[{"name", "camera": <blenderCameraJson>}]}. Puts each camera on Blender's camera with
odibr_blender's own functions, renders its passes (one sample: position, Z and object index at
the pixel centre) to OUT/NAME.exr and, for perspective cameras, writes Blender's own projection
(bpy_extras' world_to_camera_view) of every mesh vertex of the scene to OUT/NAME.json.
"""

import json
import os
import sys

import bpy
from bpy_extras.object_utils import world_to_camera_view

probe = json.load(open(sys.argv[sys.argv.index("--") + 1]))
sys.path.insert(0, probe["module_dir"])
import odibr_blender  # noqa: E402

scene = odibr_blender.open_scene(probe["scene"])
odibr_blender.configure(scene, samples=1, seed=0)
camera = odibr_blender.odibr_camera(scene)
depsgraph = bpy.context.evaluated_depsgraph_get()
vertices = []
for obj in scene.objects:
    if obj.type == "MESH":
        mesh = obj.evaluated_get(depsgraph).to_mesh()
        vertices += [obj.matrix_world @ v.co for v in mesh.vertices]
for item in probe["cameras"]:
    odibr_blender.apply_camera(scene, camera, item["camera"])
    bpy.context.view_layer.update()
    scene.render.filepath = os.path.join(probe["out"], item["name"] + ".exr")
    bpy.ops.render.render(write_still=True)
    if item["camera"]["type"] == "PERSP":
        projected = [list(world_to_camera_view(scene, camera, v)) for v in vertices]
        with open(os.path.join(probe["out"], item["name"] + ".json"), "w") as f:
            json.dump({"world": [list(v) for v in vertices], "view": projected}, f)
