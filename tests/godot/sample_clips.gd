# Samples imported clips in Godot 3 (tests/godot/godot_cases.py):
#   godot3 --no-window --path PROJECT -s res://sample_clips.gd -- REQUEST.json OUT.json
# REQUEST: { "res://<clip>": { "fps": F, "frames": [f, ...] } }. Each clip's
# scene is instanced, its AnimationPlayer seeks to f / F, and every bone's
# world position (metres) is written (each joint node's, for an FBX): OUT { "res://<clip>": { "<f>": { "<bone>": [x, y, z] } } }.
# Under a timeout: Godot 3.2.3 does not exit on a script error.
extends SceneTree

const Util = preload("res://check_util.gd")


func _init():
	var args = Array(OS.get_cmdline_args())
	var at = args.find("--")
	var request = Util.read_json(args[at + 1])
	var out = {}
	for path in request.keys():
		var scene = load(path).instance()
		get_root().add_child(scene)
		var player = Util.find(scene, "AnimationPlayer")
		var skeleton = Util.find(scene, "Skeleton")
		player.play(player.get_animation_list()[0])
		var samples = {}
		for f in request[path]["frames"]:
			player.seek(f / float(request[path]["fps"]), true)
			samples[str(f)] = bone_positions(skeleton) if skeleton != null else node_positions(scene)
		out[path] = samples
		scene.queue_free()
	Util.write_json(args[at + 2], out)
	quit(0)


# Godot 3.2.3's FBX importer (Assimp) makes a joints-only FBX a tree of
# Spatial nodes rather than a Skeleton: their world positions.
static func node_positions(scene):
	var nodes = {}
	var stack = scene.get_children()
	while not stack.empty():
		var node = stack.pop_back()
		if node is Spatial:
			var p = node.global_transform.origin
			nodes[node.name] = [p.x, p.y, p.z]
		stack += node.get_children()
	return nodes


static func bone_positions(skeleton):
	var bones = {}
	for i in range(skeleton.get_bone_count()):
		var p = (skeleton.global_transform * skeleton.get_bone_global_pose(i)).origin
		bones[skeleton.get_bone_name(i)] = [p.x, p.y, p.z]
	return bones

