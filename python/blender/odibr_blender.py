"""Blender's side of `odibr blender`: renders the cameras of a job file with Cycles.

Run by odibr as
    blender -b --factory-startup --python-exit-code 3 --python odibr_blender.py -- JOB.json

JOB.json (written by odibr, see src/capture/blender_capture.cpp) names the scene, the render
settings and one item per camera and frame: the Blender camera (already in Blender's conventions,
in metres) and the multilayer EXR to write. Each EXR holds the linear colour (Combined), the
Cycles Z pass, the world position and the object index, in the scene's units; odibr scales their
depth by the metres per unit that the "ready" message states and turns them into the light
field's files.

Data passes (Z, position, index) come from the pixel centre's sample, colour from every sample
under the scene's pixel filter: a depth map exact at pixel centres, as odibr expects.

Messages to odibr are single lines "ODIBR {json}" on stdout; everything else Blender prints is
odibr's log.
"""

import json
import sys
import time

import bpy
from mathutils import Matrix

# Object types Cycles renders as surfaces or volumes.
GEOMETRY_TYPES = {"MESH", "CURVE", "SURFACE", "META", "FONT", "VOLUME", "CURVES", "POINTCLOUD"}
CAMERA_NAME = "odibr_camera"


def tell(event, **fields):
    print("ODIBR " + json.dumps(dict(event=event, **fields)), flush=True)


def fail(field, value, reason):
    tell("error", field=field, value=str(value), reason=reason)
    sys.exit(3)


def open_scene(path):
    try:
        bpy.ops.wm.open_mainfile(filepath=path)
    except RuntimeError as error:
        fail("scene", path, "Blender cannot open it: " + str(error).strip().splitlines()[-1])
    scene = bpy.context.scene
    visible = [o for o in scene.objects if o.type in GEOMETRY_TYPES and not o.hide_render]
    if not visible:
        fail("scene", path, "the scene has no geometry to render (no visible mesh, curve, "
             "surface, text or volume)")
    return scene


def configure(scene, samples, seed):
    """Cycles on the CPU, every sample taken, nothing that changes the data odibr reads."""
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False  # Debian's Blender has no OpenImageDenoise
    scene.cycles.seed = seed
    scene.cycles.use_animated_seed = False
    scene.render.use_motion_blur = False  # colour and depth of one instant
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = 1
    scene.render.pixel_aspect_y = 1
    scene.render.use_border = False
    scene.render.film_transparent = False
    # The passes as Cycles rendered them: no compositor or sequencer on top, one view.
    scene.render.use_compositing = False
    scene.render.use_sequencer = False
    scene.render.use_multiview = False
    scene.render.use_persistent_data = True  # the scene's BVH is built once for every camera
    scene.render.use_file_extension = False
    settings = scene.render.image_settings
    settings.file_format = "OPEN_EXR_MULTILAYER"
    settings.color_depth = "32"
    settings.exr_codec = "ZIP"
    layer = bpy.context.view_layer
    layer.use_pass_combined = True
    layer.use_pass_z = True
    layer.use_pass_position = True
    layer.use_pass_object_index = True


def odibr_camera(scene):
    """A camera of odibr's own, so that the scene's cameras stay as they are."""
    obj = bpy.data.objects.get(CAMERA_NAME)
    if obj is None:
        obj = bpy.data.objects.new(CAMERA_NAME, bpy.data.cameras.new(CAMERA_NAME))
        scene.collection.objects.link(obj)
    scene.camera = obj
    return obj


def metres_per_unit(scene):
    """odibr works in metres; a scene's Blender units are unit_settings.scale_length metres."""
    return scene.unit_settings.scale_length if scene.unit_settings.system != "NONE" else 1.0


def apply_camera(scene, obj, spec):
    """Puts a camera of the job (Blender's conventions, see blender_camera.cpp, in metres) on
    obj, in the scene's units."""
    cam = obj.data
    scale = metres_per_unit(scene)
    matrix = Matrix([spec["matrix_world"][r * 4:r * 4 + 4] for r in range(4)])
    matrix.translation /= scale
    obj.matrix_world = matrix
    scene.render.resolution_x = spec["width"]
    scene.render.resolution_y = spec["height"]
    cam.clip_start = spec["clip_start"] / scale
    cam.clip_end = spec["clip_end"] / scale
    cam.dof.use_dof = False
    # Cycles shifts a panorama's image too: a shift left by a perspective camera would stay.
    cam.sensor_fit = "HORIZONTAL"
    cam.shift_x = spec.get("shift_x", 0.0)
    cam.shift_y = spec.get("shift_y", 0.0)
    if spec["type"] == "PERSP":
        cam.type = "PERSP"
        cam.sensor_width = spec["sensor_width"]
        cam.lens = spec["lens"]
    else:
        cam.type = "PANO"
        # Blender 3.x keeps the panorama settings in Cycles' properties, 4.x on the camera.
        pano = cam.cycles if hasattr(cam, "cycles") and hasattr(cam.cycles, "panorama_type") \
            else cam
        pano.panorama_type = "EQUIRECTANGULAR"
        pano.longitude_min = spec["longitude_min"]
        pano.longitude_max = spec["longitude_max"]
        pano.latitude_min = spec["latitude_min"]
        pano.latitude_max = spec["latitude_max"]


def main():
    job_file = sys.argv[sys.argv.index("--") + 1]
    with open(job_file) as f:
        job = json.load(f)
    scene = open_scene(job["scene"])
    configure(scene, job["samples"], job["seed"])
    obj = odibr_camera(scene)
    tell("ready", blender=bpy.app.version_string, metres_per_unit=metres_per_unit(scene))
    for index, item in enumerate(job["items"]):
        start = time.monotonic()
        scene.frame_set(item["frame"])
        apply_camera(scene, obj, item["camera"])
        scene.render.filepath = item["output"]
        bpy.ops.render.render(write_still=True)
        tell("rendered", item=index, seconds=time.monotonic() - start)


if __name__ == "__main__":
    main()
