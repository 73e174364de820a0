# Puts the clips of a reachdb blend space on one armature in Blender, one NLA
# track per clip (named after the clip's file stem), with the clip's blend
# coordinates on its action (custom properties), so an animator can audition
# and mix the clips of docs/export.md's blend spaces by hand.
#
#   blender -b --python scripts/blender/reachdb_nla.py -- MANIFEST.json [OUT.blend] [--space NAME]
#
# The clips (glb, FBX or BVH as exported; BVH in metres, e.g. --preset
# blender) are imported one by one; the first one's armature stays as the
# character and every clip's action goes onto a track of it, all but the
# first muted; the scene runs at the clips' rate. Each action holds "reachdb_blend_space" (the space's name),
# "reachdb_blend_axes" and "reachdb_blend_coordinates" (in the order of the
# axes, metres or m/s). Without --space the first blend space is used; a
# manifest without one puts every clip on a track.
import builtins
import json
import os
import sys

import bpy


def fail(message):
    print("reachdb_nla: " + message)
    sys.stdout.flush()
    os._exit(2)


def import_clip(path):
    """The armature of the clip at path, imported into the scene."""
    before = set(bpy.data.objects)
    if path.endswith(".glb"):
        import numpy
        numpy.bool = bool  # Debian's Blender 3.4 glTF add-on uses numpy.bool
        bpy.ops.import_scene.gltf(filepath=path)
    elif path.endswith(".fbx"):
        bpy.ops.import_scene.fbx(filepath=path)
    elif path.endswith(".bvh"):
        # Debian's Blender 3.4 BVH importer opens with mode 'rU' (removed in Python 3.11).
        real_open = builtins.open
        builtins.open = lambda f, mode='r', *a, **k: real_open(f, mode.replace('U', ''), *a, **k)
        try:
            bpy.ops.import_anim.bvh(filepath=path, use_fps_scale=False, update_scene_fps=False)
        finally:
            builtins.open = real_open
    else:
        fail("%s: not a glb, FBX or BVH clip" % path)
    armatures = [o for o in set(bpy.data.objects) - before if o.type == 'ARMATURE']
    if len(armatures) != 1 or not armatures[0].animation_data or not armatures[0].animation_data.action:
        fail("%s: no animated armature" % path)
    return armatures[0]


def build(manifest_path, space_name=None):
    with open(manifest_path) as f:
        manifest = json.load(f)
    folder = os.path.dirname(os.path.abspath(manifest_path))
    blend = manifest.get("blend_space")
    if blend:
        spaces = [s for s in blend["spaces"] if space_name in (None, s["name"])]
        if not spaces:
            fail("no blend space '%s': valid are %s" % (space_name, ", ".join(s["name"] for s in blend["spaces"])))
        space = spaces[0]
        clips = list(zip(space["clips"], space["coordinates"]))
    else:
        space = None
        clips = [(c["file"], []) for c in manifest["clips"]]
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    # The scene at the clips' rate, so one clip frame is one scene frame (the
    # glTF importer converts seconds to frames at the scene's rate).
    fps = manifest["clips"][0]["fps"]
    scene = bpy.context.scene
    scene.render.fps = round(fps)
    scene.render.fps_base = scene.render.fps / fps
    character = None
    for index, (file, coordinates) in enumerate(clips):
        armature = import_clip(os.path.join(folder, file))
        action = armature.animation_data.action
        action.name = os.path.splitext(file)[0]
        action.use_fake_user = True
        if space:
            action["reachdb_blend_space"] = space["name"]
            action["reachdb_blend_axes"] = blend["axes"]
            action["reachdb_blend_coordinates"] = coordinates
        if character is None:
            character = armature
            character.name = "reachdb_character"
            # Blender's glTF importer stashes the clip on a track of its own.
            for track in list(character.animation_data.nla_tracks):
                character.animation_data.nla_tracks.remove(track)
        else:
            for obj in [armature] + list(armature.children_recursive):
                bpy.data.objects.remove(obj)
        track = character.animation_data.nla_tracks.new()
        track.name = action.name
        track.strips.new(action.name, int(action.frame_range[0]), action)
        track.mute = index > 0
    character.animation_data.action = None  # the tracks play, not an active action
    return character


if __name__ == "__main__":
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    space_name = None
    if "--space" in args:
        at = args.index("--space")
        if at + 1 >= len(args):
            fail("--space needs a blend space name")
        space_name = args[at + 1]
        del args[at:at + 2]
    if not args:
        fail("usage: blender -b --python reachdb_nla.py -- MANIFEST.json [OUT.blend] [--space NAME]")
    character = build(args[0], space_name)
    print("reachdb_nla: %d NLA tracks on %s" % (len(character.animation_data.nla_tracks), character.name))
    if len(args) > 1:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(args[1]))
        print("reachdb_nla: wrote %s" % args[1])
