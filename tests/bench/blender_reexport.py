# Run by Blender (blender -b --python blender_reexport.py -- SRC DST): imports
# every BVH of SRC with Blender's default axis conversion for Y-up files
# (-Z forward, Y up) and exports it to DST as Blender writes BVH, in its own
# Z-up world. Used by blender_zup_check.sh.
import builtins
import os
import sys

import bpy

# Debian's Blender 3.4 runs Python 3.11, whose open() no longer accepts the
# mode 'rU' that its BVH importer still passes.
_open = builtins.open


def _open_without_u(file, mode="r", *args, **kwargs):
    return _open(file, mode.replace("U", ""), *args, **kwargs)


builtins.open = _open_without_u

src_dir, dst_dir = sys.argv[sys.argv.index("--") + 1:]
os.makedirs(dst_dir, exist_ok=True)
for name in sorted(os.listdir(src_dir)):
    if not name.endswith(".bvh"):
        continue
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_anim.bvh(filepath=os.path.join(src_dir, name),
                            axis_forward='-Z', axis_up='Y',
                            update_scene_fps=True, update_scene_duration=True)
    scene = bpy.context.scene
    armature = [o for o in scene.objects if o.type == 'ARMATURE'][0]
    bpy.context.view_layer.objects.active = armature
    armature.select_set(True)
    bpy.ops.export_anim.bvh(filepath=os.path.join(dst_dir, name),
                            frame_start=scene.frame_start,
                            frame_end=scene.frame_end)
    print("exported", name)
